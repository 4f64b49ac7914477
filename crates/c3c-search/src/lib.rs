//! The deliberative layer of c3c: heuristics, the lazy weighted A* planner, plan validation, the pipeline from source text to plan.

pub mod driver;
pub mod planning;
pub mod query;
pub mod validate;
