//! The deliberative layer of c3c: heuristics, the lazy weighted A* planner, plan validation, the pipeline from source text to plan.

mod document;
pub mod driver;
pub mod explain;
pub mod planning;
pub mod proofs;
pub mod query;
pub mod validate;
