//! c3c: a compiler and planner for C3 (continuous constraint contract) domains.
//!
//! The pipeline: [`syntax`] (text → AST) → [`model`] (checked, typed domain and problem) →
//! [`compile`] (grounded instance) → [`planning`] (lazy weighted A* over sampled parameters) →
//! [`validate`] (replay before printing) → [`execution`] (a simulated Minitaur runs the plan with
//! the [`reactive`] layer, senses unknown obstacles and replans). [`geometry`], [`contracts`] and
//! [`samplers`] are their own layers; [`driver`] is the pipeline from source text to a
//! re-validated plan, and [`formats`] holds the serde types of the JSON documents. The core
//! does no file IO: the `c3c` binary reads the files.

pub mod bench;
pub mod bench_exec;
pub mod builtins;
pub mod compile;
pub mod contracts;
pub mod diagnostics;
pub mod driver;
pub mod execution;
pub mod formats;
pub mod geometry;
pub mod model;
pub mod planning;
pub mod plots;
pub mod reactive;
pub mod render;
pub mod samplers;
pub mod scenarios;
pub mod syntax;
pub mod validate;

/// The shipped Minitaur domain, for generators and tests that need it without a file.
pub const MINITAUR_DOMAIN: &str = include_str!("../domains/minitaur.c3");
