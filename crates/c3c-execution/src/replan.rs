//! Replanning problems: the original problem text with the world brought up to date.
//!
//! When a contract breaks, the deliberative layer plans again from where the robot really is,
//! with the obstacles it has sensed added to its map. The new problem is written as `.c3` text,
//! so that it goes through the same checks as any problem (and can be saved and inspected): the
//! robot's and the movable bodies' entries are rewritten with their current poses, supports and
//! grasp, every sensed cylinder becomes a `static` body standing on its support (its
//! circumscribing 16-gon, grown by the localisation margin), non-world variables get their
//! current values in `:init`, and everything else (surfaces, static bodies, regions, the goal)
//! is the original text.

use super::unknown::Cylinder;
use c3c_geometry::{Point, Polygon, Pose};
use c3c_model::world::Role;
use c3c_syntax::ast::Problem as AstProblem;
use c3c_syntax::diagnostics::render_human;
use c3c_task::{Config, Instance, State, Value};
use std::fmt::Write as _;

/// Height of a sensed cylinder's top, metres (taller than any jump: the robot walks around).
pub const SENSED_HEIGHT: f64 = 1.0e3;

/// A compiled problem with its source text (kept for the next replan).
pub struct Source {
    pub domain_name: String,
    pub domain_text: String,
    pub problem_name: String,
    pub problem_text: String,
}

/// Reads, checks and compiles a domain and a problem given as text, by the pipeline's own
/// loader (`c3c_search::driver::load_text`, as `c3c plan` does); errors are rendered
/// diagnostics.
pub fn compile(src: &Source) -> Result<(Instance, AstProblem), String> {
    compile_within(src, c3c_task::Deadline::none())
}

/// [`compile`] within a time budget: once `deadline` passes, grounding stops (the instance
/// counts `ungrounded_at_deadline`, and planning on it answers `unsolved`, timeout, at once).
pub fn compile_within(
    src: &Source,
    deadline: c3c_task::Deadline,
) -> Result<(Instance, AstProblem), String> {
    use c3c_search::driver::InstanceError;
    let loaded = c3c_search::driver::load_text(
        (&src.domain_name, &src.domain_text),
        Some((&src.problem_name, &src.problem_text)),
    );
    let errors = || {
        let errs: Vec<_> = loaded
            .diagnostics
            .iter()
            .filter(|d| d.is_error())
            .cloned()
            .collect();
        render_human(&errs, &loaded.sources, false)
    };
    match (loaded.instance_within(deadline), loaded.problem_ast.clone()) {
        (Ok(inst), Some(ast)) => Ok((inst, ast)),
        (Err(InstanceError::Internal(e)), _) => Err(format!("internal error: {e}")),
        (Err(InstanceError::TooLarge(d)), _) => Err(d.message.clone()),
        _ if loaded.has_errors() => Err(errors()),
        _ => Err("expected a domain and a problem".into()),
    }
}

fn num(x: f64) -> String {
    let x = if x == 0.0 { 0.0 } else { x }; // no "-0"
    format!("{x}")
}

fn pose_text(p: &Pose) -> String {
    format!("({} {} {})", num(p.x), num(p.y), num(p.theta))
}

/// The problem being executed: its text, AST and compiled instance.
pub struct Current<'a> {
    pub text: &'a str,
    pub ast: &'a AstProblem,
    pub inst: &'a Instance,
}

/// The new problem text: `text` (whose AST is `ast`, compiled as `inst`) with the world at `cfg`
/// (non-world variables from `state`) and the `sensed` cylinders grown by `grow` added as
/// static bodies. `round` numbers the replan (in the problem's name).
pub fn problem_text(
    current: &Current,
    state: &State,
    cfg: &Config,
    sensed: &[Cylinder],
    grow: f64,
    round: usize,
) -> String {
    let (text, ast, inst) = (current.text, current.ast, current.inst);
    let w = &inst.problem.world;
    // (start, end, replacement), spliced from the end.
    let mut edits: Vec<(usize, usize, String)> = vec![];
    let mut last_entry_end = 0;
    for e in &ast.world {
        last_entry_end = last_entry_end.max(e.span.end);
        let name = e.name.as_str();
        if &*e.kind.name == "robot" {
            let r = &w.robot;
            let holding = cfg
                .holding
                .map(|h| w.bodies[h].name.clone())
                .unwrap_or_else(|| "none".into());
            edits.push((
                e.span.start,
                e.span.end,
                format!(
                    "(robot {} :on {} :pose {} :radius {} :max-jump-height {} :max-jump-distance {} :holding {})",
                    r.name,
                    w.bodies[cfg.robot_on].name,
                    pose_text(&cfg.robot),
                    num(r.radius),
                    num(r.max_jump_height),
                    num(r.max_jump_distance),
                    holding
                ),
            ));
            continue;
        }
        let Some(b) = w.body_index(name) else {
            continue;
        };
        let body = &w.bodies[b];
        if body.role != Role::Movable {
            continue;
        }
        let pts: Vec<String> = body
            .polygon
            .points
            .iter()
            .map(|p| format!("({} {})", num(p[0]), num(p[1])))
            .collect();
        let on = cfg.on[b]
            .or(body.on)
            .map(|s| w.bodies[s].name.clone())
            .unwrap_or_default();
        edits.push((
            e.span.start,
            e.span.end,
            format!(
                "({} {} :on {} :z {} :pose {} :polygon ({}))",
                e.kind.name,
                body.name,
                on,
                num(body.z),
                pose_text(&cfg.poses[b]),
                pts.join(" ")
            ),
        ));
    }
    // Sensed obstacles, after the last world entry.
    let taken: Vec<&str> = inst.problem.objects.iter().map(|o| o.0.as_str()).collect();
    let mut added = String::new();
    let mut k = 0;
    for (support, ring) in sensed_pieces(inst, cfg, sensed, grow) {
        let name = loop {
            k += 1;
            let n = format!("sensed-{k}");
            if !taken.contains(&n.as_str()) {
                break n;
            }
        };
        let z = w.bodies[support].z + SENSED_HEIGHT;
        let pts: Vec<String> = ring
            .iter()
            .map(|p| format!("({} {})", num(p[0]), num(p[1])))
            .collect();
        let _ = write!(
            added,
            "\n    (static {name} :on {} :z {} :polygon ({}))",
            w.bodies[support].name,
            num(z),
            pts.join(" ")
        );
    }
    if !added.is_empty() {
        edits.push((last_entry_end, last_entry_end, added));
    }
    // Non-world variables: their current values replace `:init`.
    let mut facts = vec![];
    for (g, gv) in inst.vars.iter().enumerate() {
        if inst.domain.variables[gv.var].world.is_some() {
            continue;
        }
        let v = state.0.get(g).copied().unwrap_or(Value::Unset);
        let vt = match v {
            Value::Unset => continue,
            Value::None => "none".to_string(),
            Value::Obj(o) => inst.problem.objects[o].0.clone(),
            Value::Pose(p) => pose_text(&p),
            Value::Real(r) => num(r),
        };
        facts.push(format!("(= {} {vt})", gv.label));
    }
    if let Some(first) = ast.init.first() {
        for (i, f) in ast.init.iter().enumerate() {
            let rep = if i == 0 {
                facts.join(" ")
            } else {
                String::new()
            };
            edits.push((f.span.start, f.span.end, rep));
        }
        let _ = first;
    } else if !facts.is_empty() {
        // No `:init` section: add one before `(:goal`.
        if let Some(g) = ast.goal.first() {
            if let Some(at) = text[..g_span_start(g)].rfind("(:goal") {
                edits.push((at, at, format!("(:init {})\n  ", facts.join(" "))));
            }
        }
    }
    // The problem's name.
    edits.push((
        ast.name.span.start,
        ast.name.span.end,
        format!("{}-replan-{round}", ast.name.name),
    ));
    c3c_syntax::span::splice(text, edits)
}

/// The sensed cylinders as static footprints, per support: their circumscribing 16-gons grown
/// by `grow`, merged where they overlap, minus what already stands on the support (bodies, the
/// robot, the held object: the cylinders did not overlap them, only their margins can) and
/// clipped to the support. Holes of a merged piece are filled (conservative).
pub fn sensed_pieces(
    inst: &Instance,
    cfg: &Config,
    sensed: &[Cylinder],
    grow: f64,
) -> Vec<(usize, Vec<Point>)> {
    use geo::BooleanOps;
    let w = &inst.problem.world;
    let mut supports: Vec<usize> = sensed.iter().map(|c| c.support).collect();
    supports.sort_unstable();
    supports.dedup();
    let mut out = vec![];
    for s in supports {
        if s >= w.bodies.len() {
            continue;
        }
        let disks: Vec<geo::Polygon<f64>> = sensed
            .iter()
            .filter(|c| c.support == s)
            .map(|c| super::unknown::footprint(c, grow).to_geo())
            .collect();
        let merged = geo::unary_union(&disks);
        let mut taken: Vec<geo::Polygon<f64>> = (0..w.bodies.len())
            .filter(|b| *b != s && cfg.on[*b] == Some(s))
            .map(|b| w.bodies[b].polygon.transformed(&cfg.poses[b]).to_geo())
            .collect();
        if cfg.robot_on == s {
            taken.push(Polygon::circumscribing_disk(cfg.robot.xy(), w.robot.radius, 16).to_geo());
        }
        let support = w.bodies[s].polygon.transformed(&cfg.poses[s]).to_geo();
        let free = merged.intersection(&support);
        let pieces = if taken.is_empty() {
            free
        } else {
            free.difference(&geo::unary_union(&taken))
        };
        for piece in pieces.0 {
            let mut ring: Vec<Point> = piece.exterior().0.iter().map(|c| [c.x, c.y]).collect();
            if ring.len() > 1 && ring.first() == ring.last() {
                ring.pop();
            }
            if let Ok(p) = Polygon::new(ring) {
                if p.area() > 1e-6 {
                    out.push((s, p.points));
                }
            }
        }
    }
    out
}

fn g_span_start(c: &c3c_syntax::ast::Condition) -> usize {
    c.span().start
}
