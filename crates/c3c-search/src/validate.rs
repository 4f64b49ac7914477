//! Re-validation of a plan before it is printed (VAL-style): every step's whole requirement
//! (certified and lazily checked conditions included) is checked again on the state before
//! the step, every effect is recomputed, and the world invariants are checked on every state.

use crate::planning::Step;
use c3c_geometry as geometry;
use c3c_model::world::Role;
use c3c_task::{footprint, ContractContext, Instance, Mode, State};

/// Problems found by replaying `steps` from the initial state; empty if the plan is valid.
/// The validator shares the semantics of conditions and effects with the planner
/// ([`c3c_task::eval`]) but none of its state: it decides every contract afresh.
pub fn validate_plan(inst: &Instance, mode: Mode, steps: &[Step]) -> Vec<String> {
    let cx = ContractContext::new(&inst.problem.world, mode);
    let mut errors = vec![];
    let mut s: State = inst.init.clone();
    errors.extend(
        world_problems(inst, &s)
            .into_iter()
            .map(|e| format!("initial state: {e}")),
    );
    for (i, step) in steps.iter().enumerate() {
        let Some(ga) = inst.actions.get(step.action) else {
            errors.push(format!("step {}: unknown action", i + 1));
            break;
        };
        let a = &inst.domain.actions[ga.action];
        let label = format!("step {} `{}`", i + 1, a.name);
        let cfg = inst.config(&s);
        for c in &a.requirement {
            if !inst.holds(&cx, &c.cond, &step.params, &s, &cfg) {
                errors.push(format!(
                    "{label}: requirement `{}` does not hold",
                    inst.cond_text(&c.cond, &step.params)
                ));
            }
        }
        match inst.apply(ga.action, &step.params, &s) {
            Some(next) if next == step.state => s = next,
            Some(_) => {
                errors.push(format!(
                    "{label}: the recorded state differs from the effects"
                ));
                s = step.state.clone();
            }
            None => {
                errors.push(format!("{label}: an effect cannot be evaluated"));
                break;
            }
        }
        errors.extend(
            world_problems(inst, &s)
                .into_iter()
                .map(|e| format!("{label}: {e}")),
        );
    }
    let holds = inst.goal_holds(&cx, &s);
    for (g, ok) in inst.goal().iter().zip(holds) {
        if !ok {
            errors.push(format!(
                "the goal `{}` does not hold at the end",
                inst.cond_text(&g.cond, &[])
            ));
        }
    }
    errors
}

/// The semantics of the world on one state: the robot's disk inside its support and clear of
/// the bodies on it; each movable body inside its support and clear of the others and the robot.
pub fn world_problems(inst: &Instance, s: &State) -> Vec<String> {
    let w = &inst.problem.world;
    let cfg = inst.config(s);
    let mut out = vec![];
    let r = w.robot.radius;
    let support = footprint(w, &cfg, cfg.robot_on);
    if !geometry::disk_inside_polygon(cfg.robot.xy(), r, &support) {
        out.push(format!(
            "the robot is not inside its support `{}`",
            w.bodies[cfg.robot_on].name
        ));
    }
    for (b, body) in w.bodies.iter().enumerate() {
        if cfg.on[b] == Some(cfg.robot_on)
            && !geometry::disk_clear_of_polygon(cfg.robot.xy(), r, &footprint(w, &cfg, b))
        {
            out.push(format!("the robot overlaps `{}`", body.name));
        }
    }
    for (b, body) in w.bodies.iter().enumerate() {
        if body.role != Role::Movable {
            continue;
        }
        let Some(sup) = cfg.on[b] else { continue };
        let fp = footprint(w, &cfg, b);
        if !geometry::polygon_inside_polygon(&fp, &footprint(w, &cfg, sup)) {
            out.push(format!(
                "`{}` is not inside its support `{}`",
                body.name, w.bodies[sup].name
            ));
        }
        for (o, other) in w.bodies.iter().enumerate() {
            if o != b
                && cfg.on[o] == Some(sup)
                && geometry::polygons_overlap(&fp, &footprint(w, &cfg, o))
                && (other.role == Role::Static || o > b)
            {
                out.push(format!("`{}` overlaps `{}`", body.name, other.name));
            }
        }
    }
    out
}
