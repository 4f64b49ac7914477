//! Tools of c3c: scenario generators, rendering, plots and benchmarks.

pub mod bench;
pub mod bench_exec;
pub mod isolate;
pub mod plots;
pub mod provenance;
pub mod render;
pub mod scenarios;

/// The shipped Minitaur domain, for generators and benchmarks that need it without a file.
pub const MINITAUR_DOMAIN: &str = include_str!("../../../domains/minitaur.c3");
