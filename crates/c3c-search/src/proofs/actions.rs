//! How the grounded actions move the robot and the movable bodies, read from their effects and
//! requirements. The geometric abstraction is sound only for actions of the shapes recognised
//! here; one action that moves a body in any other way turns the geometric proofs off.

use c3c_model::{Cond, Term, WorldRole};
use c3c_task::{GroundAction, Instance, Value};

/// A grounded action's effect on the geometry, as the abstraction sees it.
#[derive(Clone, Debug, PartialEq)]
pub enum Move {
    /// It moves neither the robot nor a movable body, nor changes a support.
    None,
    /// The robot walks on `support` (a `motion` contract from its pose to its new pose).
    Walk,
    /// The robot jumps from `from` to `to` (bodies): a `jump` contract, a landing inside `to`
    /// clear of its static bodies (`within` or `clear`), and `clearance` if a `flight` contract
    /// bounds the bodies under the flight.
    Jump {
        from: usize,
        to: usize,
        max_height: Option<f64>,
        max_distance: Option<f64>,
        clearance: Option<f64>,
    },
    /// The robot pushes `body` (a `carry` contract, or `carry-shape` when `shape`; the robot
    /// moves rigidly with it).
    Push { body: usize, shape: bool },
}

/// The body an object value names.
fn body_of(inst: &Instance, v: Value) -> Option<usize> {
    match inst.problem.world.object_kind(v.as_obj()?)? {
        c3c_model::world::ObjectKind::Body(b) => Some(b),
        _ => None,
    }
}

fn role(inst: &Instance, t: &Term) -> Option<(WorldRole, Term)> {
    let Term::Var(v, args) = t else { return None };
    Some((inst.domain.variables[*v].world?, args.first()?.clone()))
}

/// `t` is `(VAR obj)` for the world variable of `role`, `obj` evaluated under the binding.
fn is_world_var(inst: &Instance, ga: &GroundAction, t: &Term, want: WorldRole, obj: usize) -> bool {
    match role(inst, t) {
        Some((r, a)) => r == want && inst.static_value(&a, &ga.binding) == Some(Value::Obj(obj)),
        None => false,
    }
}

/// The robot's support at the time of the action, when `t` names it: a body known at grounding
/// that the discrete requirements equate with `(on robot)`.
fn robot_support(inst: &Instance, ga: &GroundAction, t: &Term) -> Option<usize> {
    let v = inst.static_value(t, &ga.binding)?;
    let sv = inst.support_var[0]?;
    ga.pre
        .iter()
        .any(|(g, x)| *g == sv && *x == v)
        .then_some(())?;
    body_of(inst, v)
}

fn static_real(inst: &Instance, ga: &GroundAction, t: &Term) -> Option<f64> {
    inst.static_value(t, &ga.binding)?.as_real()
}

/// The contract calls of an action's requirement: (provider name, arguments).
fn calls<'a>(inst: &'a Instance, ga: &GroundAction) -> Vec<(&'static str, &'a [Term])> {
    inst.domain.actions[ga.action]
        .requirement
        .iter()
        .filter_map(|c| match &c.cond {
            Cond::Contract(k, args) => Some((inst.domain.contracts[*k].sig.name, args.as_slice())),
            _ => None,
        })
        .collect()
}

/// How a grounded action moves things, or `Err(why)` if it moves the robot or a movable body in
/// a way the abstraction does not model.
pub fn classify(inst: &Instance, ga: &GroundAction) -> Result<Move, String> {
    let a = &inst.domain.actions[ga.action];
    let w = &inst.problem.world;
    let mut robot_pose = None;
    let mut robot_on = None;
    let mut moved = vec![];
    for e in &a.effects {
        let Some(r) = inst.domain.variables[e.var].world else {
            continue;
        };
        let Some(obj) = e
            .args
            .first()
            .and_then(|t| inst.static_value(t, &ga.binding))
            .and_then(|v| v.as_obj())
        else {
            return Err(format!(
                "`{}` writes a world variable of a body not known at grounding",
                ga.label
            ));
        };
        match (r, obj) {
            (WorldRole::Holding, _) => {}
            (WorldRole::Pose, 0) => robot_pose = Some(&e.value),
            (WorldRole::Support, 0) => robot_on = Some(&e.value),
            (WorldRole::Pose, o) => moved.push((o, &e.value)),
            (WorldRole::Support, _) => {
                return Err(format!(
                    "`{}` changes what a movable body stands on",
                    ga.label
                ))
            }
        }
    }
    let calls = calls(inst, ga);
    let unmodelled = || {
        format!("`{}` moves the robot or a body without a `motion`, `jump` or `carry` contract the abstraction can read", ga.label)
    };
    if let [(o, to)] = moved.as_slice() {
        let body = w.object_kind(*o).and_then(|k| match k {
            c3c_model::world::ObjectKind::Body(b) => Some(b),
            _ => None,
        });
        let Some(body) = body else {
            return Err(unmodelled());
        };
        if robot_on.is_some() {
            return Err(unmodelled());
        }
        // carry(robot, support, object, robot-from, object-from, object-to), and the robot's
        // new pose the rigid image `object-to ∘ object-from⁻¹ ∘ robot-from`.
        let carries = |p: &str| {
            [
                c3c_providers::contracts::carry::SIG.name,
                c3c_providers::contracts::carry_shape::SIG.name,
            ]
            .contains(&p)
        };
        let shape = calls
            .iter()
            .any(|(p, _)| *p == c3c_providers::contracts::carry_shape::SIG.name);
        let ok = calls.iter().any(|(p, args)| {
            carries(p)
                && args.len() == 6
                && inst.static_value(&args[0], &ga.binding) == Some(Value::Obj(0))
                && robot_support(inst, ga, &args[1]).is_some()
                && inst.static_value(&args[2], &ga.binding) == Some(Value::Obj(*o))
                && is_world_var(inst, ga, &args[3], WorldRole::Pose, 0)
                && is_world_var(inst, ga, &args[4], WorldRole::Pose, *o)
                && &args[5] == *to
                && robot_pose.is_none_or(|rp| {
                    *rp == Term::Func(
                        c3c_model::signature::Function::Compose,
                        vec![
                            args[5].clone(),
                            Term::Func(
                                c3c_model::signature::Function::Relative,
                                vec![args[4].clone(), args[3].clone()],
                            ),
                        ],
                    )
                })
        });
        return if ok {
            Ok(Move::Push { body, shape })
        } else {
            Err(unmodelled())
        };
    }
    if moved.len() > 1 {
        return Err(unmodelled());
    }
    match (robot_pose, robot_on) {
        (None, None) => Ok(Move::None),
        (Some(to), None) => {
            let ok = calls.iter().any(|(p, args)| {
                *p == "motion"
                    && args.len() == 4
                    && inst.static_value(&args[0], &ga.binding) == Some(Value::Obj(0))
                    && robot_support(inst, ga, &args[1]).is_some()
                    && is_world_var(inst, ga, &args[2], WorldRole::Pose, 0)
                    && &args[3] == to
            });
            if ok {
                Ok(Move::Walk)
            } else {
                Err(unmodelled())
            }
        }
        (Some(landing), Some(onto)) => {
            let to = inst
                .static_value(onto, &ga.binding)
                .and_then(|v| body_of(inst, v))
                .ok_or_else(unmodelled)?;
            let jump = calls.iter().find_map(|(p, args)| {
                if *p != "jump" || args.len() != 7 {
                    return None;
                }
                let from = robot_support(inst, ga, &args[1])?;
                let ok = inst.static_value(&args[0], &ga.binding) == Some(Value::Obj(0))
                    && inst
                        .static_value(&args[2], &ga.binding)
                        .and_then(|v| body_of(inst, v))
                        == Some(to)
                    && is_world_var(inst, ga, &args[3], WorldRole::Pose, 0)
                    && &args[4] == landing;
                ok.then(|| {
                    (
                        from,
                        static_real(inst, ga, &args[5]),
                        static_real(inst, ga, &args[6]),
                    )
                })
            });
            let Some((from, max_height, max_distance)) = jump else {
                return Err(unmodelled());
            };
            // The landing lies inside `to`, clear of its static bodies.
            let lands = calls.iter().any(|(p, args)| {
                (*p == "within" || *p == "clear")
                    && args.len() == 3
                    && inst.static_value(&args[0], &ga.binding) == Some(Value::Obj(0))
                    && inst
                        .static_value(&args[1], &ga.binding)
                        .and_then(|v| body_of(inst, v))
                        == Some(to)
                    && &args[2] == landing
            });
            if !lands {
                return Err(format!(
                    "`{}` lands the robot without a `within` or `clear` contract on the landing",
                    ga.label
                ));
            }
            let clearance = calls.iter().find_map(|(p, args)| {
                let ok = *p == "flight"
                    && args.len() == 6
                    && inst.static_value(&args[0], &ga.binding) == Some(Value::Obj(0))
                    && inst
                        .static_value(&args[1], &ga.binding)
                        .and_then(|v| body_of(inst, v))
                        == Some(from)
                    && inst
                        .static_value(&args[2], &ga.binding)
                        .and_then(|v| body_of(inst, v))
                        == Some(to)
                    && is_world_var(inst, ga, &args[3], WorldRole::Pose, 0)
                    && &args[4] == landing;
                if ok {
                    static_real(inst, ga, &args[5]).filter(|c| c.is_finite() && *c >= 0.0)
                } else {
                    None
                }
            });
            Ok(Move::Jump {
                from,
                to,
                max_height,
                max_distance,
                clearance,
            })
        }
        (None, Some(_)) => Err(unmodelled()),
    }
}

/// Whether movable body `body` moves only while the robot holds it and the robot takes hold of
/// it only in touch: every grounded action that writes `body`'s pose requires, discretely, that
/// the robot holds it; every grounded action that makes the robot hold it requires a `touching`
/// contract between the robot's pose after the action and `body`; and the robot does not hold it
/// at the start. Then `body` stands where it starts until the robot first touches it there.
pub fn moves_only_when_touched(inst: &Instance, body: usize) -> bool {
    let w = &inst.problem.world;
    let obj = w.object_of_body(body);
    let Some(hv) = inst.holding_var else {
        return false;
    };
    if inst.init.0.get(hv) == Some(&Value::Obj(obj)) {
        return false;
    }
    for ga in &inst.actions {
        let a = &inst.domain.actions[ga.action];
        let mut robot_pose = None;
        let mut takes = false;
        let mut moves = false;
        for e in &a.effects {
            let Some(r) = inst.domain.variables[e.var].world else {
                continue;
            };
            let Some(o) = e
                .args
                .first()
                .and_then(|t| inst.static_value(t, &ga.binding))
                .and_then(|v| v.as_obj())
            else {
                return false;
            };
            match (r, o) {
                (WorldRole::Pose, 0) => robot_pose = Some(&e.value),
                (WorldRole::Pose, o) if o == obj => moves = true,
                (WorldRole::Holding, 0) => match inst.static_value(&e.value, &ga.binding) {
                    Some(v) => takes |= v == Value::Obj(obj),
                    // A value known only while planning might be `body`.
                    None => return false,
                },
                _ => {}
            }
        }
        if moves
            && !ga
                .pre
                .iter()
                .any(|(g, v)| *g == hv && *v == Value::Obj(obj))
        {
            return false;
        }
        if takes {
            let touches = calls(inst, ga).iter().any(|(p, args)| {
                *p == "touching"
                    && args.len() == 3
                    && inst.static_value(&args[0], &ga.binding) == Some(Value::Obj(0))
                    && inst.static_value(&args[1], &ga.binding) == Some(Value::Obj(obj))
                    && match robot_pose {
                        Some(to) => &args[2] == to,
                        None => is_world_var(inst, ga, &args[2], WorldRole::Pose, 0),
                    }
            });
            if !touches {
                return false;
            }
        }
    }
    true
}
