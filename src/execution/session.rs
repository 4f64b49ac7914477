//! `c3c run`: plan, execute on the simulated Minitaur, and report (text, `c3c-run/1` JSON trace,
//! rendered trajectory). The command line only parses arguments and prints what this returns.

use super::executive::{self, Run, RunOptions};
use super::replan::{self, Source};
use super::sensor::RangeSensor;
use super::sim::Minitaur;
use super::unknown::{self, Cylinder};
use super::Behaviour;
use crate::compile::Instance;
use crate::geometry::Point;
use crate::render::Overlay;
use crate::syntax::ast::Problem as AstProblem;
use serde_json::{json, Value as Json};
use std::fmt::Write as _;

/// Where unknown obstacles come from.
#[derive(Clone, Debug)]
pub enum UnknownSource {
    None,
    File(std::path::PathBuf),
    Random(usize),
    Given(Vec<Cylinder>),
}

pub struct Session {
    pub run: Run,
    pub unknown: Vec<Cylinder>,
    pub samples: Vec<super::sim::Sample>,
    pub trace: Json,
    pub overlay: Overlay,
}

/// A problem ready to run: its source, compiled instance and AST.
pub struct Prepared {
    pub src: Source,
    pub inst: Instance,
    pub ast: AstProblem,
}

/// Compiles a domain and a problem given as text (errors rendered).
pub fn prepare(src: Source) -> Result<Prepared, String> {
    let (inst, ast) = replan::compile(&src)?;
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
        UnknownSource::File(path) => {
            let text = std::fs::read_to_string(path)
                .map_err(|e| format!("cannot read `{}`: {e}", path.display()))?;
            unknown::parse(&text, w).map_err(|e| format!("`{}`: {e}", path.display()))?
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
    let overlay = overlay_of(&run, &samples, &unknown);
    let trace = executive::trace_json(
        &run,
        json!({
            "domain": p.inst.domain.name,
            "problem": p.inst.problem.name,
            "contracts": opts.mode.name(),
            "seed": opts.seed,
            "sensor": {"rays": sensor.rays, "range": sensor.range, "noise_sd": sensor.noise_sd},
            "limits": sim.limits,
            "control_period_s": super::sim::PERIOD,
            "unknown": unknown::to_json(&unknown)["obstacles"],
            "first_collision": a.first_collision,
        }),
    );
    let mut trace = trace;
    if let Some(m) = trace.as_object_mut() {
        m.insert(
            "samples".into(),
            serde_json::to_value(&samples).unwrap_or(Json::Null),
        );
    }
    Session {
        run,
        unknown,
        samples,
        trace,
        overlay,
    }
}

fn round(x: f64) -> f64 {
    if x.is_finite() {
        (x * 1e6).round() / 1e6
    } else {
        x
    }
}

fn overlay_of(run: &Run, samples: &[super::sim::Sample], unknown: &[Cylinder]) -> Overlay {
    let mut pieces: Vec<(Vec<Point>, bool)> = vec![];
    let mut last_support = String::new();
    for s in samples {
        let pushing = s.behaviour == Behaviour::PushWalk;
        let jump = matches!(s.behaviour, Behaviour::JumpUp | Behaviour::JumpAcross);
        let new_piece = match pieces.last() {
            None => true,
            Some((_, p)) => *p != pushing || s.support != last_support || jump,
        };
        if new_piece {
            let mut pts = vec![];
            if let Some((prev, _)) = pieces.last() {
                if s.support == last_support && !jump {
                    if let Some(q) = prev.last() {
                        pts.push(*q);
                    }
                }
            }
            pieces.push((pts, pushing));
        }
        if let Some((pts, _)) = pieces.last_mut() {
            pts.push([s.x, s.y]);
        }
        last_support = s.support.clone();
    }
    let sensed_near = |c: &Cylinder| {
        run.sensed
            .iter()
            .any(|s| ((s.x - c.x).powi(2) + (s.y - c.y).powi(2)).sqrt() < c.radius.max(0.05))
    };
    let replan_times: Vec<f64> = run
        .events
        .iter()
        .filter(|e| e.kind == "replan")
        .map(|e| e.t)
        .collect();
    let at = |t: f64| {
        samples
            .iter()
            .min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))
            .map(|s| [s.x, s.y])
    };
    let o = &run.outcome;
    Overlay {
        pieces,
        unknown: unknown
            .iter()
            .map(|c| (c.centre(), c.radius, sensed_near(c)))
            .collect(),
        replans: replan_times.iter().filter_map(|t| at(*t)).collect(),
        collisions: vec![],
        subtitle: format!(
            "run: {}, {} replan{}, {} collision{}, {:.1} s",
            if o.reached_goal {
                "goal reached"
            } else {
                "goal not reached"
            },
            o.replans,
            if o.replans == 1 { "" } else { "s" },
            o.collisions,
            if o.collisions == 1 { "" } else { "s" },
            o.sim_time_s
        ),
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
