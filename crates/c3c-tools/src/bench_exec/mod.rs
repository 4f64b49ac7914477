//! Benchmarks of the execution backend (the tools layer, beside `bench`):
//! * `c3c bench unknown`: seeded runs of the unknown-environment scenario in both contract modes,
//!   over the three cases of the paper's Fig. 6 (no unknown obstacles, scattered ones the hallway
//!   survives, a row that blocks it), with collisions, goal-reached rate and replans per run.
//! * `c3c bench reactive`: the wall-clock time of one reactive control step (diffeomorphism,
//!   Jacobian, model-space readings, the law, the pull-back) in a world of 20 familiar obstacles
//!   with sensed unknown ones.

pub mod conditioning;
pub mod execute;
pub mod hallway;

use c3c_execution::executive::{Executor, ReplanCauses, RunOptions};
use c3c_execution::replan::Source;
use c3c_execution::sensor::RangeSensor;
use c3c_execution::session;
use c3c_execution::unknown;
use c3c_geometry::{Point, Polygon};
use c3c_providers::contracts::Mode;
use c3c_reactive::{Controller, ReactiveParams};
use hallway::HallwayCase;
use indicatif::ParallelProgressIterator;
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;
use serde::Serialize;
use serde_json::json;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::{Duration, Instant};

#[derive(Clone, Debug)]
pub struct UnknownArgs {
    /// Runs per mode: seeds 0..N; seed s runs case s mod 3 (none, sparse, blocked).
    pub seeds: u64,
    /// Only this contract mode (both by default).
    pub contracts: Option<Mode>,
    /// What drives Walk and Push-Walk under global contracts.
    pub executor: Executor,
    /// Planning time limit per (re)plan, seconds.
    pub timeout: f64,
    /// Parallel runs [default: all cores].
    pub jobs: Option<usize>,
    /// Output directory: runs.csv and summary.json.
    pub out: PathBuf,
    pub quiet: bool,
}

#[derive(Clone, Debug)]
pub struct ReactiveArgs {
    /// Control steps to time.
    pub steps: usize,
    /// Familiar obstacles (boxes) in a 15 m x 15 m world.
    pub obstacles: usize,
    /// Sensed unknown cylinders near the robot's way.
    pub unknown: usize,
    pub seed: u64,
}

/// One run of `c3c bench unknown`.
#[derive(Clone, Debug, Serialize)]
pub struct UnknownRun {
    pub seed: u64,
    pub mode: &'static str,
    pub case: &'static str,
    pub unknown: usize,
    /// With every obstacle known, the robot could not reach the goal area through freespace
    /// (without moving the crate): the hallway is really blocked.
    pub blocked: bool,
    pub reached_goal: bool,
    pub collisions: usize,
    pub replans: usize,
    /// The replans per cause.
    pub replan_causes: ReplanCauses,
    pub contract_breaks: usize,
    pub min_clearance: f64,
    pub sim_time_s: f64,
    pub distance: f64,
    pub planning_time_s: f64,
    pub control_steps: u64,
    pub control_step_mean_us: f64,
    pub safety_stops: u64,
    pub route_fallbacks: u64,
    /// Stalls of the executor (each a replan).
    pub stalls: usize,
    pub wall_time_s: f64,
    pub pushed_crate: bool,
    pub failure: String,
}

fn scenario_source() -> Source {
    Source {
        domain_name: "domains/minitaur.c3".into(),
        domain_text: crate::MINITAUR_DOMAIN.into(),
        problem_name: "unknown-environment.c3".into(),
        problem_text: crate::scenarios::unknown_environment(),
    }
}

pub const CASES: [HallwayCase; 3] = [HallwayCase::None, HallwayCase::Sparse, HallwayCase::Blocked];

/// One seeded run of the unknown-environment scenario.
pub fn unknown_run(
    seed: u64,
    mode: Mode,
    executor: Executor,
    timeout: f64,
) -> Result<UnknownRun, String> {
    let t0 = Instant::now();
    let prepared = session::prepare(scenario_source())?;
    let w = &prepared.inst.problem.world;
    let ground = w.body_index("ground").ok_or("the scenario has no ground")?;
    let case = CASES[(seed % 3) as usize];
    let cyl = hallway::hallway(case, seed, ground, "ground", w.robot.radius);
    let goal = w
        .regions
        .iter()
        .find(|r| r.name == "goal-area")
        .map(|r| r.polygon.clone())
        .ok_or("the scenario has no goal-area")?;
    let blocked = !unknown::connected(w, &cyl, ground, w.robot.pose.xy(), &goal);
    let opts = RunOptions {
        mode,
        seed,
        executor,
        plan_timeout: Duration::from_secs_f64(timeout),
        ..RunOptions::default()
    };
    let s = session::run(&prepared, cyl.clone(), RangeSensor::default(), &opts);
    let o = &s.run.outcome;
    let pushed = s
        .run
        .events
        .iter()
        .any(|e| e.kind == "behaviour" && e.detail.starts_with("mount"));
    Ok(UnknownRun {
        seed,
        mode: mode.name(),
        case: case.name(),
        unknown: cyl.len(),
        blocked,
        reached_goal: o.reached_goal,
        collisions: o.collisions,
        replans: o.replans,
        replan_causes: o.replan_causes,
        contract_breaks: o.contract_breaks,
        min_clearance: o.min_clearance,
        sim_time_s: o.sim_time_s,
        distance: o.distance,
        planning_time_s: o.planning_time_s,
        control_steps: o.control_steps,
        control_step_mean_us: o.control_step_mean_us,
        safety_stops: o.safety_stops,
        route_fallbacks: o.route_fallbacks,
        stalls: s.run.events.iter().filter(|e| e.kind == "stall").count(),
        wall_time_s: t0.elapsed().as_secs_f64(),
        pushed_crate: pushed,
        failure: o.failure.clone().unwrap_or_default(),
    })
}

/// Aggregates of a set of runs.
#[derive(Clone, Debug, Serialize)]
pub struct UnknownSummary {
    pub mode: String,
    pub case: String,
    pub runs: usize,
    pub reached: usize,
    pub collisions: usize,
    pub mean_replans: f64,
    /// The replans of these runs, per cause.
    pub replan_causes: ReplanCauses,
    pub runs_with_replans: usize,
    /// Runs whose hallway was really blocked, and replans in runs where it was not.
    pub blocked_runs: usize,
    pub replans_when_open: usize,
    pub pushed_crate: usize,
    pub min_clearance: f64,
    pub mean_sim_time_s: f64,
    /// Runs where the route executor drove a motion (none with the reactive executor).
    pub runs_with_fallback: usize,
    /// Stalls of the executor (each a replan), over all runs.
    pub stalls: usize,
}

pub fn summarize(runs: &[UnknownRun]) -> Vec<UnknownSummary> {
    let mut out = vec![];
    for mode in ["global", "local"] {
        for case in ["none", "sparse", "blocked", "all"] {
            let rs: Vec<&UnknownRun> = runs
                .iter()
                .filter(|r| r.mode == mode && (case == "all" || r.case == case))
                .collect();
            if rs.is_empty() {
                continue;
            }
            let n = rs.len();
            out.push(UnknownSummary {
                mode: mode.into(),
                case: case.into(),
                runs: n,
                reached: rs.iter().filter(|r| r.reached_goal).count(),
                collisions: rs.iter().map(|r| r.collisions).sum(),
                mean_replans: rs.iter().map(|r| r.replans as f64).sum::<f64>() / n as f64,
                replan_causes: rs.iter().fold(ReplanCauses::default(), |mut acc, r| {
                    acc.add(&r.replan_causes);
                    acc
                }),
                runs_with_replans: rs.iter().filter(|r| r.replans > 0).count(),
                blocked_runs: rs.iter().filter(|r| r.blocked).count(),
                replans_when_open: rs.iter().filter(|r| !r.blocked).map(|r| r.replans).sum(),
                pushed_crate: rs.iter().filter(|r| r.pushed_crate).count(),
                min_clearance: rs
                    .iter()
                    .map(|r| r.min_clearance)
                    .fold(f64::INFINITY, f64::min),
                mean_sim_time_s: rs.iter().map(|r| r.sim_time_s).sum::<f64>() / n as f64,
                runs_with_fallback: rs.iter().filter(|r| r.route_fallbacks > 0).count(),
                stalls: rs.iter().map(|r| r.stalls).sum(),
            });
        }
    }
    out
}

pub fn summary_table(sums: &[UnknownSummary]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "| mode | case | runs | goal reached | collisions | mean replans | replans: contract-broken / effect-not-reached / behaviour-refused / stall | runs with replans | blocked | replans when open | crate pushed | route fallback | stalls | min clearance (m) | mean sim time (s) |"
    );
    let _ = writeln!(
        s,
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for u in sums {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} ({:.0} %) | {} | {:.2} | {} / {} / {} / {} | {} | {} | {} | {} | {} | {} | {:.3} | {:.1} |",
            u.mode,
            u.case,
            u.runs,
            u.reached,
            100.0 * u.reached as f64 / u.runs.max(1) as f64,
            u.collisions,
            u.mean_replans,
            u.replan_causes.contract_broken,
            u.replan_causes.effect_not_reached,
            u.replan_causes.behaviour_refused,
            u.replan_causes.stall,
            u.runs_with_replans,
            u.blocked_runs,
            u.replans_when_open,
            u.pushed_crate,
            u.runs_with_fallback,
            u.stalls,
            u.min_clearance,
            u.mean_sim_time_s
        );
    }
    s
}

fn csv(runs: &[UnknownRun]) -> String {
    let mut s = String::from("seed,mode,case,unknown,blocked,reached_goal,collisions,replans,replans_contract_broken,replans_effect_not_reached,replans_behaviour_refused,replans_stall,contract_breaks,min_clearance,sim_time_s,distance,planning_time_s,control_steps,control_step_mean_us,safety_stops,route_fallbacks,stalls,wall_time_s,pushed_crate,failure\n");
    for r in runs {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{:.6},{:.3},{:.3},{:.6},{},{:.3},{},{},{},{:.3},{},\"{}\"",
            r.seed,
            r.mode,
            r.case,
            r.unknown,
            r.blocked,
            r.reached_goal,
            r.collisions,
            r.replans,
            r.replan_causes.contract_broken,
            r.replan_causes.effect_not_reached,
            r.replan_causes.behaviour_refused,
            r.replan_causes.stall,
            r.contract_breaks,
            r.min_clearance,
            r.sim_time_s,
            r.distance,
            r.planning_time_s,
            r.control_steps,
            r.control_step_mean_us,
            r.safety_stops,
            r.route_fallbacks,
            r.stalls,
            r.wall_time_s,
            r.pushed_crate,
            r.failure.replace('"', "'")
        );
    }
    s
}

/// Why an execution benchmark did not run: bad options or output (exit 2), or a bug (exit 3).
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    #[error("{0}")]
    Usage(String),
    #[error("internal error: {0}")]
    Internal(String),
}

/// `c3c bench unknown`: runs the sweep, writes `runs.csv` and `summary.json` into `a.out`, and
/// returns the summary table to print.
pub fn unknown_main(a: &UnknownArgs) -> Result<String, BenchError> {
    if a.seeds == 0 || a.jobs == Some(0) || !(a.timeout.is_finite() && a.timeout > 0.0) {
        return Err(BenchError::Usage(
            "--seeds and --jobs must be at least 1, --timeout positive".into(),
        ));
    }
    if let Err(e) = std::fs::create_dir_all(&a.out) {
        return Err(BenchError::Usage(format!(
            "cannot create `{}`: {e}",
            a.out.display()
        )));
    }
    let modes: Vec<Mode> = match a.contracts {
        Some(m) => vec![m],
        None => vec![Mode::Global, Mode::Local],
    };
    let jobs: Vec<(u64, Mode)> = modes
        .iter()
        .flat_map(|m| (0..a.seeds).map(move |s| (s, *m)))
        .collect();
    let pb = crate::bench::progress(jobs.len() as u64, "unknown", a.quiet);
    let pool = match crate::bench::worker_pool(a.jobs.unwrap_or(0)) {
        Ok(p) => p,
        Err(e) => return Err(BenchError::Usage(e.to_string())),
    };
    let t0 = Instant::now();
    let results: Vec<Result<UnknownRun, String>> = pool.install(|| {
        jobs.par_iter()
            .progress_with(pb.clone())
            .map(|(s, m)| unknown_run(*s, *m, a.executor, a.timeout))
            .collect()
    });
    pb.finish_and_clear();
    let mut runs = vec![];
    for r in results {
        match r {
            Ok(r) => runs.push(r),
            Err(e) => return Err(BenchError::Internal(e)),
        }
    }
    let sums = summarize(&runs);
    let table = summary_table(&sums);
    let doc = json!({
        "format": "c3c-bench-unknown/1",
        "seeds": a.seeds,
        "executor": a.executor.name(),
        "timeout_s": a.timeout,
        "wall_time_s": t0.elapsed().as_secs_f64(),
        "summary": sums,
    });
    let write = |name: &str, text: String| {
        let p = a.out.join(name);
        std::fs::write(&p, text).map_err(|e| format!("cannot write `{}`: {e}", p.display()))
    };
    if let Err(e) =
        write("runs.csv", csv(&runs)).and_then(|_| write("summary.json", format!("{doc:#}\n")))
    {
        return Err(BenchError::Usage(e));
    }
    Ok(format!(
        "{table}\n{} runs in {:.1} s; runs.csv and summary.json in {}\n",
        runs.len(),
        t0.elapsed().as_secs_f64(),
        a.out.display()
    ))
}

/// A 15 m x 15 m world of `n` separated random boxes (0.3-1.2 m a side), for timing.
pub fn timing_world(n: usize, seed: u64) -> (Polygon, Vec<Polygon>) {
    let ground =
        Polygon::rectangle(15.0, 15.0).transformed(&c3c_geometry::Pose::new(7.5, 7.5, 0.0));
    let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(seed);
    let mut boxes: Vec<(Point, f64)> = vec![];
    let mut out = vec![];
    let mut tries = 0;
    while out.len() < n && tries < 100_000 {
        tries += 1;
        let s = 0.3 + 0.9 * rng.random::<f64>();
        let c = [
            1.5 + 12.0 * rng.random::<f64>(),
            1.5 + 12.0 * rng.random::<f64>(),
        ];
        if boxes.iter().any(|(d, t)| {
            (c[0] - d[0]).abs() < (s + t) / 2.0 + 1.4 && (c[1] - d[1]).abs() < (s + t) / 2.0 + 1.4
        }) {
            continue;
        }
        boxes.push((c, s));
        let th = std::f64::consts::PI * rng.random::<f64>();
        out.push(Polygon::rectangle(s, s).transformed(&c3c_geometry::Pose::new(c[0], c[1], th)));
    }
    (ground, out)
}

/// `c3c bench reactive`: time per control step.
pub fn reactive_main(a: &ReactiveArgs) -> Result<String, BenchError> {
    let (ground, obstacles) = timing_world(a.obstacles, a.seed);
    let r = 0.3;
    let mut rng0 = rand::rngs::ChaCha8Rng::seed_from_u64(a.seed ^ 0x73_7461_7274);
    let start = loop {
        let p = [
            1.0 + 13.0 * rng0.random::<f64>(),
            1.0 + 13.0 * rng0.random::<f64>(),
        ];
        if obstacles.iter().all(|o| o.distance_to_point(p) > r + 0.1) {
            break p;
        }
    };
    let t_build = Instant::now();
    let mut ctl = match Controller::new(&ground, &obstacles, r, start, &ReactiveParams::default()) {
        Ok(c) => c,
        Err(e) => return Err(BenchError::Internal(e.to_string())),
    };
    let build = t_build.elapsed();
    let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(a.seed ^ 0x7265_6163);
    let mut free = || loop {
        let p = [
            1.0 + 13.0 * rng.random::<f64>(),
            1.0 + 13.0 * rng.random::<f64>(),
        ];
        if ctl.is_free(p) {
            break p;
        }
    };
    let points: Vec<(Point, f64, Point)> = (0..a.steps.max(1))
        .map(|k| (free(), k as f64 * 0.7, free()))
        .collect();
    let unknown: Vec<(Point, f64)> = (0..a.unknown)
        .map(|k| ([2.0 + 2.5 * k as f64, 7.5], 0.2))
        .collect();
    let mut times = Vec::with_capacity(points.len());
    let mut sink = 0.0;
    for (x, psi, goal) in &points {
        let t = Instant::now();
        let (v, w) = ctl.unicycle(*x, *psi, *goal, &unknown);
        times.push(t.elapsed().as_secs_f64() * 1e6);
        sink += v + w;
    }
    times.sort_by(|a, b| a.total_cmp(b));
    let q = |f: f64| times[((times.len() - 1) as f64 * f).round() as usize];
    let mean = times.iter().sum::<f64>() / times.len() as f64;
    Ok(format!(
        "reactive control step, {} familiar obstacles ({} purge steps), {} sensed unknown, {} rays: mean {:.1} µs, median {:.1} µs, p95 {:.1} µs, p99 {:.1} µs, max {:.1} µs over {} steps (controller built in {:.1} ms){}\n",
        obstacles.len(),
        ctl.diffeo().node_count(),
        a.unknown,
        ReactiveParams::default().law.rays,
        mean,
        q(0.5),
        q(0.95),
        q(0.99),
        q(1.0),
        times.len(),
        build.as_secs_f64() * 1e3,
        if sink.is_finite() { "" } else { " (non-finite commands!)" }
    ))
}
