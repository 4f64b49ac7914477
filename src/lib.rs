//! c3c: a compiler and planner for C3 (continuous constraint contract) domains.
//!
//! The work is done by the workspace's crates, one per phase of the pipeline (see
//! `ARCHITECTURE.md`); this library re-exports each under its pipeline name, for the `c3c`
//! binary, the integration tests and embedders: [`syntax`] (text to AST, with [`diagnostics`])
//! -> [`model`] (checked domain and problem) -> [`compile`] (the grounded task) ->
//! [`builtins`], [`contracts`], [`samplers`] (the providers) -> [`planning`], [`validate`],
//! [`driver`] (search, validation, the pipeline) -> [`reactive`] and [`execution`] -> the tools
//! ([`scenarios`], [`render`], [`plots`], [`bench`], [`bench_exec`]). [`geometry`] and [`formats`]
//! are the bottom layers.

pub use c3c_execution as execution;
pub use c3c_formats as formats;
pub use c3c_geometry as geometry;
pub use c3c_model as model;
pub use c3c_providers::{builtins, contracts, samplers};
pub use c3c_reactive as reactive;
pub use c3c_search::{driver, explain, planning, proofs, query, validate};
pub use c3c_syntax as syntax;
pub use c3c_syntax::diagnostics;
pub use c3c_task as compile;
pub use c3c_tools::{
    bench, bench_exec, isolate, plots, provenance, render, scenarios, MINITAUR_DOMAIN,
};
