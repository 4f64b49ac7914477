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
pub const CSV_HEADER: &str = "scenario,problem,obstacles,doorways,objects,seed,draw,planner_seed,mode,protocol,status,planning_time_s,node_expansions,time_per_expansion_s,samples,plan_length,plan_cost,valid";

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

/// Plans once and measures.
fn measure(
    inst: &Instance,
    tag: &Tag,
    mode: Mode,
    planner_seed: u64,
    protocol: Protocol,
    timeout: Duration,
) -> Run {
    let opts = Options {
        mode,
        seed: planner_seed,
        timeout: Some(timeout),
        ..Options::default()
    };
    let (o, errors) = c3c_search::driver::plan(inst, &opts);
    Run {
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
        status: o.status,
        planning_time_s: o.stats.planning_time_s,
        node_expansions: o.stats.node_expansions,
        time_per_expansion_s: o.stats.time_per_expansion_s,
        samples: o.stats.samples,
        plan_length: o.steps.len(),
        plan_cost: o.stats.plan_cost,
        valid: errors.is_empty(),
    }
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
    let timeout = Duration::from_secs_f64(cfg.timeout_s);
    let mut worlds: Vec<(usize, u64)> = vec![];
    for n in cfg.obstacles.iter().flatten() {
        worlds.extend((0..cfg.seeds).map(|s| (*n, s)));
    }
    // The hardest worlds first, so that the long runs do not come last.
    worlds.sort_by_key(|(n, s)| (std::cmp::Reverse(*n), *s));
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
                let mut g = measure(&inst, &tag, Mode::Global, seed, Protocol::Main, timeout);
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
            let more: Vec<Run> = local
                .par_iter()
                .map(|&(ps, protocol)| {
                    let r = measure(&inst, &tag, Mode::Local, ps, protocol, timeout);
                    pb.inc(1);
                    r
                })
                .collect();
            runs.extend(more);
            Ok(runs)
        })
        .collect();
    let mut runs: Vec<Run> = per_world?.into_iter().flatten().collect();
    runs.sort_by_key(|r| (r.obstacles, r.seed, r.draw, r.mode.name(), r.planner_seed));
    Ok(runs)
}

/// The doorways sweep: every (doorways, objects, seed) world in both modes.
pub fn doorways_sweep(
    cfg: &Config,
    worlds_dir: &Path,
    pb: &ProgressBar,
) -> Result<Vec<Run>, String> {
    let timeout = Duration::from_secs_f64(cfg.timeout_s);
    let mut worlds: Vec<(usize, usize, u64)> = vec![];
    for d in cfg.doorways.iter().flatten() {
        for o in cfg.objects.iter().flatten() {
            worlds.extend((0..cfg.seeds).map(|s| (*d, *o, s)));
        }
    }
    worlds.sort_by_key(|(d, o, s)| (std::cmp::Reverse(d + o), *s));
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
            Ok([Mode::Global, Mode::Local]
                .par_iter()
                .map(|m| {
                    let r = measure(&inst, &tag, *m, seed, Protocol::Main, timeout);
                    pb.inc(1);
                    r
                })
                .collect())
        })
        .collect();
    let mut runs: Vec<Run> = per_world?.into_iter().flatten().collect();
    runs.sort_by_key(|r| (r.doorways, r.objects, r.seed, r.mode.name()));
    Ok(runs)
}

/// Every (problem, mode, seed) of compiled problem files.
pub fn files_runs(
    insts: &[Instance],
    modes: &[Mode],
    seeds: u64,
    timeout: Duration,
    pb: &ProgressBar,
) -> Vec<Run> {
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
            let r = measure(&insts[i], &tag, mode, seed, Protocol::Main, timeout);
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
            "{},{},{},{},{},{},{},{},{},{},{},{:.6},{},{:.8},{},{},{:.4},{}",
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
            r.valid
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
}

impl SweepOutcome {
    /// Runs whose plan failed re-validation (a bug in c3c).
    pub fn invalid_plans(&self) -> usize {
        self.runs.iter().filter(|r| !r.valid).count()
    }
}

/// Runs a sweep and writes its outputs (`runs.csv`, `summary.json`, the figures, the worlds).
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
    write_file(&csv_path, &csv(&runs))?;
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
        config: format::SweepConfig {
            doorways: cfg.doorways.clone(),
            jobs: outcome.jobs,
            objects: cfg.objects.clone(),
            obstacles: cfg.obstacles.clone(),
            quick: cfg.quick,
            retries: cfg.retries,
            retry_planner_seed: known
                .then(|| format!("{RETRY_SEED_STRIDE} * k + seed, k = 1..={}", cfg.retries)),
            scenario: scenario_doc(cfg.scenario),
            seeds: cfg.seeds,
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
    let timeout = Duration::from_secs_f64(cfg.timeout);
    let runs = pool.install(|| files_runs(insts, &modes, cfg.seeds, timeout, &pb));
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
        }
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
        };
        let outcome = SweepOutcome {
            summary: summarize(&runs),
            success_rates: success_rates(&runs),
            runs,
            jobs: 1,
            wall_time_s: 1.5,
            written: vec![],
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
