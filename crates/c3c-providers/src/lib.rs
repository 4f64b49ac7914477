//! The built-in contract and sampler providers of c3c, one per file, and their registry.

pub mod builtins;
pub mod contracts;
pub mod samplers;
