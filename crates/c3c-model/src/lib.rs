//! The checked model: a domain and a problem with every name resolved, every call checked
//! against its declaration and every type known.
//!
//! Invariant: a `model::Domain` exists only if its source had no errors; later phases never
//! re-check names or types. Declaration order in the source does not matter: declarations are
//! collected first, then bodies are checked.

pub mod check;
pub mod lints;
pub mod problem;
pub mod signature;
pub mod types;
pub mod world;

use c3c_geometry::Pose;
use c3c_syntax::Span;
use signature::{Function, ProviderId, Slot};
use types::{Ty, TypeTable};

pub type VarId = usize;
pub type ContractId = usize;
pub type SamplerId = usize;
pub type ActionId = usize;
pub type ObjectId = usize;

/// How the world model reads a state variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
pub enum WorldRole {
    /// `(pose ?b) - pose`: the SE(2) pose of the robot or a movable body.
    Pose,
    /// `(on ?b) - body`: what the robot or a movable body stands on.
    Support,
    /// `(holding ?r) - (either movable none)`: what the robot holds.
    Holding,
}

impl WorldRole {
    pub fn parse(s: &str) -> Option<WorldRole> {
        match s {
            "pose" => Some(WorldRole::Pose),
            "support" => Some(WorldRole::Support),
            "holding" => Some(WorldRole::Holding),
            _ => None,
        }
    }
    pub const NAMES: &'static [&'static str] = &["pose", "support", "holding"];
}

#[derive(Clone, Debug)]
pub struct Variable {
    pub name: String,
    pub params: Vec<Ty>,
    /// The parameters' names as declared (without `?`) with their types, for checking calls.
    pub signature: Vec<(String, Ty)>,
    pub value: Ty,
    pub world: Option<WorldRole>,
    pub span: Span,
}

#[derive(Clone, Debug)]
pub struct Contract {
    pub name: String,
    pub params: Vec<(String, Ty)>,
    /// The contract provider, an index into the catalogue the domain was checked with.
    pub provider: ProviderId,
    /// The provider's signature.
    pub sig: &'static signature::ContractSig,
    pub span: Span,
}

/// A certified fact of a sampler: `contract` holds of these sampler slots.
#[derive(Clone, Debug)]
pub struct Certified {
    pub contract: ContractId,
    pub args: Vec<Slot>,
}

#[derive(Clone, Debug)]
pub struct Sampler {
    pub name: String,
    pub inputs: Vec<(String, Ty)>,
    pub outputs: Vec<(String, Ty)>,
    /// The sampler provider, an index into the catalogue the domain was checked with.
    pub provider: ProviderId,
    /// The provider's signature.
    pub sig: &'static signature::SamplerSig,
    pub certified: Vec<Certified>,
    pub span: Span,
}

/// A value expression: parameters, objects, literals, state variable reads and functions.
#[derive(Clone, Debug, PartialEq)]
pub enum Term {
    Param(usize),
    Object(ObjectId),
    None,
    Number(f64),
    Pose(Pose),
    Var(VarId, Vec<Term>),
    Func(Function, Vec<Term>),
}

impl Term {
    /// Calls `f` on every state variable read inside the term.
    pub fn visit_vars(&self, f: &mut impl FnMut(VarId, &[Term])) {
        match self {
            Term::Var(v, args) => {
                f(*v, args);
                for a in args {
                    a.visit_vars(f);
                }
            }
            Term::Func(_, args) => {
                for a in args {
                    a.visit_vars(f);
                }
            }
            _ => {}
        }
    }
    pub fn visit_params(&self, f: &mut impl FnMut(usize)) {
        match self {
            Term::Param(i) => f(*i),
            Term::Var(_, args) | Term::Func(_, args) => {
                for a in args {
                    a.visit_params(f);
                }
            }
            _ => {}
        }
    }
}

#[derive(Clone, Debug)]
pub enum Cond {
    Eq(Term, Term),
    Neq(Term, Term),
    Contract(ContractId, Vec<Term>),
}

impl Cond {
    pub fn terms(&self) -> Vec<&Term> {
        match self {
            Cond::Eq(a, b) | Cond::Neq(a, b) => vec![a, b],
            Cond::Contract(_, args) => args.iter().collect(),
        }
    }
}

#[derive(Clone, Debug)]
pub struct CondAt {
    pub cond: Cond,
    pub span: Span,
}

#[derive(Clone, Debug)]
pub struct ActionParam {
    pub name: String,
    pub ty: Ty,
    pub continuous: bool,
    pub span: Span,
}

#[derive(Clone, Debug)]
pub struct Sample {
    pub sampler: SamplerId,
    pub args: Vec<Term>,
    /// Action parameters receiving the sampler's outputs, in order.
    pub outputs: Vec<usize>,
    pub span: Span,
}

#[derive(Clone, Debug)]
pub struct Effect {
    pub var: VarId,
    pub args: Vec<Term>,
    pub value: Term,
    pub span: Span,
}

#[derive(Clone, Debug)]
pub struct Action {
    pub name: String,
    pub params: Vec<ActionParam>,
    pub samples: Vec<Sample>,
    pub requirement: Vec<CondAt>,
    pub effects: Vec<Effect>,
    pub cost: Option<Term>,
    pub span: Span,
}

#[derive(Clone, Debug)]
pub struct Domain {
    pub name: String,
    pub name_span: Span,
    /// The providers the domain was checked against (its `provider` ids index it).
    pub catalogue: signature::Catalogue,
    pub types: TypeTable,
    pub variables: Vec<Variable>,
    pub contracts: Vec<Contract>,
    pub samplers: Vec<Sampler>,
    pub actions: Vec<Action>,
}

impl Domain {
    pub fn world_var(&self, role: WorldRole) -> Option<VarId> {
        self.variables.iter().position(|v| v.world == Some(role))
    }
}
