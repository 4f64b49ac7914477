//! The type table: built-in types, user subtypes from `(:types ...)`, unions.

use c3c_syntax::Span;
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

/// The id of a built-in type: the built-ins come first in every table, in the order of
/// [`BUILTINS`], which is the order of the enum (checked by a test).
pub const fn builtin_id(b: Builtin) -> TypeId {
    b as TypeId
}

/// The types of a domain. Only [`TypeTable::add`] adds names, so the name index is complete.
#[derive(Clone, Debug)]
pub struct TypeTable {
    names: Vec<String>,
    parent: Vec<Option<TypeId>>,
    spans: Vec<Option<Span>>,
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

/// The kinds of value a type can hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ValueClass {
    Object,
    None,
    Pose,
    Real,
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
        self.index.get(name).copied()
    }

    /// Every type name, in id order (for did-you-mean suggestions).
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.names.iter().map(String::as_str)
    }

    pub fn name(&self, t: TypeId) -> Option<&str> {
        self.names.get(t).map(String::as_str)
    }

    /// Where a user type was declared (`None` for built-ins and unknown ids).
    pub fn span(&self, t: TypeId) -> Option<Span> {
        self.spans.get(t).copied().flatten()
    }

    /// Sets the parent of a type (the caller has checked that this makes no cycle).
    pub fn set_parent(&mut self, t: TypeId, parent: TypeId) {
        if let Some(p) = self.parent.get_mut(t) {
            *p = Some(parent);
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

    /// What kind of value a type holds, by its built-in root.
    pub fn value_class(&self, t: TypeId) -> ValueClass {
        match self.root(t) {
            Builtin::Pose => ValueClass::Pose,
            Builtin::Real => ValueClass::Real,
            Builtin::None => ValueClass::None,
            _ => ValueClass::Object,
        }
    }

    /// Why a union cannot hold its members together, if it cannot: objects combine with
    /// other objects and `none`; `pose` and `real` combine with nothing else.
    pub fn mixed_union(&self, ty: &Ty) -> Option<String> {
        let classes: Vec<ValueClass> = ty.0.iter().map(|t| self.value_class(*t)).collect();
        let has = |c: ValueClass| classes.contains(&c);
        let continuous = has(ValueClass::Pose) || has(ValueClass::Real);
        let mixed = (has(ValueClass::Pose) && has(ValueClass::Real))
            || (continuous && (has(ValueClass::Object) || has(ValueClass::None)));
        mixed.then(|| {
            format!(
                "`{}` mixes continuous values with other kinds of values",
                self.display(ty)
            )
        })
    }

    /// Whether every member of a union is an object type.
    pub fn all_objects(&self, ty: &Ty) -> bool {
        ty.0.iter().all(|t| self.is_object_type(*t))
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_ids_follow_the_table() {
        for (i, (b, name, _)) in BUILTINS.iter().enumerate() {
            assert_eq!(builtin_id(*b), i, "{name}");
        }
        let t = TypeTable::default();
        assert_eq!(t.lookup("movable"), Some(builtin_id(Builtin::Movable)));
    }

    #[test]
    fn mixed_unions_are_found() {
        let t = TypeTable::default();
        let mixed = Ty::from_builtins(&[Builtin::Robot, Builtin::Pose]);
        assert!(t.mixed_union(&mixed).is_some());
        let fine = Ty::from_builtins(&[Builtin::Movable, Builtin::None]);
        assert!(t.mixed_union(&fine).is_none());
        assert!(t
            .mixed_union(&Ty::from_builtins(&[Builtin::Pose, Builtin::Real]))
            .is_some());
    }
}
