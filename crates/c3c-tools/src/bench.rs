//! `c3c bench`: the paper's experiments (section 5) as sweeps, and planning statistics over
//! many seeds for given problem files.
//!
//! - `c3c bench known` sweeps the known-environment scenario over the number of obstacles,
//!   `c3c bench doorways` the doorways scenario over doorways and movable objects; both run
//!   every world in both contract modes and write `runs.csv` (one row per run),
//!   `summary.json` (medians and percentiles per point) and the figures (PNG and SVG).
//! - `c3c bench DOMAIN PROBLEM...` plans given files over seeds in both modes.
//!
//! Timing belongs here, never in tests: runs are independent and spread over all cores with
//! rayon; each run reports its own wall-clock planning time, under a per-run time limit.
//!
//! The known-environment success-rate protocol is the paper's: for every world the global mode
//! solved, the local mode plans [`DEFAULT_RETRIES`] more times with other planner seeds under
//! the same limit; the success rate per obstacle count is successes / attempts over those
//! retries (CSV rows with `protocol` = `retry`).
//!
//! Library code: sweeps, statistics, tables and figures return values or errors; the `c3c`
//! binary parses the arguments, prints and chooses the exit code.

use crate::isolate::{Ending, Report};
use crate::plots::{self, Figure, Scale, Series};
use c3c_formats::bench as format;
use c3c_providers::contracts::Mode;
use c3c_search::planning::{Options, Status};
use c3c_task::Instance;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Local-mode retries per world the global mode solved (the paper's 10).
pub const DEFAULT_RETRIES: usize = 10;
/// Retry `k` (1, 2, ...) of world seed `s` plans with planner seed `RETRY_SEED_STRIDE * k + s`.
pub const RETRY_SEED_STRIDE: u64 = 1_000_000;
/// The columns of `runs.csv`, in order.
pub const CSV_HEADER: &str = "scenario,problem,obstacles,doorways,objects,seed,draw,planner_seed,mode,protocol,status,planning_time_s,node_expansions,time_per_expansion_s,samples,plan_length,plan_cost,valid,error,peak_memory_bytes,c3c_version,commit,host,options";

/// How a run failed, apart from its plan status: it ran out of time, passed the memory limit,
/// or crashed (a panic in c3c, caught; the status is then `unsolved`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum ErrorClass {
    #[default]
    None,
    Timeout,
    OutOfMemory,
    Crash,
}

impl ErrorClass {
    /// The `error` column of `runs.csv` (empty for none).
    pub fn name(self) -> &'static str {
        match self {
            ErrorClass::None => "",
            ErrorClass::Timeout => "timeout",
            ErrorClass::OutOfMemory => "out-of-memory",
            ErrorClass::Crash => "crash",
        }
    }

    fn parse(s: &str) -> Option<ErrorClass> {
        [
            ErrorClass::None,
            ErrorClass::Timeout,
            ErrorClass::OutOfMemory,
            ErrorClass::Crash,
        ]
        .into_iter()
        .find(|e| e.name() == s)
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Scenario {
    Known,
    Doorways,
    Files,
}

impl Scenario {
    pub fn name(self) -> &'static str {
        match self {
            Scenario::Known => "known",
            Scenario::Doorways => "doorways",
            Scenario::Files => "files",
        }
    }
}

/// Why a run was made.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Protocol {
    /// One run per world, seed and mode: the runs behind the medians.
    Main,
    /// Known environment: a local-mode run with another planner seed on a world the global
    /// mode solved (the success-rate protocol).
    Retry,
    /// Known environment: a global-mode run on a draw of a world that it did not solve, after
    /// which the world was drawn again.
    Redraw,
}

impl Protocol {
    pub fn name(self) -> &'static str {
        match self {
            Protocol::Main => "main",
            Protocol::Retry => "retry",
            Protocol::Redraw => "redraw",
        }
    }
}

pub fn status_name(s: Status) -> &'static str {
    match s {
        Status::Solved => "solved",
        Status::Unsolved => "unsolved",
        Status::Infeasible => "infeasible",
    }
}

/// Where a run sits in a sweep: the scenario's parameters (or the problem, for files).
#[derive(Clone, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Point {
    pub doorways: Option<usize>,
    pub objects: Option<usize>,
    pub obstacles: Option<usize>,
    pub problem: Option<String>,
}

impl Point {
    pub fn label(&self) -> String {
        let mut parts = vec![];
        if let Some(p) = &self.problem {
            parts.push(p.clone());
        }
        if let Some(n) = self.obstacles {
            parts.push(format!("obstacles={n}"));
        }
        if let Some(d) = self.doorways {
            parts.push(format!("doorways={d}"));
        }
        if let Some(o) = self.objects {
            parts.push(format!("objects={o}"));
        }
        parts.join(" ")
    }
}

/// One planning run: one row of `runs.csv`.
#[derive(Clone, Debug)]
pub struct Run {
    pub scenario: Scenario,
    pub problem: String,
    pub obstacles: Option<usize>,
    pub doorways: Option<usize>,
    pub objects: Option<usize>,
    /// The world's seed (for files, the planner seed).
    pub seed: u64,
    /// Known environment: which draw of the world this is (1 = the first).
    pub draw: Option<u32>,
    pub planner_seed: u64,
    pub mode: Mode,
    pub protocol: Protocol,
    pub status: Status,
    pub planning_time_s: f64,
    pub node_expansions: u64,
    pub time_per_expansion_s: f64,
    pub samples: u64,
    pub plan_length: usize,
    pub plan_cost: f64,
    /// False if the plan found failed re-validation (a bug in c3c).
    pub valid: bool,
    pub error: ErrorClass,
    /// Peak resident set size of the run's process, bytes (`None` for a run in-process).
    pub peak_memory_bytes: Option<u64>,
    pub c3c_version: String,
    pub commit: String,
    pub host: String,
    /// The options that decide the outcome (`;`-separated `key=value`).
    pub options: String,
}

impl Run {
    pub fn point(&self) -> Point {
        Point {
            doorways: self.doorways,
            objects: self.objects,
            obstacles: self.obstacles,
            problem: (self.scenario == Scenario::Files).then(|| self.problem.clone()),
        }
    }
}

/// What is fixed for the runs on one world.
#[derive(Clone, Debug)]
struct Tag {
    scenario: Scenario,
    problem: String,
    obstacles: Option<usize>,
    doorways: Option<usize>,
    objects: Option<usize>,
    seed: u64,
    draw: Option<u32>,
}

/// What every run of a sweep shares: its limits, where it runs and what it records.
#[derive(Clone, Debug)]
pub struct RunEnv {
    pub timeout: Duration,
    /// The address-space limit of a run's process, bytes (`--memory-limit`).
    pub memory_limit: Option<u64>,
    /// The `c3c` binary to run each run in (`c3c bench run-one`, see [`crate::isolate`]);
    /// `None`: in this process, with no peak memory and no memory limit.
    pub isolate: Option<PathBuf>,
    pub options: String,
    pub host: String,
}

impl RunEnv {
    pub fn new(
        timeout_s: f64,
        memory_limit_mb: Option<f64>,
        isolate: Option<PathBuf>,
        options: String,
    ) -> RunEnv {
        RunEnv {
            timeout: Duration::from_secs_f64(timeout_s),
            memory_limit: memory_limit_mb.map(|mb| (mb * 1e6) as u64),
            isolate,
            options,
            host: crate::provenance::host(),
        }
    }

    /// The wall-clock time a run's process gets before it is killed: its time limit, then as
    /// long again (at least 30 s) for compiling, validating and reporting.
    fn process_limit(&self) -> Duration {
        self.timeout + self.timeout.max(Duration::from_secs(30))
    }
}

/// Plans `inst` once: the report of a run (in this process, or in `c3c bench run-one`).
pub fn plan_report(inst: &Instance, mode: Mode, planner_seed: u64, timeout: Duration) -> Report {
    let opts = Options {
        mode,
        seed: planner_seed,
        timeout: Some(timeout),
        ..Options::default()
    };
    let (o, errors) = c3c_search::driver::plan(inst, &opts);
    let timed_out = o.explanation.as_ref().is_some_and(|e| {
        e.budgets
            .iter()
            .any(|b| matches!(b, c3c_search::planning::Budget::Timeout { .. }))
    });
    Report {
        status: status_name(o.status).into(),
        planning_time_s: o.stats.planning_time_s,
        node_expansions: o.stats.node_expansions,
        time_per_expansion_s: o.stats.time_per_expansion_s,
        samples: o.stats.samples,
        plan_length: o.steps.len(),
        plan_cost: o.stats.plan_cost,
        valid: errors.is_empty(),
        timed_out,
    }
}

/// `c3c bench run-one`: compiles a generated problem (for the shipped Minitaur domain) and
/// plans it once.
pub fn run_one(
    name: &str,
    text: &str,
    mode: Mode,
    planner_seed: u64,
    timeout_s: f64,
) -> Result<Report, String> {
    let inst = compile_generated(name, text)?;
    Ok(plan_report(
        &inst,
        mode,
        planner_seed,
        Duration::from_secs_f64(timeout_s),
    ))
}

fn parse_status(s: &str) -> Option<Status> {
    [Status::Solved, Status::Unsolved, Status::Infeasible]
        .into_iter()
        .find(|x| status_name(*x) == s)
}

/// The problem a run plans: compiled, and its text when it can run in a child process.
struct Work<'a> {
    inst: &'a Instance,
    text: Option<&'a str>,
}

/// Plans once and measures. With [`RunEnv::isolate`] and the problem's text, in a child
/// process (peak memory measured, memory limit enforced, a crash contained); otherwise in this
/// process, a panic caught and recorded as a crash.
fn measure(
    work: &Work,
    tag: &Tag,
    mode: Mode,
    planner_seed: u64,
    protocol: Protocol,
    env: &RunEnv,
) -> Result<Run, String> {
    let failed = || Report {
        status: status_name(Status::Unsolved).into(),
        planning_time_s: 0.0,
        node_expansions: 0,
        time_per_expansion_s: 0.0,
        samples: 0,
        plan_length: 0,
        plan_cost: 0.0,
        valid: true,
        timed_out: false,
    };
    let (report, error, peak) = match (&env.isolate, work.text) {
        (Some(exe), Some(text)) => {
            let args: Vec<String> = [
                "bench",
                "run-one",
                "--name",
                &tag.problem,
                "--mode",
                mode.name(),
                "--seed",
                &planner_seed.to_string(),
                "--timeout",
                &env.timeout.as_secs_f64().to_string(),
            ]
            .iter()
            .map(|s| s.to_string())
            .collect();
            let done =
                crate::isolate::run(exe, &args, text, env.memory_limit, env.process_limit())?;
            let (report, error) = match done.ending {
                Ending::Reported(r) => {
                    let e = if r.timed_out {
                        ErrorClass::Timeout
                    } else {
                        ErrorClass::None
                    };
                    (r, e)
                }
                Ending::Killed => (failed(), ErrorClass::Timeout),
                Ending::OutOfMemory => (failed(), ErrorClass::OutOfMemory),
                Ending::Crashed(why) => {
                    eprintln!(
                        "warning: run {} {} seed {planner_seed} crashed: {why}",
                        tag.problem,
                        mode.name()
                    );
                    (failed(), ErrorClass::Crash)
                }
            };
            (report, error, done.peak_rss_bytes)
        }
        _ => {
            let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                plan_report(work.inst, mode, planner_seed, env.timeout)
            }));
            match result {
                Ok(r) => {
                    let e = if r.timed_out {
                        ErrorClass::Timeout
                    } else {
                        ErrorClass::None
                    };
                    (r, e, None)
                }
                Err(_) => (failed(), ErrorClass::Crash, None),
            }
        }
    };
    let status = parse_status(&report.status)
        .ok_or_else(|| format!("a run reported the status `{}`", report.status))?;
    Ok(Run {
        scenario: tag.scenario,
        problem: tag.problem.clone(),
        obstacles: tag.obstacles,
        doorways: tag.doorways,
        objects: tag.objects,
        seed: tag.seed,
        draw: tag.draw,
        planner_seed,
        mode,
        protocol,
        status,
        planning_time_s: report.planning_time_s,
        node_expansions: report.node_expansions,
        time_per_expansion_s: report.time_per_expansion_s,
        samples: report.samples,
        plan_length: report.plan_length,
        plan_cost: report.plan_cost,
        valid: report.valid,
        error,
        peak_memory_bytes: peak,
        c3c_version: crate::provenance::version().into(),
        commit: crate::provenance::commit().into(),
        host: env.host.clone(),
        options: env.options.clone(),
    })
}

/// Reads, checks and compiles a generated problem for the shipped Minitaur domain.
pub fn compile_generated(name: &str, text: &str) -> Result<Instance, String> {
    let loaded = c3c_search::driver::load_text(
        ("domains/minitaur.c3", crate::MINITAUR_DOMAIN),
        Some((&format!("{name}.c3"), text)),
    );
    loaded.instance().map_err(|e| {
        format!(
            "generated problem `{name}` does not compile (a bug in c3c: {e}):\n{}",
            c3c_syntax::diagnostics::render_human(&loaded.diagnostics, &loaded.sources, false)
        )
    })
}

// ---------------------------------------------------------------------------------------------
// Configuration

/// Values of a sweep axis: a comma-separated list (`0,5,10`) or an inclusive range (`0..7`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Axis(pub Vec<usize>);

/// Parses an [`Axis`]: `0,5,10`, `0..7` or `0..=7` (both ranges include 7), or a mix such as
/// `0..3,5`. Values come out sorted and without duplicates.
pub fn parse_axis(s: &str) -> Result<Axis, String> {
    let num = |t: &str| {
        t.trim()
            .parse::<usize>()
            .map_err(|_| format!("`{}` is not a non-negative integer", t.trim()))
    };
    let mut v = vec![];
    for part in s.split(',') {
        let part = part.trim();
        if part.is_empty() {
            continue;
        }
        if let Some((a, b)) = part.split_once("..") {
            let (a, b) = (num(a)?, num(b.strip_prefix('=').unwrap_or(b))?);
            if a > b {
                return Err(format!("the range `{part}` is empty"));
            }
            if b - a > 10_000 {
                return Err(format!("the range `{part}` is too long"));
            }
            v.extend(a..=b);
        } else {
            v.push(num(part)?);
        }
    }
    if v.is_empty() {
        return Err("expected a list such as `0,5,10` or a range such as `0..7`".into());
    }
    v.sort_unstable();
    v.dedup();
    Ok(Axis(v))
}

/// What is asked of a sweep before the defaults are applied (`None`: the default, which
/// depends on `quick`).
#[derive(Clone, Debug, Default)]
pub struct SweepRequest {
    /// Worlds per point: seeds 0..N (default 20; quick: 3 for known, 2 for doorways).
    pub seeds: Option<u64>,
    /// Time limit per run, s (default 60; quick: 5).
    pub timeout: Option<f64>,
    /// A small configuration that finishes in about a minute on 2 cores.
    pub quick: bool,
    /// Output directory (default `bench-out/SCENARIO`, or `bench-out/SCENARIO-quick`).
    pub out: Option<PathBuf>,
    /// Parallel runs (default: all cores).
    pub jobs: Option<usize>,
    /// No progress bar.
    pub quiet: bool,
    /// `(K, N)`: run only the K-th (1-based) of N slices of the worlds.
    pub shard: Option<(usize, usize)>,
    /// The seed of the order the worlds run in.
    pub order_seed: u64,
    /// Per-run memory limit, MB.
    pub memory_limit_mb: Option<f64>,
    /// The `c3c` binary each run runs in (`c3c bench run-one`; `None`: in this process, with
    /// no peak memory and no memory limit).
    pub isolate: Option<PathBuf>,
}

/// Parses `K/N` (`1 <= K <= N <= 10000`), the slice of `--shard`.
pub fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let bad = || format!("must be K/N with 1 <= K <= N <= 10000, not `{s}`");
    let (k, n) = s.split_once('/').ok_or_else(bad)?;
    let (k, n) = (
        k.trim().parse::<usize>().map_err(|_| bad())?,
        n.trim().parse::<usize>().map_err(|_| bad())?,
    );
    if k == 0 || k > n || n > 10_000 {
        return Err(bad());
    }
    Ok((k, n))
}

/// A resolved sweep configuration (quick defaults applied, values checked).
#[derive(Clone, Debug)]
pub struct Config {
    pub scenario: Scenario,
    pub quick: bool,
    pub obstacles: Option<Vec<usize>>,
    pub doorways: Option<Vec<usize>>,
    pub objects: Option<Vec<usize>>,
    pub seeds: u64,
    pub timeout_s: f64,
    pub retries: usize,
    pub tries: u32,
    /// Worker threads (0: one per core).
    pub jobs: usize,
    pub out: PathBuf,
    pub quiet: bool,
    /// `(K, N)`: only the K-th of N slices of the worlds.
    pub shard: Option<(usize, usize)>,
    pub order_seed: u64,
    pub memory_limit_mb: Option<f64>,
    /// The `c3c` binary each run runs in (`None`: in this process).
    pub isolate: Option<PathBuf>,
}

impl Config {
    /// The options that decide the runs' outcomes (not where they run, nor how many at once):
    /// the `options` column of `runs.csv`, equal on every shard of a sweep.
    pub fn options(&self) -> String {
        let list = |v: &Option<Vec<usize>>| {
            v.as_ref()
                .map(|v| {
                    v.iter()
                        .map(|x| x.to_string())
                        .collect::<Vec<_>>()
                        .join(" ")
                })
                .unwrap_or_default()
        };
        let mut parts = vec![format!("scenario={}", self.scenario.name())];
        if self.obstacles.is_some() {
            parts.push(format!("obstacles={}", list(&self.obstacles)));
        }
        if self.doorways.is_some() {
            parts.push(format!("doorways={}", list(&self.doorways)));
        }
        if self.objects.is_some() {
            parts.push(format!("objects={}", list(&self.objects)));
        }
        parts.push(format!("seeds={}", self.seeds));
        parts.push(format!("timeout_s={}", self.timeout_s));
        if self.scenario == Scenario::Known {
            parts.push(format!("retries={}", self.retries));
            parts.push(format!("tries={}", self.tries));
        }
        parts.push(format!(
            "memory_limit_mb={}",
            self.memory_limit_mb
                .map_or("none".to_string(), |m| m.to_string())
        ));
        parts.join(";")
    }

    fn env(&self) -> RunEnv {
        RunEnv::new(
            self.timeout_s,
            self.memory_limit_mb,
            self.isolate.clone(),
            self.options(),
        )
    }

    /// Whether world number `i` (in the canonical order) belongs to this run's shard.
    fn in_shard(&self, i: usize) -> bool {
        self.shard.is_none_or(|(k, n)| i % n == k - 1)
    }
}

/// The worlds of this shard, in the order they run: the canonical list (sorted) is sliced
/// (world `i` goes to shard `i mod N + 1`), then shuffled with the sweep's order seed.
fn shard_and_shuffle<T: Ord + Clone>(cfg: &Config, mut units: Vec<T>) -> Vec<T> {
    use rand::{RngExt, SeedableRng};
    units.sort();
    let mut mine: Vec<T> = units
        .into_iter()
        .enumerate()
        .filter(|(i, _)| cfg.in_shard(*i))
        .map(|(_, u)| u)
        .collect();
    let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(cfg.order_seed ^ 0x6f72_6465_7200);
    for i in (1..mine.len()).rev() {
        let j = rng.random_range(0..=i);
        mine.swap(i, j);
    }
    mine
}

/// The order of `runs.csv`, whatever order the runs ran in.
fn sort_runs(runs: &mut [Run]) {
    runs.sort_by(|a, b| {
        (
            a.scenario,
            &a.problem,
            a.obstacles,
            a.doorways,
            a.objects,
            a.seed,
            a.draw,
            a.mode.name(),
            a.planner_seed,
        )
            .cmp(&(
                b.scenario,
                &b.problem,
                b.obstacles,
                b.doorways,
                b.objects,
                b.seed,
                b.draw,
                b.mode.name(),
                b.planner_seed,
            ))
    });
}

fn check_common(c: &SweepRequest, seeds: u64, timeout: f64) -> Result<(u64, f64), String> {
    let seeds = c.seeds.unwrap_or(seeds);
    let timeout = c.timeout.unwrap_or(timeout);
    if seeds == 0 {
        return Err("--seeds must be at least 1".into());
    }
    if !(timeout.is_finite() && timeout > 0.0 && timeout < 1e7) {
        return Err("--timeout must be a positive number of seconds".into());
    }
    if c.jobs == Some(0) {
        return Err("--jobs must be at least 1".into());
    }
    if let Some(m) = c.memory_limit_mb {
        if !(m.is_finite() && m > 0.0) {
            return Err("--memory-limit must be a positive number of MB".into());
        }
        if c.isolate.is_none() || !crate::isolate::SUPPORTED {
            return Err(
                "--memory-limit needs the runs in child processes (the c3c binary, on Unix)".into(),
            );
        }
    }
    Ok((seeds, timeout))
}

/// The known-environment sweep: obstacle counts (`None`: the default axis), local-mode
/// retries, draws per world at most; defaults applied and values checked.
pub fn known_config(
    obstacles: Option<&Axis>,
    retries: usize,
    tries: u32,
    common: &SweepRequest,
) -> Result<Config, String> {
    let q = common.quick;
    let (seeds, timeout) =
        check_common(common, if q { 3 } else { 20 }, if q { 5.0 } else { 60.0 })?;
    let obstacles = match obstacles {
        Some(Axis(v)) => v.clone(),
        None if q => vec![0, 10, 20],
        None => vec![0, 5, 10, 15, 20],
    };
    let max = crate::scenarios::MAX_KNOWN_OBSTACLES;
    if let Some(n) = obstacles.iter().find(|n| **n > max) {
        return Err(format!("--obstacles takes 0 to {max}, not {n}"));
    }
    if tries == 0 {
        return Err("--tries must be at least 1".into());
    }
    Ok(Config {
        scenario: Scenario::Known,
        quick: q,
        obstacles: Some(obstacles),
        doorways: None,
        objects: None,
        seeds,
        timeout_s: timeout,
        retries,
        tries,
        jobs: common.jobs.unwrap_or(0),
        out: out_dir(common, "known"),
        quiet: common.quiet,
        shard: common.shard,
        order_seed: common.order_seed,
        memory_limit_mb: common.memory_limit_mb,
        isolate: common.isolate.clone(),
    })
}

/// The doorways sweep: doorway and object counts (`None`: the default axes); defaults applied
/// and values checked.
pub fn doorways_config(
    doorways: Option<&Axis>,
    objects: Option<&Axis>,
    common: &SweepRequest,
) -> Result<Config, String> {
    let q = common.quick;
    let (seeds, timeout) =
        check_common(common, if q { 2 } else { 20 }, if q { 5.0 } else { 60.0 })?;
    let doorways = doorways.map(|d| d.0.clone()).unwrap_or(vec![1, 3, 5]);
    if let Some(d) = doorways.iter().find(|d| ![1, 3, 5].contains(*d)) {
        return Err(format!("--doorways takes 1, 3 or 5, not {d}"));
    }
    let objects = match objects {
        Some(Axis(v)) => v.clone(),
        None if q => vec![0, 1, 3, 5],
        None => (0..=7).collect(),
    };
    if let Some(o) = objects.iter().find(|o| **o > 7) {
        return Err(format!("--objects takes 0 to 7, not {o}"));
    }
    Ok(Config {
        scenario: Scenario::Doorways,
        quick: q,
        obstacles: None,
        doorways: Some(doorways),
        objects: Some(objects),
        seeds,
        timeout_s: timeout,
        retries: 0,
        tries: 1,
        jobs: common.jobs.unwrap_or(0),
        out: out_dir(common, "doorways"),
        quiet: common.quiet,
        shard: common.shard,
        order_seed: common.order_seed,
        memory_limit_mb: common.memory_limit_mb,
        isolate: common.isolate.clone(),
    })
}

fn out_dir(c: &SweepRequest, scenario: &str) -> PathBuf {
    c.out.clone().unwrap_or_else(|| {
        PathBuf::from("bench-out").join(if c.quick {
            format!("{scenario}-quick")
        } else {
            scenario.to_string()
        })
    })
}

/// A thread pool of `jobs` workers (0: one per core).
pub fn worker_pool(jobs: usize) -> Result<rayon::ThreadPool, String> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| format!("cannot start the worker threads: {e}"))
}

/// A progress bar on standard error (hidden with `quiet`, or when it is not a terminal).
pub fn progress(len: u64, prefix: &'static str, quiet: bool) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::stderr());
    if let Ok(style) = ProgressStyle::with_template(
        "{prefix:.bold} [{elapsed_precise}] {wide_bar:.cyan/blue} {pos}/{len} runs (eta {eta})",
    ) {
        pb.set_style(style.progress_chars("=> "));
    }
    pb.set_prefix(prefix);
    pb
}

// ---------------------------------------------------------------------------------------------
// Sweeps

fn write_world(dir: &Path, name: &str, text: &str) -> Result<(), String> {
    let path = dir.join(format!("{name}.c3"));
    std::fs::write(&path, text).map_err(|e| format!("cannot write `{}`: {e}", path.display()))
}

/// The known-environment sweep: main runs in both modes, redraws, and local retries.
pub fn known_sweep(cfg: &Config, worlds_dir: &Path, pb: &ProgressBar) -> Result<Vec<Run>, String> {
    let env = cfg.env();
    let mut worlds: Vec<(usize, u64)> = vec![];
    for n in cfg.obstacles.iter().flatten() {
        worlds.extend((0..cfg.seeds).map(|s| (*n, s)));
    }
    let worlds = shard_and_shuffle(cfg, worlds);
    pb.set_length(worlds.len() as u64 * (2 + cfg.retries as u64));
    let per_world: Result<Vec<Vec<Run>>, String> = worlds
        .par_iter()
        .map(|&(n, seed)| {
            let name = format!("known-{n}-{seed}");
            let mut runs = vec![];
            let mut chosen = None;
            for attempt in 0..cfg.tries {
                let text = crate::scenarios::known_attempt(n, seed, attempt);
                let inst = compile_generated(&name, &text)?;
                let tag = Tag {
                    scenario: Scenario::Known,
                    problem: name.clone(),
                    obstacles: Some(n),
                    doorways: None,
                    objects: None,
                    seed,
                    draw: Some(attempt + 1),
                };
                let work = Work {
                    inst: &inst,
                    text: Some(&text),
                };
                let mut g = measure(&work, &tag, Mode::Global, seed, Protocol::Main, &env)?;
                pb.inc(1);
                if g.status == Status::Solved || attempt + 1 == cfg.tries {
                    chosen = Some((inst, text, tag, g));
                    break;
                }
                g.protocol = Protocol::Redraw;
                runs.push(g);
                pb.inc_length(1);
            }
            let Some((inst, text, tag, g)) = chosen else {
                return Err("--tries must be at least 1".to_string());
            };
            write_world(worlds_dir, &name, &text)?;
            let solved = g.status == Status::Solved;
            runs.push(g);
            let mut local = vec![(seed, Protocol::Main)];
            if solved {
                local.extend(
                    (1..=cfg.retries as u64)
                        .map(|k| (RETRY_SEED_STRIDE * k + seed, Protocol::Retry)),
                );
            } else {
                pb.dec_length(cfg.retries as u64);
            }
            let work = Work {
                inst: &inst,
                text: Some(&text),
            };
            let more: Result<Vec<Run>, String> = local
                .par_iter()
                .map(|&(ps, protocol)| {
                    let r = measure(&work, &tag, Mode::Local, ps, protocol, &env);
                    pb.inc(1);
                    r
                })
                .collect();
            runs.extend(more?);
            Ok(runs)
        })
        .collect();
    let mut runs: Vec<Run> = per_world?.into_iter().flatten().collect();
    sort_runs(&mut runs);
    Ok(runs)
}

/// The doorways sweep: every (doorways, objects, seed) world in both modes.
pub fn doorways_sweep(
    cfg: &Config,
    worlds_dir: &Path,
    pb: &ProgressBar,
) -> Result<Vec<Run>, String> {
    let env = cfg.env();
    let mut worlds: Vec<(usize, usize, u64)> = vec![];
    for d in cfg.doorways.iter().flatten() {
        for o in cfg.objects.iter().flatten() {
            worlds.extend((0..cfg.seeds).map(|s| (*d, *o, s)));
        }
    }
    let worlds = shard_and_shuffle(cfg, worlds);
    pb.set_length(worlds.len() as u64 * 2);
    let per_world: Result<Vec<Vec<Run>>, String> = worlds
        .par_iter()
        .map(|&(d, o, seed)| {
            let name = format!("doorways-{d}-{o}-{seed}");
            let text = crate::scenarios::doorways(d, o, seed)?;
            let inst = compile_generated(&name, &text)?;
            write_world(worlds_dir, &name, &text)?;
            let tag = Tag {
                scenario: Scenario::Doorways,
                problem: name,
                obstacles: None,
                doorways: Some(d),
                objects: Some(o),
                seed,
                draw: None,
            };
            let work = Work {
                inst: &inst,
                text: Some(&text),
            };
            [Mode::Global, Mode::Local]
                .par_iter()
                .map(|m| {
                    let r = measure(&work, &tag, *m, seed, Protocol::Main, &env);
                    pb.inc(1);
                    r
                })
                .collect()
        })
        .collect();
    let mut runs: Vec<Run> = per_world?.into_iter().flatten().collect();
    sort_runs(&mut runs);
    Ok(runs)
}

/// Every (problem, mode, seed) of compiled problem files.
pub fn files_runs(
    insts: &[Instance],
    modes: &[Mode],
    seeds: u64,
    env: &RunEnv,
    pb: &ProgressBar,
) -> Result<Vec<Run>, String> {
    let mut jobs = vec![];
    for (i, _) in insts.iter().enumerate() {
        for m in modes {
            jobs.extend((0..seeds).map(|s| (i, *m, s)));
        }
    }
    pb.set_length(jobs.len() as u64);
    jobs.par_iter()
        .map(|&(i, mode, seed)| {
            let tag = Tag {
                scenario: Scenario::Files,
                problem: insts[i].problem.name.clone(),
                obstacles: None,
                doorways: None,
                objects: None,
                seed,
                draw: None,
            };
            let work = Work {
                inst: &insts[i],
                text: None,
            };
            let r = measure(&work, &tag, mode, seed, Protocol::Main, env);
            pb.inc(1);
            r
        })
        .collect()
}

// ---------------------------------------------------------------------------------------------
// Statistics

/// The q-quantile (0..=1) of a sample, interpolating linearly between order statistics (so the
/// median of an even-sized sample is the mean of the middle two); NaN for an empty one.
pub fn quantile(values: &[f64], q: f64) -> f64 {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| !x.is_nan()).collect();
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let pos = q.clamp(0.0, 1.0) * (v.len() - 1) as f64;
    let (lo, hi) = (pos.floor() as usize, pos.ceil() as usize);
    v[lo] + (v[hi] - v[lo]) * (pos - lo as f64)
}

/// Median and 5th / 95th percentiles (NaN, written `null` in JSON, when there is no value).
#[derive(Clone, Copy, Debug)]
pub struct Stat {
    pub median: f64,
    pub p5: f64,
    pub p95: f64,
}

impl Stat {
    pub fn of(values: &[f64]) -> Stat {
        Stat {
            median: quantile(values, 0.5),
            p5: quantile(values, 0.05),
            p95: quantile(values, 0.95),
        }
    }
}

/// Statistics of one (point, mode) over its solved main runs.
#[derive(Clone, Debug)]
pub struct Summary {
    pub point: Point,
    pub mode: Mode,
    pub runs: usize,
    pub solved: usize,
    pub planning_time_s: Stat,
    pub node_expansions: Stat,
    pub time_per_expansion_s: Stat,
    pub samples: Stat,
    pub plan_length: Stat,
    pub plan_cost: Stat,
}

fn mode_rank(m: Mode) -> u8 {
    match m {
        Mode::Global => 0,
        Mode::Local => 1,
    }
}

/// Per (point, mode), in order: statistics over the solved runs of the `main` protocol.
pub fn summarize(runs: &[Run]) -> Vec<Summary> {
    let mut keys: Vec<(Point, u8, Mode)> = runs
        .iter()
        .filter(|r| r.protocol == Protocol::Main)
        .map(|r| (r.point(), mode_rank(r.mode), r.mode))
        .collect();
    keys.sort_by(|a, b| (&a.0, a.1).cmp(&(&b.0, b.1)));
    keys.dedup_by(|a, b| a.0 == b.0 && a.1 == b.1);
    keys.into_iter()
        .map(|(point, _, mode)| {
            let all: Vec<&Run> = runs
                .iter()
                .filter(|r| r.protocol == Protocol::Main && r.mode == mode && r.point() == point)
                .collect();
            let solved: Vec<&Run> = all
                .iter()
                .copied()
                .filter(|r| r.status == Status::Solved)
                .collect();
            let stat = |f: &dyn Fn(&Run) -> f64| {
                Stat::of(&solved.iter().map(|r| f(r)).collect::<Vec<f64>>())
            };
            Summary {
                point,
                mode,
                runs: all.len(),
                solved: solved.len(),
                planning_time_s: stat(&|r| r.planning_time_s),
                node_expansions: stat(&|r| r.node_expansions as f64),
                time_per_expansion_s: stat(&|r| r.time_per_expansion_s),
                samples: stat(&|r| r.samples as f64),
                plan_length: stat(&|r| r.plan_length as f64),
                plan_cost: stat(&|r| r.plan_cost),
            }
        })
        .collect()
}

/// The local mode's success rate at one obstacle count (retries on worlds the global mode
/// solved), with a 95 % Wilson score interval.
#[derive(Clone, Debug)]
pub struct SuccessRate {
    pub obstacles: usize,
    /// Worlds at this obstacle count.
    pub worlds: usize,
    /// Worlds the global mode solved (those get retries).
    pub worlds_solved_by_global: usize,
    pub attempts: usize,
    pub successes: usize,
    /// successes / attempts (NaN, `null` in JSON, without attempts).
    pub rate: f64,
    pub wilson_low: f64,
    pub wilson_high: f64,
    /// Draws of a world the global mode did not solve, and so redrew.
    pub redraws: usize,
}

/// The 95 % Wilson score interval of `k` successes in `n` attempts.
pub fn wilson(k: usize, n: usize) -> (f64, f64) {
    if n == 0 {
        return (f64::NAN, f64::NAN);
    }
    let (k, n, z) = (k as f64, n as f64, 1.96f64);
    let p = k / n;
    let d = 1.0 + z * z / n;
    let c = (p + z * z / (2.0 * n)) / d;
    let h = z * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt() / d;
    ((c - h).max(0.0), (c + h).min(1.0))
}

/// Success rates per obstacle count, from a known-environment sweep.
pub fn success_rates(runs: &[Run]) -> Vec<SuccessRate> {
    let mut ns: Vec<usize> = runs.iter().filter_map(|r| r.obstacles).collect();
    ns.sort_unstable();
    ns.dedup();
    ns.into_iter()
        .map(|n| {
            let at = |p: Protocol, m: Mode| {
                runs.iter()
                    .filter(move |r| r.obstacles == Some(n) && r.protocol == p && r.mode == m)
            };
            let retries: Vec<&Run> = at(Protocol::Retry, Mode::Local).collect();
            let successes = retries
                .iter()
                .filter(|r| r.status == Status::Solved)
                .count();
            let (lo, hi) = wilson(successes, retries.len());
            SuccessRate {
                obstacles: n,
                worlds: at(Protocol::Main, Mode::Global).count(),
                worlds_solved_by_global: at(Protocol::Main, Mode::Global)
                    .filter(|r| r.status == Status::Solved)
                    .count(),
                attempts: retries.len(),
                successes,
                rate: if retries.is_empty() {
                    f64::NAN
                } else {
                    successes as f64 / retries.len() as f64
                },
                wilson_low: lo,
                wilson_high: hi,
                redraws: at(Protocol::Redraw, Mode::Global).count(),
            }
        })
        .collect()
}

// ---------------------------------------------------------------------------------------------
// Outputs

pub fn summary_table(sums: &[Summary]) -> String {
    let w = sums
        .iter()
        .map(|s| s.point.label().len())
        .max()
        .unwrap_or(0)
        .max(5);
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{:<w$} {:<7} {:>7} {:>11} {:>11} {:>11} {:>10} {:>12} {:>9}",
        "point",
        "mode",
        "solved",
        "median ms",
        "p5 ms",
        "p95 ms",
        "expansions",
        "ms/expansion",
        "samples"
    );
    // Numbers to a fixed number of decimals, "-" where there is none (no solved run).
    let n = |v: f64, decimals: usize| {
        if v.is_finite() {
            format!("{v:.decimals$}")
        } else {
            "-".to_string()
        }
    };
    for s in sums {
        let _ = writeln!(
            out,
            "{:<w$} {:<7} {:>3}/{:<3} {:>11} {:>11} {:>11} {:>10} {:>12} {:>9}",
            s.point.label(),
            s.mode.name(),
            s.solved,
            s.runs,
            n(s.planning_time_s.median * 1e3, 3),
            n(s.planning_time_s.p5 * 1e3, 3),
            n(s.planning_time_s.p95 * 1e3, 3),
            n(s.node_expansions.median, 0),
            n(s.time_per_expansion_s.median * 1e3, 4),
            n(s.samples.median, 0)
        );
    }
    out
}

pub fn success_table(rates: &[SuccessRate]) -> String {
    let mut out = String::from(
        "local-mode success rate (retries on worlds the global mode solved):\nobstacles  worlds  global solved  successes/attempts   rate   95% interval\n",
    );
    for r in rates {
        let _ = writeln!(
            out,
            "{:>9}  {:>6}  {:>13}  {:>9}/{:<8}  {}",
            r.obstacles,
            r.worlds,
            r.worlds_solved_by_global,
            r.successes,
            r.attempts,
            if r.attempts > 0 {
                format!(
                    "{:>6.1}%  {:.1}-{:.1}%",
                    r.rate * 100.0,
                    r.wilson_low * 100.0,
                    r.wilson_high * 100.0
                )
            } else {
                "     -   -".to_string()
            }
        );
    }
    out
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

fn opt<T: std::fmt::Display>(v: Option<T>) -> String {
    v.map(|x| x.to_string()).unwrap_or_default()
}

/// `runs.csv`: [`CSV_HEADER`], then one row per run.
pub fn csv(runs: &[Run]) -> String {
    let mut out = format!("{CSV_HEADER}\n");
    for r in runs {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{},{},{:.6},{},{:.8},{},{},{:.4},{},{},{},{},{},{},{}",
            r.scenario.name(),
            csv_field(&r.problem),
            opt(r.obstacles),
            opt(r.doorways),
            opt(r.objects),
            r.seed,
            opt(r.draw),
            r.planner_seed,
            r.mode.name(),
            r.protocol.name(),
            status_name(r.status),
            r.planning_time_s,
            r.node_expansions,
            r.time_per_expansion_s,
            r.samples,
            r.plan_length,
            r.plan_cost,
            r.valid,
            r.error.name(),
            opt(r.peak_memory_bytes),
            csv_field(&r.c3c_version),
            csv_field(&r.commit),
            csv_field(&r.host),
            csv_field(&r.options)
        );
    }
    out
}

fn mode_color(m: Mode) -> plotters::style::RGBColor {
    match m {
        Mode::Global => plots::BLUE,
        Mode::Local => plots::ORANGE,
    }
}

/// "k/n solved" at the points where not every main run was solved.
fn solved_notes(rows: &[&Summary], x: &dyn Fn(&Summary) -> Option<usize>) -> Vec<(f64, String)> {
    rows.iter()
        .filter(|s| s.solved < s.runs)
        .filter_map(|s| x(s).map(|v| (v as f64, format!("{}/{} solved", s.solved, s.runs))))
        .collect()
}

/// One series per mode of a known-environment statistic against the obstacle count.
fn known_series(sums: &[Summary], f: &dyn Fn(&Summary) -> Stat, scale: f64) -> Vec<Series> {
    [Mode::Global, Mode::Local]
        .iter()
        .map(|&m| {
            let all: Vec<&Summary> = sums.iter().filter(|s| s.mode == m).collect();
            let rows: Vec<(f64, Stat)> = all
                .iter()
                .filter(|s| s.solved > 0)
                .filter_map(|s| s.point.obstacles.map(|n| (n as f64, f(s))))
                .collect();
            Series {
                label: format!("{} contracts", m.name()),
                color: mode_color(m),
                dashed: false,
                points: rows.iter().map(|(x, s)| (*x, s.median * scale)).collect(),
                band: rows
                    .iter()
                    .map(|(x, s)| (*x, s.p5 * scale, s.p95 * scale))
                    .collect(),
                notes: solved_notes(&all, &|s| s.point.obstacles),
            }
        })
        .collect()
}

/// The known-environment figures: (figure, file stem).
pub fn known_figures(
    cfg: &Config,
    sums: &[Summary],
    rates: &[SuccessRate],
) -> Vec<(Figure, String)> {
    let note = format!(
        "median over solved runs, band 5th-95th percentile; {} world(s) per count, {} s limit per run",
        cfg.seeds,
        plots::number(cfg.timeout_s)
    );
    let fig = |title: &str, y: &str, series: Vec<Series>| Figure {
        title: title.into(),
        x_label: "number of obstacles".into(),
        y_label: y.into(),
        y_scale: Scale::Auto,
        y_range: None,
        series,
        note: note.clone(),
        empty: "no solved runs".into(),
        legend_below: false,
    };
    let rate_rows: Vec<&SuccessRate> = rates.iter().filter(|r| r.attempts > 0).collect();
    vec![
        (
            fig(
                "Known environment: time per node expansion",
                "time per node expansion (ms)",
                known_series(sums, &|s| s.time_per_expansion_s, 1e3),
            ),
            "known-time-per-expansion".to_string(),
        ),
        (
            fig(
                "Known environment: node expansions",
                "node expansions",
                known_series(sums, &|s| s.node_expansions, 1.0),
            ),
            "known-expansions".to_string(),
        ),
        (
            fig(
                "Known environment: planning time",
                "planning time (s)",
                known_series(sums, &|s| s.planning_time_s, 1.0),
            ),
            "known-planning-time".to_string(),
        ),
        (
            Figure {
                title: "Known environment: local-mode success rate".into(),
                x_label: "number of obstacles".into(),
                y_label: "success rate (%)".into(),
                y_scale: Scale::Linear,
                y_range: Some((0.0, 112.0)),
                series: vec![Series {
                    label: "local contracts (band: 95% Wilson interval)".into(),
                    color: mode_color(Mode::Local),
                    dashed: false,
                    points: rate_rows
                        .iter()
                        .map(|r| (r.obstacles as f64, r.rate * 100.0))
                        .collect(),
                    band: rate_rows
                        .iter()
                        .map(|r| {
                            (
                                r.obstacles as f64,
                                r.wilson_low * 100.0,
                                r.wilson_high * 100.0,
                            )
                        })
                        .collect(),
                    notes: rate_rows
                        .iter()
                        .map(|r| {
                            (
                                r.obstacles as f64,
                                format!("{}/{}", r.successes, r.attempts),
                            )
                        })
                        .collect(),
                }],
                note: format!(
                    "{} local runs with other planner seeds on every world the global mode solved; {} s limit",
                    cfg.retries,
                    plots::number(cfg.timeout_s)
                ),
                empty: "no retries (no world solved by the global mode)".into(),
                legend_below: true,
            },
            "known-success-rate".to_string(),
        ),
    ]
}

/// The doorways figure: (figure, file stem).
pub fn doorways_figures(cfg: &Config, sums: &[Summary]) -> Vec<(Figure, String)> {
    let mut series = vec![];
    for d in cfg.doorways.iter().flatten() {
        for m in [Mode::Global, Mode::Local] {
            let all: Vec<&Summary> = sums
                .iter()
                .filter(|s| s.mode == m && s.point.doorways == Some(*d))
                .collect();
            let rows: Vec<&&Summary> = all.iter().filter(|s| s.solved > 0).collect();
            series.push(Series {
                label: format!(
                    "{d} doorway{}, {} contracts",
                    if *d == 1 { "" } else { "s" },
                    m.name()
                ),
                color: match d {
                    1 => plots::GREEN,
                    3 => plots::PURPLE,
                    _ => plots::RED,
                },
                dashed: m == Mode::Local,
                points: rows
                    .iter()
                    .filter_map(|s| {
                        s.point
                            .objects
                            .map(|o| (o as f64, s.planning_time_s.median))
                    })
                    .collect(),
                band: vec![],
                notes: solved_notes(&all, &|s| s.point.objects),
            });
        }
    }
    vec![(
        Figure {
            title: "Doorways: planning time".into(),
            x_label: "number of movable objects".into(),
            y_label: "planning time (s)".into(),
            y_scale: Scale::Auto,
            y_range: None,
            series,
            note: format!(
                "median over solved runs; {} world(s) per point, {} s limit per run; solid: global, dashed: local",
                cfg.seeds,
                plots::number(cfg.timeout_s)
            ),
            empty: "no solved runs".into(),
            legend_below: false,
        },
        "doorways-planning-time".to_string(),
    )]
}

fn write_file(path: &Path, text: &str) -> Result<(), String> {
    std::fs::write(path, text).map_err(|e| format!("cannot write `{}`: {e}", path.display()))
}

/// What a sweep did: its runs and statistics, and the files it wrote.
#[derive(Clone, Debug)]
pub struct SweepOutcome {
    pub runs: Vec<Run>,
    pub summary: Vec<Summary>,
    /// Known environment only.
    pub success_rates: Vec<SuccessRate>,
    /// Worker threads used.
    pub jobs: usize,
    pub wall_time_s: f64,
    pub written: Vec<PathBuf>,
    /// Hosts the runs ran on.
    pub hosts: Vec<String>,
    /// The shards (`K/N`) this outcome is made of: one for a shard, all for a merge, none for
    /// a sweep run in one piece.
    pub shards: Vec<String>,
}

impl SweepOutcome {
    /// Runs whose plan failed re-validation (a bug in c3c).
    pub fn invalid_plans(&self) -> usize {
        self.runs.iter().filter(|r| !r.valid).count()
    }
}

/// Runs a sweep (or its shard) and writes its outputs (`runs.csv`, `summary.json`, the
/// figures, the worlds).
pub fn run_sweep(cfg: &Config) -> Result<SweepOutcome, String> {
    let worlds = cfg.out.join("worlds");
    std::fs::create_dir_all(&worlds)
        .map_err(|e| format!("cannot create `{}`: {e}", worlds.display()))?;
    plots::register_font()?;
    let pool = worker_pool(cfg.jobs)?;
    let jobs = pool.current_num_threads();
    let pb = progress(0, cfg.scenario.name(), cfg.quiet);
    let start = Instant::now();
    let runs = pool.install(|| match cfg.scenario {
        Scenario::Known => known_sweep(cfg, &worlds, &pb),
        _ => doorways_sweep(cfg, &worlds, &pb),
    });
    pb.finish_and_clear();
    let runs = runs?;
    let wall = start.elapsed().as_secs_f64();
    let shards = cfg
        .shard
        .map(|(k, n)| vec![format!("{k}/{n}")])
        .unwrap_or_default();
    let hosts = vec![crate::provenance::host()];
    write_outputs(cfg, runs, jobs, wall, hosts, shards)
}

/// Writes a sweep's outputs from its runs. The statistics are computed from the rows as
/// `runs.csv` holds them (read back), so that a merge of shards, which has only the files,
/// computes the very same numbers.
fn write_outputs(
    cfg: &Config,
    runs: Vec<Run>,
    jobs: usize,
    wall: f64,
    hosts: Vec<String>,
    shards: Vec<String>,
) -> Result<SweepOutcome, String> {
    std::fs::create_dir_all(&cfg.out)
        .map_err(|e| format!("cannot create `{}`: {e}", cfg.out.display()))?;
    plots::register_font()?;
    let text = csv(&runs);
    let runs = parse_csv(&text)?;
    let sums = summarize(&runs);
    let rates = if cfg.scenario == Scenario::Known {
        success_rates(&runs)
    } else {
        vec![]
    };
    let figures = match cfg.scenario {
        Scenario::Known => known_figures(cfg, &sums, &rates),
        _ => doorways_figures(cfg, &sums),
    };
    let mut written = vec![];
    let csv_path = cfg.out.join("runs.csv");
    write_file(&csv_path, &text)?;
    written.push(csv_path);
    let mut figure_files = vec![];
    for (fig, stem) in &figures {
        for p in plots::write(fig, &cfg.out, stem)? {
            figure_files.push(p);
        }
    }
    let mut outcome = SweepOutcome {
        runs,
        summary: sums,
        success_rates: rates,
        jobs,
        wall_time_s: wall,
        written: vec![],
        hosts,
        shards,
    };
    let figure_names: Vec<String> = figure_files
        .iter()
        .filter_map(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
        .collect();
    let doc = sweep_document(cfg, &outcome, figure_names);
    let json_path = cfg.out.join("summary.json");
    write_file(&json_path, &json_text(&doc)?)?;
    written.push(json_path);
    written.extend(figure_files);
    outcome.written = written;
    Ok(outcome)
}

/// Splits one CSV line into fields (quoted fields as [`csv_field`] writes them).
fn csv_fields(line: &str) -> Vec<String> {
    let mut fields = vec![];
    let mut cur = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            '"' => quoted = !quoted,
            ',' if !quoted => fields.push(std::mem::take(&mut cur)),
            _ => cur.push(c),
        }
    }
    fields.push(cur);
    fields
}

/// Reads `runs.csv` back: the rows [`csv`] writes, with the header [`CSV_HEADER`].
pub fn parse_csv(text: &str) -> Result<Vec<Run>, String> {
    let mut lines = text.lines();
    if lines.next() != Some(CSV_HEADER) {
        return Err(format!(
            "not a runs.csv of this version of c3c (expected the header `{CSV_HEADER}`)"
        ));
    }
    let mut runs = vec![];
    for (i, line) in lines.enumerate() {
        let row = i + 2;
        let f = csv_fields(line);
        if f.len() != 24 {
            return Err(format!("runs.csv line {row}: {} fields, not 24", f.len()));
        }
        let bad = |col: &str| format!("runs.csv line {row}: bad `{col}` value");
        let num = |k: usize, col: &str| f[k].parse::<f64>().map_err(|_| bad(col));
        let int = |k: usize, col: &str| f[k].parse::<u64>().map_err(|_| bad(col));
        let opt_usize = |k: usize, col: &str| {
            if f[k].is_empty() {
                Ok(None)
            } else {
                f[k].parse::<usize>().map(Some).map_err(|_| bad(col))
            }
        };
        let scenario = match f[0].as_str() {
            "known" => Scenario::Known,
            "doorways" => Scenario::Doorways,
            "files" => Scenario::Files,
            _ => return Err(bad("scenario")),
        };
        let mode = match f[8].as_str() {
            "global" => Mode::Global,
            "local" => Mode::Local,
            _ => return Err(bad("mode")),
        };
        let protocol = match f[9].as_str() {
            "main" => Protocol::Main,
            "retry" => Protocol::Retry,
            "redraw" => Protocol::Redraw,
            _ => return Err(bad("protocol")),
        };
        let status = match f[10].as_str() {
            "solved" => Status::Solved,
            "unsolved" => Status::Unsolved,
            "infeasible" => Status::Infeasible,
            _ => return Err(bad("status")),
        };
        runs.push(Run {
            scenario,
            problem: f[1].clone(),
            obstacles: opt_usize(2, "obstacles")?,
            doorways: opt_usize(3, "doorways")?,
            objects: opt_usize(4, "objects")?,
            seed: int(5, "seed")?,
            draw: opt_usize(6, "draw")?.map(|d| d as u32),
            planner_seed: int(7, "planner_seed")?,
            mode,
            protocol,
            status,
            planning_time_s: num(11, "planning_time_s")?,
            node_expansions: int(12, "node_expansions")?,
            time_per_expansion_s: num(13, "time_per_expansion_s")?,
            samples: int(14, "samples")?,
            plan_length: int(15, "plan_length")? as usize,
            plan_cost: num(16, "plan_cost")?,
            valid: f[17].parse::<bool>().map_err(|_| bad("valid"))?,
            error: ErrorClass::parse(&f[18]).ok_or_else(|| bad("error"))?,
            peak_memory_bytes: if f[19].is_empty() {
                None
            } else {
                Some(int(19, "peak_memory_bytes")?)
            },
            c3c_version: f[20].clone(),
            commit: f[21].clone(),
            host: f[22].clone(),
            options: f[23].clone(),
        });
    }
    Ok(runs)
}

fn read_text(path: &Path) -> Result<String, String> {
    std::fs::read_to_string(path).map_err(|e| format!("cannot read `{}`: {e}", path.display()))
}

/// The configuration of a sweep as its `summary.json` records it (`out`: where to write).
fn config_of(doc: &format::SweepSummary, out: &Path) -> Config {
    let c = &doc.config;
    Config {
        scenario: match c.scenario {
            format::Scenario::Known => Scenario::Known,
            format::Scenario::Doorways => Scenario::Doorways,
            _ => Scenario::Files,
        },
        quick: c.quick,
        obstacles: c.obstacles.clone(),
        doorways: c.doorways.clone(),
        objects: c.objects.clone(),
        seeds: c.seeds,
        timeout_s: c.timeout_s,
        retries: c.retries,
        tries: c.tries,
        jobs: c.jobs,
        out: out.to_path_buf(),
        quiet: true,
        shard: None,
        order_seed: c.order_seed,
        memory_limit_mb: c.memory_limit_mb,
        isolate: None,
    }
}

/// `c3c bench merge DIR... --out OUT`: the shards of one sweep (every `K/N` of one `N`,
/// each once, with the same options) merged into the outputs the sweep writes in one piece:
/// the same rows in the same order, hence the same statistics and figures; the worlds are
/// copied. Wall time and jobs are the shards' sums.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<(Config, SweepOutcome), String> {
    let mut first: Option<(Config, format::SweepConfig)> = None;
    let mut seen: Vec<usize> = vec![];
    let mut count = None;
    let (mut runs, mut hosts, mut wall, mut jobs) = (vec![], vec![], 0.0, 0);
    for dir in dirs {
        let path = dir.join("summary.json");
        let doc: format::Bench = serde_json::from_str(&read_text(&path)?)
            .map_err(|e| format!("`{}` is not a c3c-bench/1 summary: {e}", path.display()))?;
        let format::Bench::Sweep(doc) = doc else {
            return Err(format!(
                "`{}` is not the summary of a sweep",
                path.display()
            ));
        };
        let Some((k, n)) = doc
            .config
            .shard
            .as_deref()
            .and_then(|s| parse_shard(s).ok())
        else {
            return Err(format!(
                "`{}` is not a shard (run the sweep with --shard K/N)",
                dir.display()
            ));
        };
        if *count.get_or_insert(n) != n {
            return Err(format!(
                "`{}` is shard {k}/{n}, the others are of {}",
                dir.display(),
                count.unwrap_or(n)
            ));
        }
        if seen.contains(&k) {
            return Err(format!("shard {k}/{n} is given twice"));
        }
        seen.push(k);
        let mut cfg_doc = doc.config.clone();
        cfg_doc.shard = None;
        cfg_doc.jobs = 0;
        match first.as_ref().map(|(_, c)| *c == cfg_doc) {
            None => first = Some((config_of(&doc, out), cfg_doc)),
            Some(false) => {
                return Err(format!(
                    "`{}` was run with other options than the first shard",
                    dir.display()
                ))
            }
            Some(true) => {}
        }
        runs.extend(parse_csv(&read_text(&dir.join("runs.csv"))?)?);
        if let Some(p) = &doc.provenance {
            hosts.extend(p.hosts.iter().cloned());
        }
        wall += doc.wall_time_s;
        jobs += doc.config.jobs;
        let worlds = dir.join("worlds");
        if worlds.is_dir() {
            let target = out.join("worlds");
            std::fs::create_dir_all(&target)
                .map_err(|e| format!("cannot create `{}`: {e}", target.display()))?;
            let entries = std::fs::read_dir(&worlds)
                .map_err(|e| format!("cannot read `{}`: {e}", worlds.display()))?;
            for e in entries.flatten() {
                let p = e.path();
                if p.extension().is_some_and(|x| x == "c3") {
                    if let Some(name) = p.file_name() {
                        std::fs::copy(&p, target.join(name))
                            .map_err(|e| format!("cannot copy `{}`: {e}", p.display()))?;
                    }
                }
            }
        }
    }
    let (Some((mut cfg, _)), Some(n)) = (first, count) else {
        return Err("expected the output directories of the shards".into());
    };
    if seen.len() != n {
        seen.sort_unstable();
        let missing: Vec<String> = (1..=n)
            .filter(|k| !seen.contains(k))
            .map(|k| format!("{k}/{n}"))
            .collect();
        return Err(format!("missing shard(s) {}", missing.join(", ")));
    }
    cfg.jobs = jobs;
    hosts.sort();
    hosts.dedup();
    sort_runs(&mut runs);
    let shards = (1..=n).map(|k| format!("{k}/{n}")).collect();
    let outcome = write_outputs(&cfg, runs, jobs, wall, hosts, shards)?;
    Ok((cfg, outcome))
}

/// The runs of a sweep's output directory, or of a `runs.csv` file.
fn runs_at(path: &Path) -> Result<Vec<Run>, String> {
    let file = if path.is_dir() {
        path.join("runs.csv")
    } else {
        path.to_path_buf()
    };
    parse_csv(&read_text(&file)?)
}

/// `c3c bench compare A B`: two sweeps side by side, per point and mode (their union, in
/// order): solved main runs, median planning time and its ratio B/A, median node expansions.
/// A point missing from one side shows `-` there.
pub fn compare(a: &Path, b: &Path) -> Result<String, String> {
    let (ra, rb) = (runs_at(a)?, runs_at(b)?);
    let (sa, sb) = (summarize(&ra), summarize(&rb));
    let mut keys: Vec<(Point, u8, Mode)> = sa
        .iter()
        .chain(&sb)
        .map(|s| (s.point.clone(), mode_rank(s.mode), s.mode))
        .collect();
    keys.sort_by(|x, y| (&x.0, x.1).cmp(&(&y.0, y.1)));
    keys.dedup_by(|x, y| x.0 == y.0 && x.1 == y.1);
    let describe = |name: &str, p: &Path, runs: &[Run]| {
        let mut commits: Vec<&str> = runs.iter().map(|r| r.commit.as_str()).collect();
        commits.sort_unstable();
        commits.dedup();
        let mut hosts: Vec<&str> = runs.iter().map(|r| r.host.as_str()).collect();
        hosts.sort_unstable();
        hosts.dedup();
        format!(
            "{name}: {} ({} runs; commit {}; host {})\n",
            p.display(),
            runs.len(),
            commits.join(" "),
            hosts.join(" ")
        )
    };
    let mut out = describe("A", a, &ra) + &describe("B", b, &rb);
    let w = keys
        .iter()
        .map(|k| k.0.label().len())
        .max()
        .unwrap_or(0)
        .max(5);
    let _ = writeln!(
        out,
        "\n{:<w$} {:<7} {:>9} {:>9} {:>11} {:>11} {:>7} {:>10} {:>10}",
        "point",
        "mode",
        "solved A",
        "solved B",
        "median ms A",
        "median ms B",
        "B/A",
        "exp. A",
        "exp. B"
    );
    let n = |v: f64, decimals: usize| {
        if v.is_finite() {
            format!("{v:.decimals$}")
        } else {
            "-".to_string()
        }
    };
    for (point, _, mode) in &keys {
        let find = |ss: &[Summary]| {
            ss.iter()
                .find(|s| s.point == *point && s.mode == *mode)
                .cloned()
        };
        let (x, y) = (find(&sa), find(&sb));
        let solved = |s: &Option<Summary>| {
            s.as_ref()
                .map_or("-".to_string(), |s| format!("{}/{}", s.solved, s.runs))
        };
        let med = |s: &Option<Summary>| s.as_ref().map_or(f64::NAN, |s| s.planning_time_s.median);
        let exp = |s: &Option<Summary>| s.as_ref().map_or(f64::NAN, |s| s.node_expansions.median);
        let _ = writeln!(
            out,
            "{:<w$} {:<7} {:>9} {:>9} {:>11} {:>11} {:>7} {:>10} {:>10}",
            point.label(),
            mode.name(),
            solved(&x),
            solved(&y),
            n(med(&x) * 1e3, 3),
            n(med(&y) * 1e3, 3),
            n(med(&y) / med(&x), 2),
            n(exp(&x), 0),
            n(exp(&y), 0)
        );
    }
    Ok(out)
}

/// Quotes a word for a POSIX shell (single quotes, unless it is plain).
fn shell_word(s: &str) -> String {
    if !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_./=:,+@%".contains(c))
    {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', "'\\''"))
    }
}

/// The Slurm job-array script of `--emit-slurm`: `shards` array tasks, task K running
/// `c3c bench ARGS --shard K/N --out OUT/shard-K` (the sweep's arguments without `--out`,
/// `--jobs`, `--shard`, `--shards` and `--emit-slurm`), then the merge command in a comment.
/// `$C3C` names the binary (default `c3c`).
pub fn slurm_script(args: &[String], shards: usize, out: &Path) -> String {
    let sweep: Vec<String> = args.iter().map(|a| shell_word(a)).collect();
    let out_dir = shell_word(&out.to_string_lossy());
    let name = args.first().map_or("sweep", |s| s.as_str());
    format!(
        "#!/bin/bash\n\
# A Slurm job array of {shards} shards of `c3c bench {cmd}` (written by --emit-slurm).\n\
# Submit with `sbatch FILE`; when every task has finished, merge their outputs:\n\
#   c3c bench merge {out_dir}/shard-* --out {out_dir}\n\
# (or submit the merge with `sbatch --dependency=afterok:JOBID --wrap 'c3c bench merge ...'`).\n\
#SBATCH --job-name=c3c-bench-{name}\n\
#SBATCH --array=1-{shards}\n\
#SBATCH --cpus-per-task=2\n\
#SBATCH --output=c3c-bench-{name}-%A_%a.log\n\
set -euo pipefail\n\
k=\"${{SLURM_ARRAY_TASK_ID:?run this script with sbatch}}\"\n\
\"${{C3C:-c3c}}\" bench {cmd} --shard \"$k/{shards}\" --jobs \"${{SLURM_CPUS_PER_TASK:-1}}\" \\\n\
  --out {out_dir}/shard-\"$k\" --quiet\n",
        cmd = sweep.join(" "),
    )
}

/// A document as pretty JSON with a final newline.
pub fn json_text<T: serde::Serialize>(doc: &T) -> Result<String, String> {
    serde_json::to_string_pretty(doc)
        .map(|t| t + "\n")
        .map_err(|e| format!("cannot write JSON: {e}"))
}

/// A number for JSON: `None` (written `null`) when it is not finite.
fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

fn stat_doc(s: &Stat) -> format::Stat {
    format::Stat {
        median: finite(s.median),
        p5: finite(s.p5),
        p95: finite(s.p95),
    }
}

fn scenario_doc(s: Scenario) -> format::Scenario {
    match s {
        Scenario::Known => format::Scenario::Known,
        Scenario::Doorways => format::Scenario::Doorways,
        Scenario::Files => format::Scenario::Files,
    }
}

fn summary_doc(s: &Summary) -> format::Summary {
    format::Summary {
        doorways: s.point.doorways,
        mode: c3c_search::driver::contracts_doc(s.mode),
        node_expansions: stat_doc(&s.node_expansions),
        objects: s.point.objects,
        obstacles: s.point.obstacles,
        plan_cost: stat_doc(&s.plan_cost),
        plan_length: stat_doc(&s.plan_length),
        planning_time_s: stat_doc(&s.planning_time_s),
        problem: s.point.problem.clone(),
        runs: s.runs,
        samples: stat_doc(&s.samples),
        solved: s.solved,
        time_per_expansion_s: stat_doc(&s.time_per_expansion_s),
    }
}

fn success_rate_doc(r: &SuccessRate) -> format::SuccessRate {
    format::SuccessRate {
        attempts: r.attempts,
        obstacles: r.obstacles,
        rate: finite(r.rate),
        redraws: r.redraws,
        successes: r.successes,
        wilson_high: finite(r.wilson_high),
        wilson_low: finite(r.wilson_low),
        worlds: r.worlds,
        worlds_solved_by_global: r.worlds_solved_by_global,
    }
}

/// The `c3c-bench/1` summary of a sweep.
pub fn sweep_document(cfg: &Config, outcome: &SweepOutcome, figures: Vec<String>) -> format::Bench {
    let runs = &outcome.runs;
    let count = |p: Protocol| runs.iter().filter(|r| r.protocol == p).count();
    let known = cfg.scenario == Scenario::Known;
    format::Bench::Sweep(Box::new(format::SweepSummary {
        c3c_version: env!("CARGO_PKG_VERSION").into(),
        provenance: Some(format::Provenance {
            commit: crate::provenance::commit().into(),
            hosts: outcome.hosts.clone(),
            options: cfg.options(),
            shards: if cfg.shard.is_some() {
                vec![]
            } else {
                outcome.shards.clone()
            },
        }),
        config: format::SweepConfig {
            doorways: cfg.doorways.clone(),
            jobs: outcome.jobs,
            memory_limit_mb: cfg.memory_limit_mb,
            objects: cfg.objects.clone(),
            obstacles: cfg.obstacles.clone(),
            order_seed: cfg.order_seed,
            quick: cfg.quick,
            retries: cfg.retries,
            retry_planner_seed: known
                .then(|| format!("{RETRY_SEED_STRIDE} * k + seed, k = 1..={}", cfg.retries)),
            scenario: scenario_doc(cfg.scenario),
            seeds: cfg.seeds,
            shard: cfg.shard.map(|(k, n)| format!("{k}/{n}")),
            timeout_s: cfg.timeout_s,
            tries: cfg.tries,
        },
        files: format::SweepFiles {
            csv: "runs.csv".into(),
            figures,
            worlds: "worlds/".into(),
        },
        format: <format::Bench as c3c_formats::Format>::FORMAT.into(),
        invalid_plans: outcome.invalid_plans(),
        rows: format::Rows {
            main: count(Protocol::Main),
            redraw: count(Protocol::Redraw),
            retry: count(Protocol::Retry),
        },
        runs: runs.len(),
        scenario: scenario_doc(cfg.scenario),
        success_rate: known.then(|| outcome.success_rates.iter().map(success_rate_doc).collect()),
        summary: outcome.summary.iter().map(summary_doc).collect(),
        wall_time_s: outcome.wall_time_s,
    }))
}

/// What the sweep prints: the summary table (and the success rates), then what it wrote.
pub fn sweep_report(cfg: &Config, outcome: &SweepOutcome) -> String {
    let mut out = summary_table(&outcome.summary);
    if cfg.scenario == Scenario::Known {
        out.push('\n');
        out.push_str(&success_table(&outcome.success_rates));
    }
    let _ = writeln!(
        out,
        "\n{} runs on {} thread(s) in {:.1} s; wrote {} files in {}",
        outcome.runs.len(),
        outcome.jobs,
        outcome.wall_time_s,
        outcome.written.len(),
        cfg.out.display()
    );
    out
}

/// The form `c3c bench DOMAIN PROBLEM...`, once the problems are compiled.
#[derive(Clone, Debug)]
pub struct FilesConfig {
    pub seeds: u64,
    /// One mode, or both.
    pub contracts: Option<Mode>,
    /// Time limit per run, s.
    pub timeout: f64,
    /// Parallel runs (default: all cores).
    pub jobs: Option<usize>,
    pub quiet: bool,
}

impl FilesConfig {
    /// Checks the values.
    pub fn check(&self) -> Result<(), String> {
        if !(self.timeout.is_finite() && self.timeout > 0.0 && self.timeout < 1e7) {
            return Err("--timeout must be a positive number of seconds".into());
        }
        if self.seeds == 0 || self.jobs == Some(0) {
            return Err("--seeds and --jobs must be at least 1".into());
        }
        Ok(())
    }
}

/// Plans every (problem, mode, seed) of `insts` in parallel.
pub fn files_bench(insts: &[Instance], cfg: &FilesConfig) -> Result<Vec<Run>, String> {
    cfg.check()?;
    let modes: Vec<Mode> = match cfg.contracts {
        Some(m) => vec![m],
        None => vec![Mode::Global, Mode::Local],
    };
    let pool = worker_pool(cfg.jobs.unwrap_or(0))?;
    let pb = progress(0, "bench", cfg.quiet);
    let env = RunEnv::new(
        cfg.timeout,
        None,
        None,
        format!(
            "scenario=files;seeds={};timeout_s={}",
            cfg.seeds, cfg.timeout
        ),
    );
    let runs = pool.install(|| files_runs(insts, &modes, cfg.seeds, &env, &pb))?;
    pb.finish_and_clear();
    Ok(runs)
}

/// The `c3c-bench/1` summary of `c3c bench DOMAIN PROBLEM...`.
pub fn files_document(cfg: &FilesConfig, sums: &[Summary]) -> format::Bench {
    format::Bench::Files(format::FilesSummary {
        format: <format::Bench as c3c_formats::Format>::FORMAT.into(),
        scenario: format::Scenario::Files,
        seeds: cfg.seeds,
        summary: sums.iter().map(summary_doc).collect(),
        timeout_s: cfg.timeout,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes() {
        assert_eq!(parse_axis("0,5,10"), Ok(Axis(vec![0, 5, 10])));
        assert_eq!(parse_axis("0..3"), Ok(Axis(vec![0, 1, 2, 3])));
        assert_eq!(parse_axis("0..=2, 5, 1"), Ok(Axis(vec![0, 1, 2, 5])));
        assert!(parse_axis("3..1").is_err());
        assert!(parse_axis("a").is_err());
        assert!(parse_axis("-1").is_err());
        assert!(parse_axis("").is_err());
    }

    #[test]
    fn quantiles() {
        let v = [3.0, 1.0, 2.0];
        assert_eq!(quantile(&v, 0.5), 2.0);
        assert_eq!(quantile(&v, 0.0), 1.0);
        assert_eq!(quantile(&v, 1.0), 3.0);
        assert_eq!(quantile(&[1.0, 2.0, 4.0, 8.0], 0.5), 3.0);
        assert!((quantile(&[0.0, 10.0], 0.05) - 0.5).abs() < 1e-12);
        assert!(quantile(&[], 0.5).is_nan());
    }

    #[test]
    fn wilson_interval() {
        let (lo, hi) = wilson(10, 10);
        assert!(lo > 0.69 && lo < 0.73 && hi == 1.0);
        let (lo, hi) = wilson(5, 10);
        assert!(lo < 0.5 && hi > 0.5);
        assert!(wilson(0, 0).0.is_nan());
    }

    #[test]
    fn csv_fields_are_quoted() {
        assert_eq!(csv_field("a,b"), "\"a,b\"");
        assert_eq!(csv_field("a\"b"), "\"a\"\"b\"");
        assert_eq!(csv_field("plain"), "plain");
    }

    fn run(mode: Mode, protocol: Protocol, status: Status, expansions: u64) -> Run {
        Run {
            scenario: Scenario::Known,
            problem: "known-3-0".into(),
            obstacles: Some(3),
            doorways: None,
            objects: None,
            seed: 0,
            draw: Some(1),
            planner_seed: 0,
            mode,
            protocol,
            status,
            planning_time_s: 0.5,
            node_expansions: expansions,
            time_per_expansion_s: 0.5 / expansions as f64,
            samples: 100,
            plan_length: 4,
            plan_cost: 5.25,
            valid: true,
            error: ErrorClass::None,
            peak_memory_bytes: Some(1024),
            c3c_version: "0.1.0".into(),
            commit: "abc".into(),
            host: "h".into(),
            options: "scenario=known;seeds=1".into(),
        }
    }

    /// `runs.csv` reads back as the runs written (numbers at the precision written).
    #[test]
    fn runs_csv_reads_back() {
        let mut runs = vec![
            run(Mode::Global, Protocol::Main, Status::Solved, 10),
            run(Mode::Local, Protocol::Retry, Status::Unsolved, 7),
        ];
        runs[1].problem = "a,\"b\"".into();
        runs[1].error = ErrorClass::Timeout;
        runs[1].peak_memory_bytes = None;
        let text = csv(&runs);
        let back = parse_csv(&text).expect("reads back");
        assert_eq!(csv(&back), text);
        assert_eq!(back[1].problem, "a,\"b\"");
        assert_eq!(back[1].error, ErrorClass::Timeout);
        assert!(parse_csv("a,b\n").is_err());
        assert!(parse_csv(&format!("{CSV_HEADER}\nknown,x\n")).is_err());
    }

    #[test]
    fn shards_slice_the_worlds_once_each() {
        assert_eq!(parse_shard("2/4"), Ok((2, 4)));
        for bad in ["0/4", "5/4", "1/0", "x", "1/20000", "1/"] {
            assert!(parse_shard(bad).is_err(), "{bad}");
        }
        let mut cfg = known_config(None, 0, 1, &SweepRequest::default()).expect("config");
        let units: Vec<u32> = (0..10).collect();
        let mut all = vec![];
        for k in 1..=4 {
            cfg.shard = Some((k, 4));
            let mine = shard_and_shuffle(&cfg, units.clone());
            assert_eq!(mine.len(), if k <= 2 { 3 } else { 2 });
            all.extend(mine);
        }
        all.sort_unstable();
        assert_eq!(all, units);
        // The order is the order seed's; the set is not.
        cfg.shard = None;
        let a = shard_and_shuffle(&cfg, units.clone());
        cfg.order_seed = 1;
        let b = shard_and_shuffle(&cfg, units.clone());
        assert_ne!(a, b);
    }

    /// The summary of a sweep reads back as itself, missing statistics (`null`) included, and
    /// is written with sorted keys.
    #[test]
    fn bench_documents_read_back() {
        let runs = vec![
            run(Mode::Global, Protocol::Main, Status::Solved, 10),
            run(Mode::Local, Protocol::Main, Status::Unsolved, 7),
            run(Mode::Local, Protocol::Retry, Status::Solved, 9),
        ];
        let cfg = Config {
            scenario: Scenario::Known,
            quick: true,
            obstacles: Some(vec![3]),
            doorways: None,
            objects: None,
            seeds: 1,
            timeout_s: 5.0,
            retries: 1,
            tries: 1,
            jobs: 1,
            out: PathBuf::from("out"),
            quiet: true,
            shard: None,
            order_seed: 0,
            memory_limit_mb: None,
            isolate: None,
        };
        let outcome = SweepOutcome {
            summary: summarize(&runs),
            success_rates: success_rates(&runs),
            runs,
            jobs: 1,
            wall_time_s: 1.5,
            written: vec![],
            hosts: vec!["h".into()],
            shards: vec![],
        };
        let docs = [
            sweep_document(&cfg, &outcome, vec!["known-expansions.svg".into()]),
            files_document(
                &FilesConfig {
                    seeds: 1,
                    contracts: None,
                    timeout: 5.0,
                    jobs: None,
                    quiet: true,
                },
                &outcome.summary,
            ),
        ];
        for doc in docs {
            let text = json_text(&doc).unwrap_or_default();
            let value: serde_json::Value = serde_json::from_str(&text).unwrap_or_default();
            assert_eq!(
                text,
                format!("{value:#}\n"),
                "fields not in alphabetical order"
            );
            let back: format::Bench = serde_json::from_str(&text).expect("reads back");
            assert_eq!(back, doc);
        }
        let local = &outcome.summary[1];
        assert_eq!(local.mode, Mode::Local);
        assert!(summary_doc(local).node_expansions.median.is_none());
    }

    #[test]
    fn generated_problems_compile() {
        assert!(compile_generated("k", &crate::scenarios::known_environment(3, 0)).is_ok());
        let d = crate::scenarios::doorways(3, 2, 0).unwrap_or_default();
        assert!(compile_generated("d", &d).is_ok());
    }
}
