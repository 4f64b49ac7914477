//! `c3c bench execute`: the known-environment and doorways scenarios executed on the simulated
//! Minitaur in both contract modes, each without and with random unknown cylinders (seeded), and
//! what execution delivered: goal reached, collisions, route fallbacks, replans per cause, and
//! the pushed bodies' final pose errors against the plan.
//!
//! Seed `s` of a scenario picks its world: known environment `(10 s) mod 21` obstacles (every
//! count 0-20 over 21 seeds), doorways `[1, 3, 5][s mod 3]` doorways with `(3 s) mod 8` objects;
//! the world, the planner and the unknown cylinders are seeded with `s`.

use super::BenchError;
use crate::scenarios;
use c3c_execution::executive::{ReplanCauses, RunOptions};
use c3c_execution::replan::Source;
use c3c_execution::sensor::RangeSensor;
use c3c_execution::{session, unknown};
use c3c_formats::bench::{ErrorStat, ExecuteRow, ExecuteSummary, Scenario};
use c3c_formats::plan::Contracts;
use c3c_formats::run::ReplanCause;
use c3c_providers::contracts::Mode;
use indicatif::ParallelProgressIterator;
use rayon::prelude::*;
use std::fmt::Write as _;
use std::time::{Duration, Instant};

/// Seeds per (scenario, mode, unknown setting) with `--quick`.
pub const QUICK_SEEDS: u64 = 2;
/// Seeds without `--quick`.
pub const DEFAULT_SEEDS: u64 = 21;

#[derive(Clone, Debug)]
pub struct ExecuteArgs {
    /// Seeds 0..N per scenario, mode and unknown setting (default by `quick`).
    pub seeds: Option<u64>,
    pub quick: bool,
    /// Random unknown cylinders in the runs that have them.
    pub cylinders: usize,
    /// Only this contract mode (both by default).
    pub contracts: Option<Mode>,
    /// Only this scenario (both by default).
    pub scenario: Option<Executed>,
    /// Planning time limit per (re)plan, seconds.
    pub timeout: f64,
    /// Parallel runs [default: all cores].
    pub jobs: Option<usize>,
    pub quiet: bool,
}

/// The executed scenarios.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Executed {
    Known,
    Doorways,
}

impl Executed {
    pub fn name(self) -> &'static str {
        match self {
            Executed::Known => "known",
            Executed::Doorways => "doorways",
        }
    }

    /// The problem text of seed `s`, and its label.
    pub fn problem(self, s: u64) -> Result<(String, String), String> {
        Ok(match self {
            Executed::Known => {
                let n = ((10 * s) % 21) as usize;
                (
                    scenarios::known_environment(n, s),
                    format!("known-{n} seed {s}"),
                )
            }
            Executed::Doorways => {
                let d = [1, 3, 5][(s % 3) as usize];
                let o = ((3 * s) % 8) as usize;
                (
                    scenarios::doorways(d, o, s)?,
                    format!("doorways-{d}-{o} seed {s}"),
                )
            }
        })
    }
}

/// One executed run.
#[derive(Clone, Debug)]
pub struct ExecuteRun {
    pub scenario: Executed,
    pub mode: Mode,
    pub unknown: bool,
    pub label: String,
    pub planned: bool,
    pub reached_goal: bool,
    pub collisions: usize,
    pub route_fallbacks: u64,
    pub replans: ReplanCauses,
    /// Per push step: (position error m, heading error deg).
    pub push_errors: Vec<(f64, f64)>,
    pub failure: String,
    /// What the first collision hit.
    pub first_collision: Option<String>,
}

/// Runs seed `s` of `scenario` in `mode`, with `cylinders` random unknown cylinders or none.
pub fn execute_run(
    scenario: Executed,
    s: u64,
    mode: Mode,
    cylinders: usize,
    timeout: f64,
) -> Result<ExecuteRun, String> {
    let (text, label) = scenario.problem(s)?;
    let prepared = session::prepare(Source {
        domain_name: "domains/minitaur.c3".into(),
        domain_text: crate::MINITAUR_DOMAIN.into(),
        problem_name: format!("{label}.c3"),
        problem_text: text,
    })?;
    let cyl = unknown::random(&prepared.inst.problem.world, cylinders, s);
    let opts = RunOptions {
        mode,
        seed: s,
        plan_timeout: Duration::from_secs_f64(timeout),
        ..RunOptions::default()
    };
    let sess = session::run(&prepared, cyl, RangeSensor::default(), &opts);
    let o = &sess.run.outcome;
    Ok(ExecuteRun {
        scenario,
        mode,
        unknown: cylinders > 0,
        label,
        planned: sess.run.events.iter().any(|e| e.kind == "plan"),
        reached_goal: o.reached_goal,
        collisions: o.collisions,
        route_fallbacks: o.route_fallbacks,
        replans: o.replan_causes,
        push_errors: o
            .push_errors
            .iter()
            .map(|e| (e.position_m, e.heading_deg))
            .collect(),
        failure: o.failure.clone().unwrap_or_default(),
        first_collision: sess.trace.run.first_collision.clone(),
    })
}

fn stat(mut v: Vec<f64>) -> ErrorStat {
    if v.is_empty() {
        return ErrorStat {
            max: None,
            p95: None,
        };
    }
    v.sort_by(|a, b| a.total_cmp(b));
    let p95 = v[((v.len() - 1) as f64 * 0.95).round() as usize];
    ErrorStat {
        max: v.last().copied(),
        p95: Some(p95),
    }
}

fn row(scenario: &str, unknown: &str, mode: Mode, runs: &[&ExecuteRun]) -> ExecuteRow {
    let mut replans = ReplanCauses::default();
    for r in runs {
        replans.add(&r.replans);
    }
    let errs: Vec<(f64, f64)> = runs.iter().flat_map(|r| r.push_errors.clone()).collect();
    ExecuteRow {
        scenario: scenario.into(),
        unknown: unknown.into(),
        mode: match mode {
            Mode::Global => Contracts::Global,
            Mode::Local => Contracts::Local,
        },
        runs: runs.len(),
        planned: runs.iter().filter(|r| r.planned).count(),
        goal_reached: runs.iter().filter(|r| r.reached_goal).count(),
        collisions: runs.iter().map(|r| r.collisions).sum(),
        route_fallbacks: runs.iter().map(|r| r.route_fallbacks).sum(),
        replans,
        pushes: errs.len(),
        push_error_m: stat(errs.iter().map(|e| e.0).collect()),
        push_error_deg: stat(errs.iter().map(|e| e.1).collect()),
    }
}

/// The rows: per (scenario, unknown setting, mode), then per mode over every run.
pub fn summarize(runs: &[ExecuteRun], modes: &[Mode]) -> Vec<ExecuteRow> {
    let mut out = vec![];
    for sc in [Executed::Known, Executed::Doorways] {
        for unknown in [false, true] {
            for m in modes {
                let rs: Vec<&ExecuteRun> = runs
                    .iter()
                    .filter(|r| r.scenario == sc && r.unknown == unknown && r.mode == *m)
                    .collect();
                if !rs.is_empty() {
                    let u = if unknown { "random" } else { "none" };
                    out.push(row(sc.name(), u, *m, &rs));
                }
            }
        }
    }
    for m in modes {
        let rs: Vec<&ExecuteRun> = runs.iter().filter(|r| r.mode == *m).collect();
        out.push(row("all", "all", *m, &rs));
    }
    out
}

fn opt(x: Option<f64>, digits: usize) -> String {
    x.map_or("-".into(), |v| format!("{v:.digits$}"))
}

/// The rows as a Markdown table.
pub fn table(rows: &[ExecuteRow]) -> String {
    let mut s = String::new();
    let causes: Vec<&str> = ReplanCause::ALL.iter().map(|c| c.name()).collect();
    let _ = writeln!(
        s,
        "| scenario | unknown | mode | runs | planned | goal reached | collisions | route fallbacks | {} | pushes | push error max / p95 (m) | push error max / p95 (deg) |",
        causes.join(" | ")
    );
    let _ = writeln!(s, "|{}", "---|".repeat(11 + causes.len()));
    for r in rows {
        let per: Vec<String> = ReplanCause::ALL
            .iter()
            .map(|c| r.replans.get(*c).to_string())
            .collect();
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} / {} | {} / {} |",
            r.scenario,
            r.unknown,
            match r.mode {
                Contracts::Global => "global",
                Contracts::Local => "local",
            },
            r.runs,
            r.planned,
            r.goal_reached,
            r.collisions,
            r.route_fallbacks,
            per.join(" | "),
            r.pushes,
            opt(r.push_error_m.max, 4),
            opt(r.push_error_m.p95, 4),
            opt(r.push_error_deg.max, 2),
            opt(r.push_error_deg.p95, 2),
        );
    }
    s
}

/// `c3c bench execute`: runs every (scenario, mode, unknown setting, seed) in parallel; returns
/// the summary and the runs whose goal was not reached (label, mode, why).
pub fn execute_main(a: &ExecuteArgs) -> Result<(ExecuteSummary, Vec<ExecuteRun>), BenchError> {
    let seeds = a
        .seeds
        .unwrap_or(if a.quick { QUICK_SEEDS } else { DEFAULT_SEEDS });
    if seeds == 0 || a.jobs == Some(0) || !(a.timeout.is_finite() && a.timeout > 0.0) {
        return Err(BenchError::Usage(
            "--seeds and --jobs must be at least 1, --timeout positive".into(),
        ));
    }
    let modes: Vec<Mode> = match a.contracts {
        Some(m) => vec![m],
        None => vec![Mode::Global, Mode::Local],
    };
    let mut jobs = vec![];
    let scenarios: Vec<Executed> = match a.scenario {
        Some(s) => vec![s],
        None => vec![Executed::Known, Executed::Doorways],
    };
    for sc in scenarios {
        for m in &modes {
            for cyl in [0, a.cylinders] {
                for s in 0..seeds {
                    jobs.push((sc, *m, cyl, s));
                }
            }
        }
    }
    let pb = crate::bench::progress(jobs.len() as u64, "execute", a.quiet);
    let pool = crate::bench::worker_pool(a.jobs.unwrap_or(0)).map_err(BenchError::Usage)?;
    let t0 = Instant::now();
    let results: Vec<Result<ExecuteRun, String>> = pool.install(|| {
        jobs.par_iter()
            .progress_with(pb.clone())
            .map(|(sc, m, cyl, s)| execute_run(*sc, *s, *m, *cyl, a.timeout))
            .collect()
    });
    pb.finish_and_clear();
    let runs = results
        .into_iter()
        .collect::<Result<Vec<_>, _>>()
        .map_err(BenchError::Internal)?;
    let summary = ExecuteSummary {
        format: "c3c-bench/1".into(),
        scenario: Scenario::Execute,
        quick: a.quick,
        seeds,
        unknown_cylinders: a.cylinders,
        timeout_s: a.timeout,
        summary: summarize(&runs, &modes),
        wall_time_s: t0.elapsed().as_secs_f64(),
    };
    Ok((summary, runs))
}

/// The text report: the table, then every run that did not reach its goal.
pub fn report(summary: &ExecuteSummary, runs: &[ExecuteRun]) -> String {
    let mut s = table(&summary.summary);
    let missed: Vec<&ExecuteRun> = runs.iter().filter(|r| !r.reached_goal).collect();
    if !missed.is_empty() {
        let _ = writeln!(s, "\nruns that did not reach the goal:");
        for r in missed {
            let _ = writeln!(
                s,
                "  {} {} ({} unknown cylinders): {}",
                r.label,
                r.mode.name(),
                if r.unknown { "with" } else { "no" },
                if r.failure.is_empty() {
                    "goal not reached"
                } else {
                    &r.failure
                }
            );
        }
    }
    let tol = c3c_execution::executive::EffectTolerance::default();
    let off: Vec<&ExecuteRun> = runs
        .iter()
        .filter(|r| {
            r.push_errors
                .iter()
                .any(|(m, d)| *m > tol.body_position || *d > tol.body_heading.to_degrees())
        })
        .collect();
    if !off.is_empty() {
        let _ = writeln!(
            s,
            "\nruns with a pushed body beyond 2 cm or 2 degrees of its plan:"
        );
        for r in off {
            let worst = r
                .push_errors
                .iter()
                .fold((0.0f64, 0.0f64), |a, e| (a.0.max(e.0), a.1.max(e.1)));
            let _ = writeln!(
                s,
                "  {} {} ({} unknown cylinders): {:.3} m, {:.1} deg",
                r.label,
                r.mode.name(),
                if r.unknown { "with" } else { "no" },
                worst.0,
                worst.1
            );
        }
    }
    let hit: Vec<&ExecuteRun> = runs.iter().filter(|r| r.collisions > 0).collect();
    if !hit.is_empty() {
        let _ = writeln!(s, "\nruns with collisions:");
        for r in hit {
            let _ = writeln!(
                s,
                "  {} {} ({} unknown cylinders): {} collision(s), first with {}",
                r.label,
                r.mode.name(),
                if r.unknown { "with" } else { "no" },
                r.collisions,
                r.first_collision.as_deref().unwrap_or("?")
            );
        }
    }
    let _ = writeln!(s, "\n{} runs in {:.1} s", runs.len(), summary.wall_time_s);
    s
}
