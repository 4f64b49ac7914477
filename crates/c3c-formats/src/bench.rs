//! `c3c-bench/1`: the `summary.json` of `c3c bench known|doorways|execute`, and the `--json`
//! summary of `c3c bench DOMAIN PROBLEM...`.

use super::plan::Contracts;
use super::Format;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// A benchmark summary: of a sweep, or of problem files.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(untagged)]
pub enum Bench {
    Sweep(Box<SweepSummary>),
    Files(FilesSummary),
    Execute(ExecuteSummary),
}

impl Format for Bench {
    const FORMAT: &'static str = "c3c-bench/1";
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum Scenario {
    /// The known-environment experiment.
    Known,
    /// The doorways experiment.
    Doorways,
    /// Given problem files.
    Files,
    /// The known-environment and doorways scenarios executed (`c3c bench execute`).
    Execute,
}

/// `summary.json` of `c3c bench known|doorways`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct SweepSummary {
    /// The version of c3c that ran the sweep.
    pub c3c_version: String,
    pub config: SweepConfig,
    pub files: SweepFiles,
    /// Always `"c3c-bench/1"`.
    #[serde(deserialize_with = "super::check_format::<_, Bench>")]
    #[schemars(extend("const" = "c3c-bench/1"))]
    pub format: String,
    /// Runs whose plan failed re-validation (a bug in c3c).
    pub invalid_plans: usize,
    /// Where the runs come from (absent in summaries written before it was recorded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub provenance: Option<Provenance>,
    /// Rows of `runs.csv` per protocol.
    pub rows: Rows,
    /// Rows of `runs.csv`.
    pub runs: usize,
    pub scenario: Scenario,
    /// The local mode's success rate per obstacle count (known environment only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub success_rate: Option<Vec<SuccessRate>>,
    /// Per point and mode, over the solved runs of the `main` protocol.
    pub summary: Vec<Summary>,
    /// Wall-clock time of the sweep, s.
    pub wall_time_s: f64,
}

/// The `--json` summary of `c3c bench DOMAIN PROBLEM...`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct FilesSummary {
    /// Always `"c3c-bench/1"`.
    #[serde(deserialize_with = "super::check_format::<_, Bench>")]
    #[schemars(extend("const" = "c3c-bench/1"))]
    pub format: String,
    /// Always `files`.
    pub scenario: Scenario,
    /// Seeds 0..N per problem and mode.
    pub seeds: u64,
    pub summary: Vec<Summary>,
    /// Time limit per run, s.
    pub timeout_s: f64,
}

/// Where the runs of a sweep come from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Provenance {
    /// The commit c3c was built from (`unknown` outside a git checkout).
    pub commit: String,
    /// The hosts the runs ran on (one for a sweep, those of every shard for a merge).
    pub hosts: Vec<String>,
    /// The options that decide the runs' outcomes, as in the `options` column of `runs.csv`.
    pub options: String,
    /// The shards merged (`K/N` each; empty for a sweep run in one piece).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub shards: Vec<String>,
}

/// The resolved configuration of a sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct SweepConfig {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub doorways: Option<Vec<usize>>,
    /// Worker threads.
    pub jobs: usize,
    /// Per-run memory limit, MB: the address space of each run's process; a run that runs out is classed `out-of-memory`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub memory_limit_mb: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub objects: Option<Vec<usize>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub obstacles: Option<Vec<usize>>,
    /// The seed of the order the worlds are run in (outputs are sorted, whatever the order).
    #[serde(default)]
    pub order_seed: u64,
    pub quick: bool,
    /// Local-mode retries per world the global mode solved.
    pub retries: usize,
    /// How retry planner seeds are made (known environment only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub retry_planner_seed: Option<String>,
    pub scenario: Scenario,
    pub seeds: u64,
    /// `K/N`: the K-th of N slices of the sweep's worlds (absent: the whole sweep).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<String>,
    pub timeout_s: f64,
    /// Draws of a world at most.
    pub tries: u32,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct SweepFiles {
    /// `runs.csv`.
    pub csv: String,
    /// The figure files, in the output directory.
    pub figures: Vec<String>,
    /// `worlds/`.
    pub worlds: String,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
pub struct Rows {
    pub main: usize,
    pub redraw: usize,
    pub retry: usize,
}

/// Median and 5th / 95th percentiles; `null` without values.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Stat {
    pub median: Option<f64>,
    pub p5: Option<f64>,
    pub p95: Option<f64>,
}

/// Statistics of one (point, mode) over its solved `main` runs. The point is given by the
/// fields of its scenario: `obstacles`, `doorways` and `objects`, or `problem`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Summary {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub doorways: Option<usize>,
    pub mode: Contracts,
    pub node_expansions: Stat,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub objects: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub obstacles: Option<usize>,
    pub plan_cost: Stat,
    pub plan_length: Stat,
    pub planning_time_s: Stat,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub problem: Option<String>,
    /// `main` runs at this point and mode.
    pub runs: usize,
    pub samples: Stat,
    /// Of those, solved.
    pub solved: usize,
    pub time_per_expansion_s: Stat,
}

/// The local mode's success rate at one obstacle count, with a 95 % Wilson score interval.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct SuccessRate {
    /// Local-mode retries.
    pub attempts: usize,
    pub obstacles: usize,
    /// successes / attempts (`null` without attempts).
    pub rate: Option<f64>,
    /// Draws the global mode did not solve, and so redrew.
    pub redraws: usize,
    pub successes: usize,
    pub wilson_high: Option<f64>,
    pub wilson_low: Option<f64>,
    /// Worlds at this obstacle count.
    pub worlds: usize,
    /// Worlds the global mode solved (those get retries).
    pub worlds_solved_by_global: usize,
}

/// `summary.json` of `c3c bench execute` (format `c3c-bench/1`, scenario `execute`): executed
/// runs of the known-environment and doorways scenarios, per contract mode.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct ExecuteSummary {
    /// Always `"c3c-bench/1"`.
    #[serde(deserialize_with = "super::check_format::<_, Bench>")]
    #[schemars(extend("const" = "c3c-bench/1"))]
    pub format: String,
    /// Always `execute`.
    pub scenario: Scenario,
    pub quick: bool,
    /// Seeds 0..N per scenario, mode and unknown-obstacle setting.
    pub seeds: u64,
    /// Random unknown cylinders in the runs that have them.
    pub unknown_cylinders: usize,
    /// Planning time limit per (re)plan, s.
    pub timeout_s: f64,
    /// Per (scenario, unknown obstacles, mode), then per mode over everything (`scenario`
    /// `all`).
    pub summary: Vec<ExecuteRow>,
    /// Wall-clock time of the benchmark, s.
    pub wall_time_s: f64,
}

/// Executed runs of one group.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct ExecuteRow {
    /// `known`, `doorways` or `all`.
    pub scenario: String,
    /// `none`, `random` or `all`.
    pub unknown: String,
    pub mode: Contracts,
    pub runs: usize,
    /// Runs whose first plan was found (the others are not executed).
    pub planned: usize,
    pub goal_reached: usize,
    pub collisions: usize,
    /// Motions the route fallback finished.
    pub route_fallbacks: u64,
    pub replans: crate::run::ReplanCauses,
    /// Push steps executed, and the pushed bodies' pose errors at their ends.
    pub pushes: usize,
    pub push_error_m: ErrorStat,
    pub push_error_deg: ErrorStat,
}

/// The largest value and the 95th percentile; `null` without values.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct ErrorStat {
    pub max: Option<f64>,
    pub p95: Option<f64>,
}
