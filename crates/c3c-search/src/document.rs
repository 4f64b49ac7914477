//! The states and steps of a run as the formats write them (`c3c-plan/1`), shared by the
//! pipeline's documents and the explanation.

use c3c_formats::plan as format;
use c3c_model::world::Role;
use c3c_task::{Instance, State, Value};
use std::collections::BTreeMap;

/// A pose on the planner's own 1e-9 grid, so that rigid pushes stay rigid to within 1e-9.
fn pose_doc(p: &c3c_geometry::Pose) -> c3c_formats::world::Pose {
    let r = |x: f64| (x * 1e9).round() / 1e9;
    [r(p.x), r(p.y), r(p.theta)]
}

pub(crate) fn value_doc(inst: &Instance, v: &Value) -> Option<format::Value> {
    match v {
        Value::Unset | Value::None => None,
        Value::Obj(o) => Some(format::Value::Object(inst.problem.objects[*o].0.clone())),
        Value::Pose(p) => Some(format::Value::Pose(pose_doc(p))),
        Value::Real(r) => Some(format::Value::Real(*r)),
    }
}

/// A state of `inst` as written in plans.
pub fn state_doc(inst: &Instance, s: &State) -> format::State {
    let w = &inst.problem.world;
    let cfg = inst.config(s);
    let mut bodies = BTreeMap::new();
    for (b, body) in w.bodies.iter().enumerate() {
        if body.role == Role::Movable {
            bodies.insert(
                body.name.clone(),
                format::BodyState {
                    on: cfg.on[b].map(|x| w.bodies[x].name.clone()),
                    pose: pose_doc(&cfg.poses[b]),
                },
            );
        }
    }
    let mut variables = BTreeMap::new();
    for (g, gv) in inst.vars.iter().enumerate() {
        if inst.domain.variables[gv.var].world.is_none() {
            variables.insert(gv.label.clone(), value_doc(inst, &s.0[g]));
        }
    }
    format::State {
        bodies,
        robot: format::RobotState {
            holding: cfg.holding.map(|h| w.bodies[h].name.clone()),
            on: w.bodies[cfg.robot_on].name.clone(),
            pose: pose_doc(&cfg.robot),
        },
        variables,
    }
}

/// A step of a plan as written in plans.
pub fn step_doc(inst: &Instance, st: &crate::planning::Step) -> format::Step {
    let ga = &inst.actions[st.action];
    let a = &inst.domain.actions[ga.action];
    format::Step {
        action: a.name.clone(),
        args: a
            .params
            .iter()
            .zip(&st.params)
            .map(|(p, v)| (p.name.clone(), value_doc(inst, v)))
            .collect(),
        cost: st.cost,
        state: state_doc(inst, &st.state),
    }
}
