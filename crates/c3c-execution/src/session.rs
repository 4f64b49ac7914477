//! `c3c run`: plan, execute on the simulated Minitaur, and report (text, `c3c-run/1` JSON trace,
//! rendered trajectory). The command line only parses arguments and prints what this returns.

use super::executive::{self, trace::trace, Run, RunOptions};
use super::replan::{self, Source};
use super::sensor::RangeSensor;
use super::sim::Minitaur;
use super::unknown::{self, Cylinder};
use c3c_formats::run::{RunInfo, RunTrace, SensorInfo};
use c3c_syntax::ast::Problem as AstProblem;
use c3c_task::Instance;
use std::fmt::Write as _;

/// Where unknown obstacles come from.
#[derive(Clone, Debug)]
pub enum UnknownSource {
    None,
    /// A `c3c-unknown/1` document: its name (for messages) and text.
    File {
        name: String,
        text: String,
    },
    Random(usize),
    Given(Vec<Cylinder>),
}

pub struct Session {
    pub run: Run,
    pub unknown: Vec<Cylinder>,
    /// The `c3c-run/1` document (its samples are the run's recorded samples).
    pub trace: RunTrace,
}

/// A problem ready to run: its source, compiled instance and AST.
pub struct Prepared {
    pub src: Source,
    pub inst: Instance,
    pub ast: AstProblem,
}

/// Compiles a domain and a problem given as text (errors rendered).
pub fn prepare(src: Source) -> Result<Prepared, String> {
    prepare_within(src, c3c_task::Deadline::none())
}

/// [`prepare`] within the first plan's time budget (`c3c run --timeout`, from the start of the
/// command): grounding stops once `deadline` passes.
pub fn prepare_within(src: Source, deadline: c3c_task::Deadline) -> Result<Prepared, String> {
    let (inst, ast) = replan::compile_within(&src, deadline)?;
    Ok(Prepared { src, inst, ast })
}

/// The unknown obstacles of a run.
pub fn unknown_obstacles(
    p: &Prepared,
    from: &UnknownSource,
    seed: u64,
) -> Result<Vec<Cylinder>, String> {
    let w = &p.inst.problem.world;
    Ok(match from {
        UnknownSource::None => vec![],
        UnknownSource::Given(v) => v.clone(),
        UnknownSource::Random(n) => unknown::random(w, *n, seed),
        UnknownSource::File { name, text } => {
            unknown::parse(text, w).map_err(|e| format!("`{name}`: {e}"))?
        }
    })
}

/// Plans and executes, with the given unknown obstacles and sensor.
pub fn run(
    p: &Prepared,
    unknown: Vec<Cylinder>,
    sensor: RangeSensor,
    opts: &RunOptions,
) -> Session {
    let world = &p.inst.problem.world;
    let mut sim = Minitaur::new(world, unknown.clone(), sensor.clone(), opts.seed);
    let mut run = executive::execute(&p.src, &p.inst, &p.ast, &mut sim, unknown.len(), opts);
    sim.final_record();
    let a = &sim.acct;
    run.outcome.collisions = a.collisions;
    run.outcome.min_clearance = round(a.min_clearance);
    run.outcome.min_clearance_known = round(a.min_clearance_known);
    run.outcome.min_clearance_unknown = round(a.min_clearance_unknown);
    run.outcome.distance = round(a.distance);
    if let (Some(what), true) = (&a.first_collision, run.outcome.failure.is_none()) {
        run.outcome.failure = Some(format!("collision with {what}"));
    }
    let samples = std::mem::take(&mut sim.samples);
    let mut limits = sim.limits.named();
    limits.extend(
        sim.profile
            .named()
            .into_iter()
            .map(|(k, v)| (format!("profile.{k}"), v)),
    );
    let info = RunInfo {
        domain: p.inst.domain.name.clone(),
        problem: p.inst.problem.name.clone(),
        contracts: opts.mode.name().into(),
        seed: opts.seed,
        sensor: SensorInfo {
            rays: sensor.rays,
            range: sensor.range,
            noise_sd: sensor.noise_sd,
        },
        limits,
        control_period_s: super::sim::PERIOD,
        unknown: unknown::to_file(&unknown).obstacles,
        first_collision: a.first_collision.clone(),
    };
    let trace = trace(&run, info, samples);
    Session {
        run,
        unknown,
        trace,
    }
}

fn round(x: f64) -> f64 {
    if x.is_finite() {
        (x * 1e6).round() / 1e6
    } else {
        x
    }
}

/// The human summary of a run.
pub fn summary_text(p: &Prepared, s: &Session, opts: &RunOptions) -> String {
    let o = &s.run.outcome;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "; run of problem `{}` (domain `{}`), contracts {}, seed {}: {}",
        p.inst.problem.name,
        p.inst.domain.name,
        opts.mode.name(),
        opts.seed,
        if o.reached_goal && o.collisions == 0 {
            "goal reached"
        } else if o.reached_goal {
            "goal reached, with collisions"
        } else {
            "goal not reached"
        }
    );
    if let Some(f) = &o.failure {
        let _ = writeln!(out, "; {f}");
    }
    for e in &s.run.events {
        let _ = writeln!(out, "{:8.2} s  {:<16} {}", e.t, e.kind, e.detail);
    }
    let _ = writeln!(
        out,
        "; simulated time {:.2} s, distance {:.2} m, {} step(s) executed, {} plan(s), {} replan(s), {} contract break(s)",
        o.sim_time_s,
        o.distance,
        o.steps_executed,
        s.run.plans.len(),
        o.replans,
        o.contract_breaks
    );
    let _ = writeln!(
        out,
        "; collisions {}, minimum clearance {:.4} m (known {:.4} m, unknown {})",
        o.collisions,
        o.min_clearance,
        o.min_clearance_known,
        if o.min_clearance_unknown.is_finite() {
            format!("{:.4} m", o.min_clearance_unknown)
        } else {
            "none on the robot's way".into()
        }
    );
    let _ = writeln!(
        out,
        "; unknown obstacles {} ({} sensed); planning time {:.1} ms; {} reactive control steps, {:.1} µs mean, {:.1} µs max",
        o.unknown_obstacles,
        o.sensed_obstacles,
        o.planning_time_s * 1e3,
        o.control_steps,
        o.control_step_mean_us,
        o.control_step_max_us
    );
    out
}
