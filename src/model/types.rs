//! The type table: built-in types, user subtypes from `(:types ...)`, unions.

use crate::syntax::Span;
use serde::Serialize;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
pub enum Builtin {
    Body,
    Robot,
    Surface,
    Static,
    Movable,
    Region,
    Pose,
    Real,
    None,
}

pub const BUILTINS: &[(Builtin, &str, Option<Builtin>)] = &[
    (Builtin::Body, "body", None),
    (Builtin::Robot, "robot", None),
    (Builtin::Surface, "surface", Some(Builtin::Body)),
    (Builtin::Static, "static", Some(Builtin::Body)),
    (Builtin::Movable, "movable", Some(Builtin::Body)),
    (Builtin::Region, "region", None),
    (Builtin::Pose, "pose", None),
    (Builtin::Real, "real", None),
    (Builtin::None, "none", None),
];

pub type TypeId = usize;

pub fn builtin_id(b: Builtin) -> TypeId {
    BUILTINS.iter().position(|(x, _, _)| *x == b).unwrap_or(0)
}

#[derive(Clone, Debug)]
pub struct TypeTable {
    pub names: Vec<String>,
    pub parent: Vec<Option<TypeId>>,
    pub spans: Vec<Option<Span>>,
    /// Name to id, for the names added through [`TypeTable::add`].
    index: std::collections::HashMap<String, TypeId>,
}

impl Default for TypeTable {
    fn default() -> Self {
        let mut t = TypeTable {
            names: vec![],
            parent: vec![],
            spans: vec![],
            index: Default::default(),
        };
        for (_, name, parent) in BUILTINS {
            let id = t.add(name, None);
            t.parent[id] = parent.map(builtin_id);
        }
        t
    }
}

/// A union of types (`(either movable none)`); never empty once checked.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize)]
pub struct Ty(pub Vec<TypeId>);

impl Ty {
    pub fn of(b: Builtin) -> Ty {
        Ty(vec![builtin_id(b)])
    }
    pub fn from_builtins(bs: &[Builtin]) -> Ty {
        Ty(bs.iter().map(|b| builtin_id(*b)).collect())
    }
}

impl TypeTable {
    /// Adds a type with no parent yet (the caller checks that the name is new).
    pub fn add(&mut self, name: &str, span: Option<Span>) -> TypeId {
        let id = self.names.len();
        self.names.push(name.to_string());
        self.parent.push(None);
        self.spans.push(span);
        self.index.entry(name.to_string()).or_insert(id);
        id
    }

    pub fn lookup(&self, name: &str) -> Option<TypeId> {
        if self.index.len() == self.names.len() {
            self.index.get(name).copied()
        } else {
            // Names were pushed directly: fall back to a scan.
            self.names.iter().position(|n| n == name)
        }
    }

    pub fn is_subtype(&self, a: TypeId, b: TypeId) -> bool {
        let mut cur = Some(a);
        let mut steps = 0;
        while let Some(c) = cur {
            if c == b {
                return true;
            }
            cur = self.parent.get(c).copied().flatten();
            steps += 1;
            if steps > self.names.len() {
                return false;
            }
        }
        false
    }

    /// Every member of `a` belongs to `b`.
    pub fn ty_within(&self, a: &Ty, b: &Ty) -> bool {
        a.0.iter()
            .all(|x| b.0.iter().any(|y| self.is_subtype(*x, *y)))
    }

    /// `a` and `b` can hold a common value.
    pub fn ty_overlaps(&self, a: &Ty, b: &Ty) -> bool {
        a.0.iter().any(|x| {
            b.0.iter()
                .any(|y| self.is_subtype(*x, *y) || self.is_subtype(*y, *x))
        })
    }

    /// The built-in a type derives from.
    pub fn root(&self, t: TypeId) -> Builtin {
        let mut cur = t;
        let mut steps = 0;
        while cur >= BUILTINS.len() {
            match self.parent.get(cur).copied().flatten() {
                Some(p) => cur = p,
                None => return Builtin::Body,
            }
            steps += 1;
            if steps > self.names.len() {
                return Builtin::Body;
            }
        }
        BUILTINS[cur].0
    }

    /// Whether values of this type are objects of the problem (bodies, the robot, regions).
    pub fn is_object_type(&self, t: TypeId) -> bool {
        matches!(
            self.root(t),
            Builtin::Body
                | Builtin::Robot
                | Builtin::Surface
                | Builtin::Static
                | Builtin::Movable
                | Builtin::Region
        )
    }

    /// Whether a type holds continuous values (poses, reals): such parameters are sampled.
    pub fn is_continuous(&self, ty: &Ty) -> bool {
        ty.0.iter()
            .any(|t| matches!(self.root(*t), Builtin::Pose | Builtin::Real))
    }

    pub fn display(&self, ty: &Ty) -> String {
        let names: Vec<&str> =
            ty.0.iter()
                .map(|t| self.names.get(*t).map(String::as_str).unwrap_or("?"))
                .collect();
        if names.len() == 1 {
            names[0].to_string()
        } else {
            format!("(either {})", names.join(" "))
        }
    }
}
