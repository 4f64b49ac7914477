//! The catalogue of built-in providers and functions: their names, typed signatures, what
//! samplers certify and how costly contracts are. The checker binds `.c3` declarations to
//! these entries by name; `contracts` and `samplers` implement them.
//!
//! Invariant: this table is the only place a provider name appears in Rust; adding a provider
//! means adding a row here and its implementation in `contracts` or `samplers`.

use crate::model::types::Builtin;

/// A built-in type expected by a provider argument (a union of built-ins).
pub type ArgType = &'static [Builtin];

const ROBOT: ArgType = &[Builtin::Robot];
const BODY: ArgType = &[Builtin::Body];
const MOVABLE: ArgType = &[Builtin::Movable];
const AGENT: ArgType = &[Builtin::Robot, Builtin::Movable];
const POSE: ArgType = &[Builtin::Pose];
const REAL: ArgType = &[Builtin::Real];
const REGION: ArgType = &[Builtin::Region];

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ContractKind {
    Motion,
    Carry,
    Jump,
    Clear,
    Within,
    Touching,
    InRegion,
    Near,
}

/// When a contract is checked during search.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cost {
    /// Checked when a successor is generated.
    Cheap,
    /// Checked lazily, when the search first reaches the successor through this edge. (A
    /// mode-dependent contract is cheap in global mode: a point location in the freespace
    /// decomposition of the configuration.)
    Expensive,
}

pub struct ContractSig {
    pub name: &'static str,
    pub kind: ContractKind,
    pub params: &'static [(&'static str, ArgType)],
    pub cost: Cost,
    /// Whether `--contracts global|local` changes how it is decided.
    pub mode_dependent: bool,
    /// Meant for goals: a contract bound to it is not reported as unused by a domain.
    pub goal_test: bool,
    pub doc: &'static str,
}

pub const CONTRACTS: &[ContractSig] = &[
    ContractSig {
        name: "motion",
        kind: ContractKind::Motion,
        params: &[("robot", ROBOT), ("support", BODY), ("from", POSE), ("to", POSE)],
        cost: Cost::Expensive,
        mode_dependent: true,
        goal_test: false,
        doc: "the robot can walk on `support` from `from` to `to`, the other bodies on `support` being obstacles (global: same freespace component; local: straight-line sweep is clear)",
    },
    ContractSig {
        name: "carry",
        kind: ContractKind::Carry,
        params: &[
            ("robot", ROBOT),
            ("support", BODY),
            ("object", MOVABLE),
            ("robot-from", POSE),
            ("object-from", POSE),
            ("object-to", POSE),
        ],
        cost: Cost::Expensive,
        mode_dependent: true,
        goal_test: false,
        doc: "the robot can push `object`, held rigidly, from `object-from` to `object-to` on `support`, using the circumscribed disk of the robot-object pair (global: same component of the pair's freespace; local: straight sweep of the pair's disk is clear)",
    },
    ContractSig {
        name: "jump",
        kind: ContractKind::Jump,
        params: &[
            ("robot", ROBOT),
            ("from", BODY),
            ("to", BODY),
            ("takeoff", POSE),
            ("landing", POSE),
            ("max-height", REAL),
            ("max-distance", REAL),
        ],
        cost: Cost::Cheap,
        mode_dependent: false,
        goal_test: false,
        doc: "|z(to) - z(from)| <= max-height and the horizontal distance from take-off to landing <= max-distance",
    },
    ContractSig {
        name: "clear",
        kind: ContractKind::Clear,
        params: &[("body", AGENT), ("support", BODY), ("pose", POSE)],
        cost: Cost::Cheap,
        mode_dependent: false,
        goal_test: false,
        doc: "`body` at `pose` lies inside `support` and clear of every other body on `support`",
    },
    ContractSig {
        name: "within",
        kind: ContractKind::Within,
        params: &[("body", AGENT), ("support", BODY), ("pose", POSE)],
        cost: Cost::Cheap,
        mode_dependent: false,
        goal_test: false,
        doc: "`body` at `pose` lies inside `support` and clear of the static bodies on it",
    },
    ContractSig {
        name: "touching",
        kind: ContractKind::Touching,
        params: &[("robot", ROBOT), ("object", MOVABLE), ("pose", POSE)],
        cost: Cost::Cheap,
        mode_dependent: false,
        goal_test: false,
        doc: "the robot at `pose` is within grip distance of `object` (its grasp contact)",
    },
    ContractSig {
        name: "in-region",
        kind: ContractKind::InRegion,
        params: &[("body", AGENT), ("pose", POSE), ("region", REGION)],
        cost: Cost::Cheap,
        mode_dependent: false,
        goal_test: true,
        doc: "`body` at `pose` lies inside `region`",
    },
    ContractSig {
        name: "near",
        kind: ContractKind::Near,
        params: &[("a", POSE), ("b", POSE), ("distance", REAL)],
        cost: Cost::Cheap,
        mode_dependent: false,
        goal_test: true,
        doc: "the positions of `a` and `b` are at most `distance` apart",
    },
];

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SamplerKind {
    Placement,
    AdjacentPlacement,
    Contact,
    Landing,
    Takeoff,
    RegionPlacement,
}

/// Where a certified fact's argument comes from: the sampler's i-th input or i-th output.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Slot {
    In(usize),
    Out(usize),
}

pub struct SamplerSig {
    pub name: &'static str,
    pub kind: SamplerKind,
    pub inputs: &'static [(&'static str, ArgType)],
    pub outputs: &'static [(&'static str, ArgType)],
    /// Facts every sample satisfies: a contract provider and where its arguments come from.
    pub certifies: &'static [(ContractKind, &'static [Slot])],
    pub doc: &'static str,
}

use Slot::{In, Out};

pub const SAMPLERS: &[SamplerSig] = &[
    SamplerSig {
        name: "placement",
        kind: SamplerKind::Placement,
        inputs: &[("body", AGENT), ("support", BODY)],
        outputs: &[("pose", POSE)],
        certifies: &[(ContractKind::Within, &[In(0), In(1), Out(0)])],
        doc: "uniform poses of `body` on `support` (in the support's frame, so they move with it), rejecting those that leave it or hit its static bodies",
    },
    SamplerSig {
        name: "adjacent-placement",
        kind: SamplerKind::AdjacentPlacement,
        inputs: &[("body", AGENT), ("support", BODY), ("gap", REAL)],
        outputs: &[("pose", POSE)],
        certifies: &[(ContractKind::Within, &[In(0), In(1), Out(0)])],
        doc: "poses of `body` on `support` next to another body on it, at most `gap` away from that body's edge",
    },
    SamplerSig {
        name: "contact",
        kind: SamplerKind::Contact,
        inputs: &[("robot", ROBOT), ("object", MOVABLE)],
        outputs: &[("pose", POSE)],
        certifies: &[(ContractKind::Touching, &[In(0), In(1), Out(0)])],
        doc: "robot poses facing an edge of `object` at grip distance (in the object's frame, so they move with it)",
    },
    SamplerSig {
        name: "landing",
        kind: SamplerKind::Landing,
        inputs: &[("robot", ROBOT), ("from", BODY), ("to", BODY), ("reach", REAL)],
        outputs: &[("pose", POSE)],
        certifies: &[(ContractKind::Within, &[In(0), In(2), Out(0)])],
        doc: "robot poses on `to` within `reach` of the footprint of `from`",
    },
    SamplerSig {
        name: "takeoff",
        kind: SamplerKind::Takeoff,
        inputs: &[("robot", ROBOT), ("from", BODY), ("to", BODY), ("reach", REAL)],
        outputs: &[("pose", POSE)],
        certifies: &[(ContractKind::Within, &[In(0), In(1), Out(0)])],
        doc: "robot poses on `from` within `reach` of the footprint of `to`",
    },
    SamplerSig {
        name: "region-placement",
        kind: SamplerKind::RegionPlacement,
        inputs: &[("body", AGENT), ("region", REGION)],
        outputs: &[("pose", POSE)],
        certifies: &[(ContractKind::InRegion, &[In(0), Out(0), In(1)])],
        doc: "poses of `body` inside `region`",
    },
];

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Function {
    Compose,
    Relative,
    Inverse,
    MaxJumpHeight,
    MaxJumpDistance,
    Radius,
    Z,
    Add,
    Sub,
    Mul,
    Div,
}

pub struct FunctionSig {
    pub name: &'static str,
    pub func: Function,
    pub params: &'static [ArgType],
    pub result: Builtin,
    pub doc: &'static str,
}

pub const FUNCTIONS: &[FunctionSig] = &[
    FunctionSig {
        name: "compose",
        func: Function::Compose,
        params: &[POSE, POSE],
        result: Builtin::Pose,
        doc: "a ∘ b: the pose b expressed in the frame a",
    },
    FunctionSig {
        name: "relative",
        func: Function::Relative,
        params: &[POSE, POSE],
        result: Builtin::Pose,
        doc: "a⁻¹ ∘ b: the pose b seen from a",
    },
    FunctionSig {
        name: "inverse",
        func: Function::Inverse,
        params: &[POSE],
        result: Builtin::Pose,
        doc: "a⁻¹",
    },
    FunctionSig {
        name: "max-jump-height",
        func: Function::MaxJumpHeight,
        params: &[ROBOT],
        result: Builtin::Real,
        doc: "the robot's jump height limit",
    },
    FunctionSig {
        name: "max-jump-distance",
        func: Function::MaxJumpDistance,
        params: &[ROBOT],
        result: Builtin::Real,
        doc: "the robot's jump distance limit",
    },
    FunctionSig {
        name: "radius",
        func: Function::Radius,
        params: &[ROBOT],
        result: Builtin::Real,
        doc: "the robot's radius",
    },
    FunctionSig {
        name: "z",
        func: Function::Z,
        params: &[BODY],
        result: Builtin::Real,
        doc: "the height of a body's top",
    },
    FunctionSig {
        name: "+",
        func: Function::Add,
        params: &[REAL, REAL],
        result: Builtin::Real,
        doc: "sum",
    },
    FunctionSig {
        name: "-",
        func: Function::Sub,
        params: &[REAL, REAL],
        result: Builtin::Real,
        doc: "difference",
    },
    FunctionSig {
        name: "*",
        func: Function::Mul,
        params: &[REAL, REAL],
        result: Builtin::Real,
        doc: "product",
    },
    FunctionSig {
        name: "/",
        func: Function::Div,
        params: &[REAL, REAL],
        result: Builtin::Real,
        doc: "quotient",
    },
];

pub fn contract(name: &str) -> Option<&'static ContractSig> {
    CONTRACTS.iter().find(|c| c.name == name)
}
pub fn sampler(name: &str) -> Option<&'static SamplerSig> {
    SAMPLERS.iter().find(|c| c.name == name)
}
pub fn function(name: &str) -> Option<&'static FunctionSig> {
    FUNCTIONS.iter().find(|c| c.name == name)
}
pub fn contract_sig(kind: ContractKind) -> &'static ContractSig {
    CONTRACTS
        .iter()
        .find(|c| c.kind == kind)
        .unwrap_or(&CONTRACTS[0])
}
