//! Configurations back into states, and step text: what the executive needs of an instance to
//! replan from where the robot actually is, as free functions of the task layer.

use super::{Config, Instance, State, Value};

/// The state of `inst` standing for `cfg` (world-bound variables set from it, the rest from
/// `base`).
pub fn state_of(inst: &Instance, base: &State, cfg: &Config) -> State {
    let mut s = base.clone();
    let w = &inst.problem.world;
    if let Some(g) = inst.pose_var[0] {
        s.0[g] = Value::Pose(cfg.robot);
    }
    if let Some(g) = inst.support_var[0] {
        s.0[g] = Value::Obj(w.object_of_body(cfg.robot_on));
    }
    if let Some(g) = inst.holding_var {
        s.0[g] = match cfg.holding {
            Some(h) => Value::Obj(w.object_of_body(h)),
            None => Value::None,
        };
    }
    for b in 0..w.bodies.len() {
        let o = w.object_of_body(b);
        if let Some(g) = inst.pose_var.get(o).copied().flatten() {
            s.0[g] = Value::Pose(cfg.poses[b]);
        }
        if let (Some(g), Some(on)) = (inst.support_var.get(o).copied().flatten(), cfg.on[b]) {
            s.0[g] = Value::Obj(w.object_of_body(on));
        }
    }
    s
}

/// `(action args...)` of a step with parameter values `params`, for events.
pub fn step_text(inst: &Instance, action: &str, params: &[Value]) -> String {
    let args: Vec<String> = params.iter().map(|v| inst.value_text(v)).collect();
    format!("({action} {})", args.join(" "))
}
