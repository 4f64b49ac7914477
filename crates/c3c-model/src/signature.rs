//! Signature types of the built-in providers and the built-in functions, and the
//! [`Catalogue`] the checker binds `:provider` names to.
//!
//! Only the *types* of signatures live here (the model layer); the table of providers is the
//! registry of the provider layer (`c3c_providers::builtins`), which hands the checker a catalogue. So
//! the model never depends on the providers.

use super::types::Builtin;

/// A built-in type expected by a provider argument (a union of built-ins).
pub type ArgType = &'static [Builtin];

pub const ROBOT: ArgType = &[Builtin::Robot];
pub const BODY: ArgType = &[Builtin::Body];
pub const MOVABLE: ArgType = &[Builtin::Movable];
/// The robot or a movable body.
pub const AGENT: ArgType = &[Builtin::Robot, Builtin::Movable];
pub const POSE: ArgType = &[Builtin::Pose];
pub const REAL: ArgType = &[Builtin::Real];
pub const REGION: ArgType = &[Builtin::Region];

/// Index of a provider in the catalogue (and in the registry it was made from).
pub type ProviderId = usize;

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

impl Cost {
    pub fn name(self) -> &'static str {
        match self {
            Cost::Cheap => "cheap",
            Cost::Expensive => "expensive",
        }
    }
}

/// The signature of a contract provider.
#[derive(Debug)]
pub struct ContractSig {
    pub name: &'static str,
    pub params: &'static [(&'static str, ArgType)],
    pub cost: Cost,
    /// Whether `--contracts global|local` changes how it is decided.
    pub mode_dependent: bool,
    /// Meant for goals: a contract bound to it is not reported as unused by a domain.
    pub goal_test: bool,
    /// One sentence for `docs/language.md` (section 9 is generated from it).
    pub doc: &'static str,
}

/// Where a certified fact's argument comes from: the sampler's i-th input or i-th output.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Slot {
    In(usize),
    Out(usize),
}

/// A fact every sample of a sampler provider satisfies: a contract provider, and where each
/// of its arguments comes from.
#[derive(Debug)]
pub struct CertifiedSig {
    pub contract: &'static ContractSig,
    pub args: &'static [Slot],
}

/// The signature of a sampler provider.
#[derive(Debug)]
pub struct SamplerSig {
    pub name: &'static str,
    pub inputs: &'static [(&'static str, ArgType)],
    pub outputs: &'static [(&'static str, ArgType)],
    /// Facts every sample satisfies; the sampling engine checks exactly these on every sample.
    pub certifies: &'static [CertifiedSig],
    /// One sentence for `docs/language.md` (section 9 is generated from it).
    pub doc: &'static str,
}

/// The providers the checker can bind declarations to, in registry order (a declaration's
/// `provider` is its index here).
#[derive(Clone, Debug, Default)]
pub struct Catalogue {
    pub contracts: Vec<&'static ContractSig>,
    pub samplers: Vec<&'static SamplerSig>,
}

impl Catalogue {
    pub fn contract(&self, name: &str) -> Option<(ProviderId, &'static ContractSig)> {
        self.contracts
            .iter()
            .position(|c| c.name == name)
            .map(|i| (i, self.contracts[i]))
    }
    pub fn sampler(&self, name: &str) -> Option<(ProviderId, &'static SamplerSig)> {
        self.samplers
            .iter()
            .position(|c| c.name == name)
            .map(|i| (i, self.samplers[i]))
    }
    /// The contract provider with this signature (signatures are compared by name, which the
    /// registry keeps unique).
    pub fn contract_id(&self, sig: &ContractSig) -> Option<ProviderId> {
        self.contracts.iter().position(|c| c.name == sig.name)
    }
}

/// The built-in functions of terms. They are part of the language, not providers: the task
/// layer evaluates them.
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

pub fn function(name: &str) -> Option<&'static FunctionSig> {
    FUNCTIONS.iter().find(|c| c.name == name)
}

impl Function {
    /// The function's name in `.c3` source (the [`FUNCTIONS`] row of the variant has it too,
    /// checked by a test).
    pub fn name(self) -> &'static str {
        match self {
            Function::Compose => "compose",
            Function::Relative => "relative",
            Function::Inverse => "inverse",
            Function::MaxJumpHeight => "max-jump-height",
            Function::MaxJumpDistance => "max-jump-distance",
            Function::Radius => "radius",
            Function::Z => "z",
            Function::Add => "+",
            Function::Sub => "-",
            Function::Mul => "*",
            Function::Div => "/",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_function_has_one_row() {
        use Function::*;
        for f in [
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
        ] {
            let rows: Vec<&FunctionSig> = FUNCTIONS.iter().filter(|s| s.func == f).collect();
            assert_eq!(rows.len(), 1, "{f:?}");
            assert_eq!(rows[0].name, f.name());
        }
    }
}
