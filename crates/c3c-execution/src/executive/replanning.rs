//! The replanning loop: plan, execute the plan step by step, and when a step stops for a
//! replan, write the world as it is now (everything sensed included) as a new problem, compile
//! it and plan again.

use super::{
    Exec, PlanRecord, ReplanCause, ReplanCauses, Run, RunEnd, RunOptions, RunOutcome, Stop, Watch,
};
use crate::deliberation;
use crate::replan::{self, Source};
use crate::unknown::Cylinder;
use crate::Backend;
use c3c_model::world::Role;
use c3c_syntax::ast::Problem as AstProblem;
use c3c_task::config_ext::{state_of, step_text};
use c3c_task::monitors::step_monitors;
use c3c_task::{Config, Instance};

/// The actual configuration in `inst`'s terms, from the backend.
fn actual_config<B: Backend>(inst: &Instance, b: &B, planned: &Config) -> Config {
    let s = b.state();
    let w = &inst.problem.world;
    let mut cfg = planned.clone();
    cfg.robot = s.pose;
    cfg.robot_on = s.support;
    cfg.holding = s.holding;
    for (i, body) in w.bodies.iter().enumerate() {
        if body.role == Role::Movable && i < cfg.poses.len() {
            cfg.poses[i] = b.body_pose(i);
        }
    }
    cfg
}

/// Whether the original problem's goal holds in the backend's actual state.
fn goal_reached<B: Backend>(original: &Instance, b: &B, opts: &RunOptions) -> bool {
    let cfg = actual_config(original, b, &original.config(&original.init));
    let state = state_of(original, &original.init, &cfg);
    deliberation::goal_holds(original, &state, opts.mode)
}

/// Plans `src` and executes the plan on `backend`, replanning when contracts break.
/// `original` is the compiled original problem (its goal decides success).
pub fn execute<B: Backend>(
    src: &Source,
    original: &Instance,
    original_ast: &AstProblem,
    backend: &mut B,
    unknown_count: usize,
    opts: &RunOptions,
) -> Run {
    let mut ex = Exec {
        b: backend,
        opts,
        events: vec![],
        sensed: vec![],
        in_world: 0,
        fresh: false,
        steps: 0,
        ctl_time: 0.0,
        ctl_max: 0.0,
        contract_breaks: 0,
        filtered: 0,
        fallbacks: 0,
        since_sense: 0,
        watch: Watch::default(),
        push_errors: vec![],
    };
    let mut plans: Vec<PlanRecord> = vec![];
    let mut replans = 0;
    let mut causes = ReplanCauses::default();
    let mut cause: Option<ReplanCause> = None;
    let mut failure: Option<String> = None;
    // Why the run ended, when it ended early (typed; the goal test decides the rest).
    let mut end: Option<RunEnd> = None;
    let mut steps_executed = 0;
    let mut planning_time = 0.0;

    // The current problem: (instance, AST, text). The first is the original.
    let mut owned: Option<(Instance, AstProblem, String)> = None;
    let mut reason = "initial plan".to_string();
    // A replan's time limit counts from before its problem is compiled.
    let mut clock: Option<std::time::Instant> = opts.plan_clock;
    ex.perceive(true);
    'plans: loop {
        let (inst, _ast, _text): (&Instance, &AstProblem, &str) = match &owned {
            Some((i, a, t)) => (i, a, t.as_str()),
            None => (original, original_ast, src.problem_text.as_str()),
        };
        // Replan k > 0 uses planner seed `seed + k` (so a replan after a stall does not draw
        // the same samples again; still deterministic).
        let planned = deliberation::plan(
            inst,
            &deliberation::PlanRequest {
                mode: opts.mode,
                seed: opts.seed.wrapping_add(replans as u64),
                timeout: if replans == 0 {
                    opts.plan_timeout
                } else {
                    opts.replan_timeout.min(opts.plan_timeout)
                },
                max_samples: opts.plan_max_samples,
                clock,
            },
        );
        let (outcome, json) = (planned.outcome, planned.document);
        planning_time += outcome.stats.planning_time_s;
        plans.push(PlanRecord {
            time: ex.b.state().time,
            reason: reason.clone(),
            cause,
            planning_time_s: outcome.stats.planning_time_s,
            node_expansions: outcome.stats.node_expansions,
            steps: outcome.steps.len(),
            plan: json,
            problem: owned.as_ref().map(|(_, _, t)| t.clone()),
        });
        if outcome.status != deliberation::Status::Solved {
            let why = outcome.reason.clone().unwrap_or_else(|| "no plan".into());
            ex.event("plan-failed", why.clone());
            failure = Some(format!(
                "the deliberative layer found no plan ({reason}): {why}"
            ));
            let infeasible = outcome.status == deliberation::Status::Infeasible;
            end = Some(match (replans, infeasible) {
                (0, true) => RunEnd::PlanInfeasible { reason: why },
                (0, false) => RunEnd::PlanUnsolved { reason: why },
                (replan, true) => RunEnd::ReplanInfeasible {
                    replan,
                    reason: why,
                },
                (replan, false) => RunEnd::ReplanUnsolved {
                    replan,
                    reason: why,
                },
            });
            break;
        }
        ex.event(
            "plan",
            format!(
                "{} steps, {} expansions ({reason})",
                outcome.steps.len(),
                outcome.stats.node_expansions,
            ),
        );
        let mut configs = vec![inst.config(&inst.init)];
        configs.extend(outcome.steps.iter().map(|s| inst.config(&s.state)));
        let mut states = vec![inst.init.clone()];
        states.extend(outcome.steps.iter().map(|s| s.state.clone()));
        let monitors: Vec<_> = outcome
            .steps
            .iter()
            .enumerate()
            .map(|(k, st)| step_monitors(inst, st.action, &st.params, &configs[k]))
            .collect();
        let n = outcome.steps.len();
        // Steps 0..n, then (k = n) the goal test on the actual state.
        for k in 0..=n {
            let result = if k < n {
                let ga = &inst.actions[outcome.steps[k].action];
                let label = inst.domain.actions[ga.action].name.clone();
                ex.event(
                    "step",
                    format!(
                        "{} {}",
                        k + 1,
                        step_text(inst, &label, &outcome.steps[k].params)
                    ),
                );
                let watch = Watch {
                    running: monitors[k].clone(),
                    later: monitors[k + 1..].iter().flatten().cloned().collect(),
                    ..Watch::default()
                };
                ex.run_step(inst, &configs[k], &configs[k + 1], watch)
                    .and_then(|()| {
                        steps_executed += 1;
                        ex.check_effect(inst, &configs[k], &configs[k + 1])
                    })
            } else if goal_reached(original, &*ex.b, opts) {
                Ok(())
            } else {
                let msg = "effect not reached: the plan was executed but the goal does not hold in the actual state".to_string();
                ex.event("effect-not-reached", msg.clone());
                Err(Stop::Replan(ReplanCause::EffectNotReached, msg))
            };
            // The configuration the steps so far should have reached, and its state.
            let done = (k + 1).min(n);
            match result {
                Ok(()) => {}
                Err(Stop::Fail(e)) => {
                    ex.event("failed", e.clone());
                    end = Some(RunEnd::Failed { reason: e.clone() });
                    failure = Some(e);
                    break 'plans;
                }
                Err(Stop::Replan(why_cause, why)) => {
                    if replans >= opts.max_replans {
                        failure = Some(format!(
                            "{why}; the replanning budget ({}) is spent",
                            opts.max_replans
                        ));
                        ex.event("failed", failure.clone().unwrap_or_default());
                        end = Some(RunEnd::ReplansSpent {
                            reason: failure.clone().unwrap_or_default(),
                        });
                        break 'plans;
                    }
                    replans += 1;
                    causes.count(why_cause);
                    ex.event("replan", format!("{}: {why}", why_cause.name()));
                    // The new problem: the world as it is now, with everything sensed. A step
                    // that ran to its end (an effect not reached) is replanned from its own
                    // planned state brought up to date; one stopped early, from the state before.
                    let base = if why_cause == ReplanCause::EffectNotReached {
                        done
                    } else {
                        k.min(n)
                    };
                    let (text, ast) = match &owned {
                        Some((_, a, t)) => (t.clone(), a.clone()),
                        None => (src.problem_text.clone(), original_ast.clone()),
                    };
                    let cfg = actual_config(inst, &*ex.b, &configs[base]);
                    let state = state_of(inst, &states[base], &cfg);
                    let new: Vec<Cylinder> = ex.sensed[ex.in_world..]
                        .iter()
                        .map(|(_, c)| c.clone())
                        .collect();
                    let current = replan::Current {
                        text: &text,
                        ast: &ast,
                        inst,
                    };
                    let new_text =
                        replan::problem_text(&current, &state, &cfg, &new, opts.grow, replans);
                    let new_src = Source {
                        domain_name: src.domain_name.clone(),
                        domain_text: src.domain_text.clone(),
                        problem_name: format!("{} (replan {replans})", src.problem_name),
                        problem_text: new_text.clone(),
                    };
                    let compiling = std::time::Instant::now();
                    let budget = opts.replan_timeout.min(opts.plan_timeout);
                    let within = c3c_task::Deadline::after(compiling, budget);
                    match replan::compile_within(&new_src, within) {
                        Ok((i, a)) => {
                            clock = Some(compiling);
                            ex.in_world = ex.sensed.len();
                            owned = Some((i, a, new_text));
                            reason = why;
                            cause = Some(why_cause);
                            continue 'plans;
                        }
                        Err(e) => {
                            let msg = format!("the replanning problem does not compile: {e}");
                            ex.event("failed", msg.clone());
                            end = Some(RunEnd::Failed {
                                reason: msg.clone(),
                            });
                            failure = Some(msg);
                            break 'plans;
                        }
                    }
                }
            }
        }
        break;
    }
    let reached = failure.is_none() && goal_reached(original, &*ex.b, opts);
    if failure.is_none() && !reached {
        failure =
            Some("the plan was executed but the goal does not hold in the actual state".into());
    }
    let end = end.unwrap_or_else(|| match &failure {
        None => RunEnd::GoalReached,
        Some(f) => RunEnd::Failed { reason: f.clone() },
    });
    let s = ex.b.state();
    let outcome = RunOutcome {
        reached_goal: reached,
        replans,
        replan_causes: causes,
        contract_breaks: ex.contract_breaks,
        sim_time_s: s.time,
        steps_executed,
        planning_time_s: planning_time,
        unknown_obstacles: unknown_count,
        sensed_obstacles: ex.sensed.len(),
        control_steps: ex.steps,
        control_step_mean_us: if ex.steps > 0 {
            ex.ctl_time / ex.steps as f64 * 1e6
        } else {
            0.0
        },
        control_step_max_us: ex.ctl_max * 1e6,
        safety_stops: ex.filtered,
        route_fallbacks: ex.fallbacks,
        push_errors: ex.push_errors,
        failure,
        end: Some(end),
        ..RunOutcome::default()
    };
    Run {
        plans,
        events: ex.events,
        sensed: ex.sensed.into_iter().map(|(_, c)| c).collect(),
        outcome,
    }
}

#[cfg(test)]
mod tests {
    use super::super::{EffectTolerance, ReplanCause, RunOptions};
    use crate::replan::Source;
    use crate::sensor::RangeSensor;
    use crate::session;
    use c3c_providers::contracts::Mode;
    use c3c_task::monitors::step_monitors;
    use c3c_task::provider::Monitor;
    use c3c_task::Value;

    fn toy() -> session::Prepared {
        let src = Source {
            domain_name: "domains/minitaur.c3".into(),
            domain_text: include_str!("../../../../domains/minitaur.c3").into(),
            problem_name: "problems/toy.c3".into(),
            problem_text: include_str!("../../../../problems/toy.c3").into(),
        };
        match session::prepare(src) {
            Ok(p) => p,
            Err(e) => panic!("the toy problem compiles: {e}"),
        }
    }

    fn opts(mode: Mode) -> RunOptions {
        RunOptions {
            mode,
            plan_max_samples: Some(100_000),
            ..RunOptions::default()
        }
    }

    /// `move` requires `reachable`: its monitor is the robot's disk on the ground from where
    /// the robot stands to the step's target; `push` requires `carry`: the pair's disk, the
    /// pushed cart not an obstacle.
    #[test]
    fn step_monitors_are_the_contracts_monitors() {
        let p = toy();
        let inst = &p.inst;
        let w = &inst.problem.world;
        let cfg = inst.config(&inst.init);
        let ground = w.body_index("ground").expect("ground");
        let cart = w.body_index("cart").expect("cart");
        let find = |name: &str| {
            inst.actions
                .iter()
                .position(|g| {
                    inst.domain.actions[g.action].name == name
                        && g.binding.contains(&Value::Obj(w.object_of_body(ground)))
                })
                .expect("a grounding on the ground")
        };
        let mv = find("move");
        let mut params = inst.actions[mv].binding.clone();
        let to = c3c_geometry::Pose::new(2.0, 4.0, 0.0);
        *params.last_mut().expect("?p") = Value::Pose(to);
        let m = step_monitors(inst, mv, &params, &cfg);
        assert_eq!(
            m,
            vec![Monitor::Disk {
                support: ground,
                radius: w.robot.radius,
                from: cfg.robot.xy(),
                to: to.xy(),
                except: vec![],
            }]
        );
        let push = inst
            .actions
            .iter()
            .position(|g| {
                inst.domain.actions[g.action].name == "push"
                    && g.binding.contains(&Value::Obj(w.object_of_body(cart)))
                    && g.binding.contains(&Value::Obj(w.object_of_body(ground)))
            })
            .expect("push the cart on the ground");
        let mut params = inst.actions[push].binding.clone();
        *params.last_mut().expect("?q") = Value::Pose(c3c_geometry::Pose::new(6.0, 3.5, 0.0));
        let m = step_monitors(inst, push, &params, &cfg);
        assert_eq!(m.len(), 1, "{m:?}");
        let Monitor::Disk {
            support,
            radius,
            except,
            ..
        } = &m[0];
        assert_eq!((*support, except.as_slice()), (ground, &[cart][..]));
        assert!(*radius > w.robot.radius);
        // A step whose arguments do not evaluate (the target unset) has no monitor.
        let mut unset = inst.actions[mv].binding.clone();
        *unset.last_mut().expect("?p") = Value::Unset;
        assert!(step_monitors(inst, mv, &unset, &cfg).is_empty());
        assert!(step_monitors(inst, usize::MAX, &params, &cfg).is_empty());
    }

    /// The toy plan pushes the cart: at the end of the push the cart is within the declared
    /// tolerances of its planned pose (the Push-Walk turn), and no replan is needed.
    #[test]
    fn the_pushed_cart_ends_at_its_planned_pose() {
        let p = toy();
        for mode in Mode::ALL {
            let o = opts(mode);
            let s = session::run(&p, vec![], RangeSensor::default(), &o);
            let out = &s.run.outcome;
            assert!(out.reached_goal, "{mode:?}: {:?}", out.failure);
            assert_eq!(out.replans, 0, "{mode:?}: {:?}", s.run.events);
            assert!(!out.push_errors.is_empty());
            for e in &out.push_errors {
                assert!(
                    e.position_m <= o.effect.body_position
                        && e.heading_deg <= o.effect.body_heading.to_degrees(),
                    "{mode:?}: {e:?}"
                );
            }
            assert!(s.run.events.iter().any(|e| e.kind == "effect"));
        }
    }

    /// Every step ends at its planned heading: a walk with its final turn in place, within
    /// 0.1 degree (the `effect` events give the robot's heading error first); with a heading
    /// tolerance nothing can meet, the first step is an `effect-not-reached` replan.
    #[test]
    fn every_step_ends_at_its_planned_heading() {
        let p = toy();
        for mode in Mode::ALL {
            let s = session::run(&p, vec![], RangeSensor::default(), &opts(mode));
            assert!(
                s.run.outcome.reached_goal,
                "{mode:?}: {:?}",
                s.run.outcome.failure
            );
            assert_eq!(s.run.outcome.replans, 0, "{mode:?}");
            let effects: Vec<&str> = s
                .run
                .events
                .iter()
                .filter(|e| e.kind == "effect")
                .map(|e| e.detail.as_str())
                .collect();
            assert_eq!(effects.len(), s.run.plans[0].steps, "{mode:?}");
            for e in effects {
                let deg = e
                    .split(" m and ")
                    .nth(1)
                    .and_then(|r| r.split(" deg from plan").next())
                    .and_then(|d| d.parse::<f64>().ok())
                    .unwrap_or(f64::NAN);
                assert!(deg <= 0.1, "{mode:?}: {e}");
            }
        }
        let o = RunOptions {
            max_replans: 1,
            effect: EffectTolerance {
                robot_heading: -1.0,
                ..EffectTolerance::default()
            },
            ..opts(Mode::Global)
        };
        let s = session::run(&p, vec![], RangeSensor::default(), &o);
        let out = &s.run.outcome;
        assert_eq!(out.replan_causes.effect_not_reached, 1);
        let f = out.failure.as_deref().unwrap_or("");
        assert!(f.contains("the robot's heading is"), "{f}");
    }

    /// With tolerances nothing can meet, the first step's effect is missed: the executive
    /// replans from the actual state with cause `effect-not-reached` (it never stops silently),
    /// until the replanning budget is spent.
    #[test]
    fn an_effect_beyond_tolerance_is_a_replan_with_its_cause() {
        let p = toy();
        let o = RunOptions {
            max_replans: 2,
            effect: EffectTolerance {
                robot_position: -1.0,
                ..EffectTolerance::default()
            },
            ..opts(Mode::Global)
        };
        let s = session::run(&p, vec![], RangeSensor::default(), &o);
        let out = &s.run.outcome;
        assert_eq!(out.replans, 2);
        assert_eq!(out.replan_causes.effect_not_reached, 2);
        assert_eq!(out.replan_causes.total(), out.replans);
        assert_eq!(s.run.plans[0].cause, None);
        assert_eq!(s.run.plans[1].cause, Some(ReplanCause::EffectNotReached));
        let f = out.failure.as_deref().unwrap_or("");
        assert!(
            f.starts_with("effect not reached: the robot is") && f.contains("budget (2) is spent"),
            "{f}"
        );
    }
}
