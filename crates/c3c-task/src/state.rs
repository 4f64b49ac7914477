//! Values and states of a compiled instance.

use c3c_geometry::Pose;
use c3c_model::ObjectId;
use std::hash::{Hash, Hasher};

/// The value of a grounded state variable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    /// No value: an inactive constraint (the paper's unassigned variable).
    Unset,
    None,
    Obj(ObjectId),
    Pose(Pose),
    Real(f64),
}

/// Poses and reals are compared on a grid of this size for hashing and equality of states, so
/// that the same configuration reached by two routes is one search node.
pub const STATE_GRID: f64 = 1e-9;

fn q(x: f64) -> i64 {
    (x / STATE_GRID).round() as i64
}

impl Value {
    pub fn as_obj(&self) -> Option<ObjectId> {
        match self {
            Value::Obj(o) => Some(*o),
            _ => None,
        }
    }
    pub fn as_pose(&self) -> Option<Pose> {
        match self {
            Value::Pose(p) => Some(*p),
            _ => None,
        }
    }
    pub fn as_real(&self) -> Option<f64> {
        match self {
            Value::Real(r) => Some(*r),
            _ => None,
        }
    }
    pub fn is_discrete(&self) -> bool {
        matches!(self, Value::None | Value::Obj(_) | Value::Unset)
    }
    fn key(&self) -> (u8, i64, i64, i64) {
        match self {
            Value::Unset => (0, 0, 0, 0),
            Value::None => (1, 0, 0, 0),
            Value::Obj(o) => (2, *o as i64, 0, 0),
            Value::Pose(p) => (3, q(p.x), q(p.y), q(c3c_geometry::normalize_angle(p.theta))),
            Value::Real(r) => (4, q(*r), 0, 0),
        }
    }
}

/// A state: one value per grounded state variable.
#[derive(Clone, Debug)]
pub struct State(pub Vec<Value>);

impl PartialEq for State {
    fn eq(&self, other: &Self) -> bool {
        self.0.len() == other.0.len()
            && self.0.iter().zip(&other.0).all(|(a, b)| a.key() == b.key())
    }
}
impl Eq for State {}
impl Hash for State {
    fn hash<H: Hasher>(&self, h: &mut H) {
        for v in &self.0 {
            v.key().hash(h);
        }
    }
}

impl State {
    /// The discrete part (objects and none), which is all the relaxed heuristic looks at.
    pub fn discrete_key(&self) -> Vec<i64> {
        self.0
            .iter()
            .map(|v| match v {
                Value::Obj(o) => *o as i64,
                Value::None => -1,
                _ => -2,
            })
            .collect()
    }
}
