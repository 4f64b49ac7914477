//! The abstract syntax of C3 domains and problems, as written (names unresolved).

use super::Span;
use std::sync::Arc;

/// A name and where it is written. The name is shared with the other occurrences of the same
/// name in the text (see [`crate::sexp::SexpKind`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Ident {
    pub name: Arc<str>,
    pub span: Span,
}

impl Ident {
    pub fn as_str(&self) -> &str {
        &self.name
    }
}

/// A type as written: `pose`, `movable`, or `(either movable none)`.
#[derive(Clone, Debug, PartialEq)]
pub struct TypeExpr {
    pub names: Vec<Ident>,
    pub span: Span,
}

/// `?name - type`
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    pub name: Ident,
    pub ty: TypeExpr,
    pub span: Span,
}

/// `(:types a b - parent ...)`: user subtypes of built-in or declared types.
#[derive(Clone, Debug, PartialEq)]
pub struct TypeDecl {
    pub name: Ident,
    pub parent: TypeExpr,
}

/// `(name ?x - T ...) - VALUE-TYPE [:world binding]` in `(:variables ...)`.
#[derive(Clone, Debug, PartialEq)]
pub struct VariableDecl {
    pub name: Ident,
    pub params: Vec<Param>,
    pub value: TypeExpr,
    pub world: Option<Ident>,
    pub span: Span,
}

/// `(:contract name :parameters (...) :provider p)`
#[derive(Clone, Debug, PartialEq)]
pub struct ContractDecl {
    pub name: Ident,
    pub params: Vec<Param>,
    pub provider: Ident,
    pub span: Span,
}

/// `(:sampler name :inputs (...) :outputs (...) :provider p :certified (and ...))`
#[derive(Clone, Debug, PartialEq)]
pub struct SamplerDecl {
    pub name: Ident,
    pub inputs: Vec<Param>,
    pub outputs: Vec<Param>,
    pub provider: Ident,
    pub certified: Vec<Call>,
    pub span: Span,
}

/// `(name arg ...)`: a call of a contract, a state variable, a function or a sampler.
#[derive(Clone, Debug, PartialEq)]
pub struct Call {
    pub name: Ident,
    pub args: Vec<Expr>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// `?x`
    Param(Ident),
    /// A bare name: an object or `none`.
    Name(Ident),
    Number(f64, Span),
    /// `(x y theta)`: a literal pose.
    Pose([f64; 3], Span),
    /// A literal pose `(pose x y theta)` is a Call too; so are variable reads `(pose ?r)`.
    /// Boxed: a call is twice the size of the other variants, and most values are not calls.
    Call(Box<Call>),
}

impl Expr {
    pub fn span(&self) -> Span {
        match self {
            Expr::Param(i) | Expr::Name(i) => i.span,
            Expr::Number(_, s) | Expr::Pose(_, s) => *s,
            Expr::Call(c) => c.span,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum Condition {
    /// `(= a b)`
    Eq(Expr, Expr, Span),
    /// `(not (= a b))` or `(distinct a b)`
    Neq(Expr, Expr, Span),
    /// A contract call.
    Call(Call),
}

impl Condition {
    pub fn span(&self) -> Span {
        match self {
            Condition::Eq(_, _, s) | Condition::Neq(_, _, s) => *s,
            Condition::Call(c) => c.span,
        }
    }
}

/// `(assign (var args) value)`
#[derive(Clone, Debug, PartialEq)]
pub struct Effect {
    pub target: Call,
    pub value: Expr,
    pub span: Span,
}

/// `(?p (sampler args...))` in `:sample`
#[derive(Clone, Debug, PartialEq)]
pub struct SampleBinding {
    pub outputs: Vec<Ident>,
    pub call: Call,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct ActionDecl {
    pub name: Ident,
    pub params: Vec<Param>,
    pub samples: Vec<SampleBinding>,
    pub requirement: Vec<Condition>,
    pub effects: Vec<Effect>,
    pub cost: Option<Expr>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Domain {
    pub name: Ident,
    pub requirements: Vec<Ident>,
    pub types: Vec<TypeDecl>,
    pub variables: Vec<VariableDecl>,
    pub contracts: Vec<ContractDecl>,
    pub samplers: Vec<SamplerDecl>,
    pub actions: Vec<ActionDecl>,
    pub span: Span,
}

/// A shape as written in the world.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    Polygon(Vec<([f64; 2], Span)>),
    Box {
        width: f64,
        height: f64,
    },
    /// A disk, replaced by a circumscribing polygon.
    Disk {
        radius: f64,
    },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Attr {
    pub key: Ident,
    pub value: AttrValue,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum AttrValue {
    Number(f64),
    Name(Ident),
    /// `(x y theta)`
    Pose([f64; 3]),
    Shape(Shape),
}

/// One world entry: `(static wall :on ground :z 1 :pose (x y t) :polygon (...))`.
#[derive(Clone, Debug, PartialEq)]
pub struct WorldEntry {
    pub kind: Ident,
    pub name: Ident,
    pub attrs: Vec<Attr>,
    pub span: Span,
}

/// `(= (var args) value)` in `:init`.
#[derive(Clone, Debug, PartialEq)]
pub struct InitFact {
    pub target: Call,
    pub value: Expr,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    pub name: Ident,
    pub domain: Ident,
    pub world: Vec<WorldEntry>,
    pub init: Vec<InitFact>,
    pub goal: Vec<Condition>,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum File {
    Domain(Domain),
    Problem(Problem),
}
