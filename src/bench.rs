//! `c3c bench`: planning statistics over many seeds, in both contract modes, in parallel.
//!
//! Timing belongs here, never in tests: runs are independent and spread over all cores with
//! rayon; each run reports its own wall-clock planning time.

use crate::compile::Instance;
use crate::contracts::Mode;
use crate::planning::{Options, Status};
use rayon::prelude::*;
use serde::Serialize;
use std::fmt::Write as _;

#[derive(Clone, Debug, Serialize)]
pub struct Run {
    pub problem: String,
    pub mode: Mode,
    pub seed: u64,
    pub status: Status,
    pub planning_time_s: f64,
    pub node_expansions: u64,
    pub time_per_expansion_s: f64,
    pub samples: u64,
    pub plan_length: usize,
    pub plan_cost: f64,
    pub valid: bool,
}

/// Runs every (mode, seed) pair on a compiled instance.
pub fn run_all(
    inst: &Instance,
    modes: &[Mode],
    seeds: std::ops::Range<u64>,
    base: &Options,
) -> Vec<Run> {
    let jobs: Vec<(Mode, u64)> = modes
        .iter()
        .flat_map(|m| seeds.clone().map(move |s| (*m, s)))
        .collect();
    jobs.par_iter()
        .map(|(mode, seed)| {
            let opts = Options {
                mode: *mode,
                seed: *seed,
                ..base.clone()
            };
            let (o, errors) = crate::driver::plan(inst, &opts);
            Run {
                problem: inst.problem.name.clone(),
                mode: *mode,
                seed: *seed,
                status: o.status,
                planning_time_s: o.stats.planning_time_s,
                node_expansions: o.stats.node_expansions,
                time_per_expansion_s: o.stats.time_per_expansion_s,
                samples: o.stats.samples,
                plan_length: o.steps.len(),
                plan_cost: o.stats.plan_cost,
                valid: errors.is_empty(),
            }
        })
        .collect()
}

/// The q-quantile (0..=1) of a sample, by nearest rank; NaN for an empty one.
pub fn quantile(values: &[f64], q: f64) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let i = ((q * (v.len() - 1) as f64).round() as usize).min(v.len() - 1);
    v[i]
}

#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    pub problem: String,
    pub mode: Mode,
    pub runs: usize,
    pub solved: usize,
    pub median_planning_time_s: f64,
    pub p5_planning_time_s: f64,
    pub p95_planning_time_s: f64,
    pub median_node_expansions: f64,
    pub median_time_per_expansion_s: f64,
    pub median_samples: f64,
    pub median_plan_length: f64,
}

/// Per (problem, mode): medians over the solved runs.
pub fn summarize(runs: &[Run]) -> Vec<Summary> {
    let mut keys: Vec<(String, Mode)> = vec![];
    for r in runs {
        if !keys.iter().any(|(p, m)| *p == r.problem && *m == r.mode) {
            keys.push((r.problem.clone(), r.mode));
        }
    }
    keys.into_iter()
        .map(|(problem, mode)| {
            let all: Vec<&Run> = runs
                .iter()
                .filter(|r| r.problem == problem && r.mode == mode)
                .collect();
            let solved: Vec<&&Run> = all.iter().filter(|r| r.status == Status::Solved).collect();
            let col = |f: &dyn Fn(&Run) -> f64| solved.iter().map(|r| f(r)).collect::<Vec<f64>>();
            let times = col(&|r| r.planning_time_s);
            Summary {
                problem,
                mode,
                runs: all.len(),
                solved: solved.len(),
                median_planning_time_s: quantile(&times, 0.5),
                p5_planning_time_s: quantile(&times, 0.05),
                p95_planning_time_s: quantile(&times, 0.95),
                median_node_expansions: quantile(&col(&|r| r.node_expansions as f64), 0.5),
                median_time_per_expansion_s: quantile(&col(&|r| r.time_per_expansion_s), 0.5),
                median_samples: quantile(&col(&|r| r.samples as f64), 0.5),
                median_plan_length: quantile(&col(&|r| r.plan_length as f64), 0.5),
            }
        })
        .collect()
}

pub fn summary_table(sums: &[Summary]) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{:<16} {:<7} {:>7} {:>12} {:>12} {:>12} {:>10} {:>12} {:>9}",
        "problem",
        "mode",
        "solved",
        "median ms",
        "p5 ms",
        "p95 ms",
        "expansions",
        "ms/expansion",
        "samples"
    );
    for s in sums {
        let _ = writeln!(
            out,
            "{:<16} {:<7} {:>3}/{:<3} {:>12.3} {:>12.3} {:>12.3} {:>10.0} {:>12.4} {:>9.0}",
            s.problem,
            s.mode.name(),
            s.solved,
            s.runs,
            s.median_planning_time_s * 1e3,
            s.p5_planning_time_s * 1e3,
            s.p95_planning_time_s * 1e3,
            s.median_node_expansions,
            s.median_time_per_expansion_s * 1e3,
            s.median_samples
        );
    }
    out
}

pub fn csv(runs: &[Run]) -> String {
    let mut out = String::from("problem,mode,seed,status,planning_time_s,node_expansions,time_per_expansion_s,samples,plan_length,plan_cost,valid\n");
    for r in runs {
        let status = match r.status {
            Status::Solved => "solved",
            Status::Unsolved => "unsolved",
            Status::Infeasible => "infeasible",
        };
        let _ = writeln!(
            out,
            "{},{},{},{status},{:.6},{},{:.8},{},{},{:.4},{}",
            r.problem,
            r.mode.name(),
            r.seed,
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
