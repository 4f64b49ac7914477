//! Plan validation (VAL-style), one code for `c3c validate` and for the planner's own
//! re-validation before it prints a plan: the plan is replayed from the initial state; every
//! step's whole requirement (certified and lazily checked conditions included) is checked again
//! on the state before the step, every effect is recomputed, and the world invariants are
//! checked on every state; at the end, the goal. The replay stops at the first step that fails
//! and reports every condition that failed there, with its span in the domain, the values
//! involved and advice on how to repair the plan.
//!
//! [`read`] turns a plan document (`c3c-plan/1` JSON, or the text `c3c plan` prints) into
//! [`PlanStep`]s; [`report`] renders failures as diagnostics.

pub mod read;
pub mod report;

use crate::planning::Step;
use c3c_model::{Cond, Term};
use c3c_syntax::Span;
use c3c_task::{ContractContext, Deadline, Instance, Mode, State, Value};

/// One step of a plan to replay: a grounded action and all its parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanStep {
    /// Index into `Instance::actions`.
    pub action: usize,
    /// One value per action parameter (objects and sampled values).
    pub params: Vec<Value>,
}

/// What kind of check failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FailureKind {
    /// A condition of the step's `:requirement` does not hold on the state before it.
    Requirement,
    /// An effect has no value (a term it reads is unset).
    Effect,
    /// The state the plan records after the step is not the state the effects give.
    RecordedState,
    /// A world invariant (robot and bodies inside their supports, no overlaps) is broken.
    World,
    /// A goal condition does not hold after the last step.
    Goal,
}

/// One failed check of a replay.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    /// The step (0-based) it belongs to; `None` for the initial state and the goal.
    pub step: Option<usize>,
    /// The step's action name (`None` for the initial state and the goal).
    pub action: Option<String>,
    pub kind: FailureKind,
    /// What failed, e.g. "requirement `(motion minitaur ...)` does not hold".
    pub message: String,
    /// Where, in the domain (a requirement, an effect, the action) or the problem (a goal).
    pub span: Option<Span>,
    /// The values involved, as (name, value) pairs.
    pub values: Vec<(String, String)>,
    /// How the plan could be repaired.
    pub advice: Vec<String>,
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match (self.step, &self.action) {
            (Some(i), Some(a)) => write!(f, "step {} `{a}`: {}", i + 1, self.message),
            _ => write!(f, "{}", self.message),
        }
    }
}

/// The outcome of a replay: the failures of the first failing step (or of the initial state,
/// or of the goal); empty if the plan is valid.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Replay {
    pub failures: Vec<Failure>,
    /// Steps replayed without a failure.
    pub steps_ok: usize,
}

impl Replay {
    pub fn is_valid(&self) -> bool {
        self.failures.is_empty()
    }
}

/// Problems found by replaying the planner's `steps` from the initial state; empty if the
/// plan is valid. This is [`replay`], with the states the planner recorded compared to the
/// states the effects give.
pub fn validate_plan(inst: &Instance, mode: Mode, steps: &[Step]) -> Vec<String> {
    validate_plan_in(
        &ContractContext::new(&inst.problem.world, mode),
        inst,
        mode,
        steps,
    )
}

/// [`validate_plan`] in a context of the validator's own (see [`replay_in`]).
pub fn validate_plan_in(
    cx: &ContractContext,
    inst: &Instance,
    mode: Mode,
    steps: &[Step],
) -> Vec<String> {
    validate_plan_within(cx, inst, mode, steps, Deadline::none()).unwrap_or_default()
}

/// [`validate_plan_in`] within the run's deadline, checked before every step: `None` when it
/// passed before the replay ended (the plan is then neither valid nor invalid).
pub fn validate_plan_within(
    cx: &ContractContext,
    inst: &Instance,
    mode: Mode,
    steps: &[Step],
    deadline: Deadline,
) -> Option<Vec<String>> {
    let plan: Vec<PlanStep> = steps
        .iter()
        .map(|s| PlanStep {
            action: s.action,
            params: s.params.clone(),
        })
        .collect();
    let recorded = |i: usize, s: &State| -> Option<String> {
        (steps.get(i).map(|st| &st.state) != Some(s))
            .then(|| "the recorded state differs from the effects".to_string())
    };
    let replay = replay_core(cx, inst, mode, &plan, &recorded, deadline)?;
    Some(replay.failures.iter().map(ToString::to_string).collect())
}

/// Replays `plan` from the initial state in contract mode `mode`. `recorded(i, s)` compares
/// the state the plan records after step `i` (if it records one) with `s`, the state the
/// effects give, and says how they differ. The validator shares the semantics of conditions
/// and effects with the planner ([`c3c_task::eval`]) but none of its state: it decides every
/// contract afresh.
pub fn replay(
    inst: &Instance,
    mode: Mode,
    plan: &[PlanStep],
    recorded: &dyn Fn(usize, &State) -> Option<String>,
) -> Replay {
    let cx = ContractContext::new(&inst.problem.world, mode);
    replay_in(&cx, inst, mode, plan, recorded)
}

/// [`replay`] in a context of the validator's own: an embedder that keeps a world warm
/// (`crate::query`) keeps the validator's geometric caches across queries, apart from the
/// planner's.
pub fn replay_in(
    cx: &ContractContext,
    inst: &Instance,
    mode: Mode,
    plan: &[PlanStep],
    recorded: &dyn Fn(usize, &State) -> Option<String>,
) -> Replay {
    replay_core(cx, inst, mode, plan, recorded, Deadline::none()).unwrap_or_default()
}

/// The replay, giving up (`None`) when `deadline` passes before a step or the goal.
fn replay_core(
    cx: &ContractContext,
    inst: &Instance,
    mode: Mode,
    plan: &[PlanStep],
    recorded: &dyn Fn(usize, &State) -> Option<String>,
    deadline: Deadline,
) -> Option<Replay> {
    let mut s: State = inst.init.clone();
    let initial = world_failures(inst, &s, None, None);
    if !initial.is_empty() {
        return Some(Replay {
            failures: initial,
            steps_ok: 0,
        });
    }
    for (i, step) in plan.iter().enumerate() {
        if deadline.passed() {
            return None;
        }
        let failures = step_failures(inst, cx, mode, i, step, &s, recorded);
        match failures {
            Ok(next) => s = next,
            Err(failures) => {
                return Some(Replay {
                    failures,
                    steps_ok: i,
                })
            }
        }
    }
    if deadline.passed() {
        return None;
    }
    let cfg = inst.config(&s);
    let mut failures = vec![];
    for g in inst.goal() {
        if !inst.holds(cx, &g.cond, &[], &s, &cfg) {
            let text = cond_text(inst, None, &g.cond, &[]);
            let mut values = term_values(inst, &g.cond, &[], &s);
            values.dedup();
            failures.push(Failure {
                step: None,
                action: None,
                kind: FailureKind::Goal,
                message: format!("the goal `{text}` does not hold at the end"),
                span: Some(g.span),
                values,
                advice: goal_advice(inst, &g.cond, mode, &s),
            });
        }
    }
    Some(Replay {
        failures,
        steps_ok: plan.len(),
    })
}

/// Checks step `i` on state `s`: its requirement, its effects, the recorded state and the
/// world after it. The state after the step, or the failures.
fn step_failures(
    inst: &Instance,
    cx: &ContractContext,
    mode: Mode,
    i: usize,
    step: &PlanStep,
    s: &State,
    recorded: &dyn Fn(usize, &State) -> Option<String>,
) -> Result<State, Vec<Failure>> {
    let Some(ga) = inst.actions.get(step.action) else {
        return Err(vec![Failure {
            step: Some(i),
            action: None,
            kind: FailureKind::Requirement,
            message: format!("step {}: unknown action", i + 1),
            span: None,
            values: vec![],
            advice: vec![],
        }]);
    };
    let a = &inst.domain.actions[ga.action];
    let values = param_values(inst, ga.action, &step.params);
    let failure = |kind, message: String, span, values: Vec<(String, String)>, advice| Failure {
        step: Some(i),
        action: Some(a.name.clone()),
        kind,
        message,
        span: Some(span),
        values,
        advice,
    };
    let cfg = inst.config(s);
    let mut failures = vec![];
    for c in &a.requirement {
        if !inst.holds(cx, &c.cond, &step.params, s, &cfg) {
            let mut vals = values.clone();
            for v in term_values(inst, &c.cond, &step.params, s) {
                if !vals.contains(&v) {
                    vals.push(v);
                }
            }
            failures.push(failure(
                FailureKind::Requirement,
                format!(
                    "requirement `{}` does not hold",
                    cond_text(inst, Some(ga.action), &c.cond, &step.params)
                ),
                c.span,
                vals,
                requirement_advice(inst, cx, mode, i, &c.cond, &step.params, s),
            ));
        }
    }
    if !failures.is_empty() {
        return Err(failures);
    }
    let Some(next) = inst.apply(ga.action, &step.params, s) else {
        let bad = a
            .effects
            .iter()
            .find(|e| inst.eval(&e.value, &step.params, s).is_none())
            .map(|e| e.span)
            .unwrap_or(a.span);
        return Err(vec![failure(
            FailureKind::Effect,
            "an effect cannot be evaluated (a term it reads has no value)".into(),
            bad,
            values,
            vec![format!(
                "set the state variables this effect reads before step {}",
                i + 1
            )],
        )]);
    };
    if let Some(diff) = recorded(i, &next) {
        return Err(vec![failure(
            FailureKind::RecordedState,
            diff,
            a.span,
            values,
            vec![format!(
                "the state after step {} is what `{}`'s effects give; a plan edited by hand must change its arguments, not its recorded states (or leave the `state` out of the text form)",
                i + 1,
                a.name
            )],
        )]);
    }
    // One kind of step (walk, jump, grasp, push, release): a step that is none of them (a
    // jump while holding a body, a body moved that the robot does not hold) has no behaviour
    // to execute it, and the search never makes one.
    if let Err(conflict) = c3c_task::steps::classify_step(&cfg, &inst.config(&next)) {
        return Err(vec![failure(
            FailureKind::World,
            format!("{conflict}: no kind of step does this (walk, jump, grasp, push, release)"),
            a.span,
            values,
            vec![
                format!(
                    "split step {} into steps of one kind each (e.g. release the body before a jump), or add to `{}`'s requirement what rules this out (e.g. `(= (holding ?r) none)` for a jump)",
                    i + 1,
                    a.name
                ),
                "the step kinds are in docs/execution.md, \"From plan steps to behaviours\"".into(),
            ],
        )]);
    }
    let world = world_failures(inst, &next, Some(i), Some((a.name.as_str(), a.span)));
    if !world.is_empty() {
        return Err(world
            .into_iter()
            .map(|mut f| {
                f.values = values.clone();
                f
            })
            .collect());
    }
    Ok(next)
}

/// A condition as text: objects by name, other parameters of `action` as `?name` (their
/// values are listed beside it).
pub fn cond_text(inst: &Instance, action: Option<usize>, c: &Cond, env: &[Value]) -> String {
    let t = |x: &Term| term_text(inst, action, x, env);
    match c {
        Cond::Eq(a, b) => format!("(= {} {})", t(a), t(b)),
        Cond::Neq(a, b) => format!("(not (= {} {}))", t(a), t(b)),
        Cond::Contract(k, args) => {
            let a: Vec<String> = args.iter().map(t).collect();
            format!("({} {})", inst.domain.contracts[*k].name, a.join(" "))
        }
    }
}

fn term_text(inst: &Instance, action: Option<usize>, t: &Term, env: &[Value]) -> String {
    let sub = |args: &[Term]| -> Vec<String> {
        args.iter()
            .map(|x| term_text(inst, action, x, env))
            .collect()
    };
    match t {
        Term::Param(i) => match env.get(*i) {
            Some(Value::Obj(o)) => inst.problem.objects[*o].0.clone(),
            _ => action
                .and_then(|a| inst.domain.actions[a].params.get(*i))
                .map(|p| format!("?{}", p.name))
                .unwrap_or_else(|| "?".into()),
        },
        Term::Var(v, args) => format!(
            "({} {})",
            inst.domain.variables[*v].name,
            sub(args).join(" ")
        ),
        Term::Func(f, args) => format!("({} {})", f.name(), sub(args).join(" ")),
        other => inst.term_text(other, env),
    }
}

/// The action's parameters with their values, `?name = value`.
fn param_values(inst: &Instance, action: usize, params: &[Value]) -> Vec<(String, String)> {
    inst.domain.actions[action]
        .params
        .iter()
        .zip(params)
        .map(|(p, v)| (format!("?{}", p.name), inst.value_text(v)))
        .collect()
}

/// The state variables a condition reads, with their values in `s`.
fn term_values(inst: &Instance, c: &Cond, env: &[Value], s: &State) -> Vec<(String, String)> {
    let mut out = vec![];
    for t in c.terms() {
        collect_vars(inst, t, env, s, &mut out);
    }
    out
}

fn collect_vars(
    inst: &Instance,
    t: &Term,
    env: &[Value],
    s: &State,
    out: &mut Vec<(String, String)>,
) {
    match t {
        Term::Var(_, args) | Term::Func(_, args) => {
            for a in args {
                collect_vars(inst, a, env, s, out);
            }
            if matches!(t, Term::Var(..)) {
                let v = inst
                    .eval(t, env, s)
                    .map(|v| inst.value_text(&v))
                    .unwrap_or_else(|| "unset".into());
                let entry = (inst.term_text(t, env), v);
                if !out.contains(&entry) {
                    out.push(entry);
                }
            }
        }
        _ => {}
    }
}

/// The domain actions with an effect on state variable `var`.
fn setters(inst: &Instance, var: usize) -> Vec<String> {
    inst.domain
        .actions
        .iter()
        .filter(|a| a.effects.iter().any(|e| e.var == var))
        .map(|a| format!("`{}`", a.name))
        .collect()
}

/// VAL-style repair advice for a requirement that fails before step `i`.
fn requirement_advice(
    inst: &Instance,
    cx: &ContractContext,
    mode: Mode,
    i: usize,
    c: &Cond,
    env: &[Value],
    s: &State,
) -> Vec<String> {
    let mut out = vec![];
    match c {
        Cond::Eq(a, b) | Cond::Neq(a, b) => {
            let want = if matches!(c, Cond::Eq(..)) {
                "equal"
            } else {
                "differ"
            };
            for (t, other) in [(a, b), (b, a)] {
                if let Term::Var(v, _) = t {
                    let other_val = inst
                        .eval(other, env, s)
                        .map(|x| inst.value_text(&x))
                        .unwrap_or_else(|| "unset".into());
                    let by = setters(inst, *v);
                    out.push(format!(
                        "`{}` must {want} `{other_val}` before step {}: {}",
                        inst.term_text(t, env),
                        i + 1,
                        if by.is_empty() {
                            "no action sets it, so change the step's arguments".to_string()
                        } else {
                            format!(
                                "insert a step that sets it ({}) or change the step's arguments",
                                by.join(", ")
                            )
                        }
                    ));
                    break;
                }
            }
            if out.is_empty() {
                out.push(format!(
                    "change the arguments of step {} so that the terms {want}",
                    i + 1
                ));
            }
        }
        Cond::Contract(k, _) => {
            let contract = &inst.domain.contracts[*k];
            out.push(format!(
                "change the arguments of step {} so that it holds, or insert steps before it that make it hold (move what is in the way)",
                i + 1
            ));
            out.push(format!(
                "`{}` is contract `{}`: {}",
                contract.name, contract.sig.name, contract.sig.doc
            ));
            if contract.sig.mode_dependent {
                let other = match mode {
                    Mode::Global => Mode::Local,
                    Mode::Local => Mode::Global,
                };
                let ocx = ContractContext::new(cx.world, other);
                if inst.holds(&ocx, c, env, s, &inst.config(s)) {
                    out.push(format!(
                        "it holds with `--contracts {}`: was the plan made in that mode?",
                        other.name()
                    ));
                }
            }
        }
    }
    out
}

/// Advice for a goal that does not hold after the last step.
fn goal_advice(inst: &Instance, c: &Cond, mode: Mode, s: &State) -> Vec<String> {
    let mut out = vec!["append steps that achieve it, or check that no step is missing".into()];
    if let Cond::Contract(k, _) = c {
        let contract = &inst.domain.contracts[*k];
        out.push(format!(
            "`{}` is contract `{}`: {}",
            contract.name, contract.sig.name, contract.sig.doc
        ));
        if contract.sig.mode_dependent {
            let other = match mode {
                Mode::Global => Mode::Local,
                Mode::Local => Mode::Global,
            };
            let ocx = ContractContext::new(&inst.problem.world, other);
            if inst.holds(&ocx, c, &[], s, &inst.config(s)) {
                out.push(format!(
                    "it holds with `--contracts {}`: was the plan made in that mode?",
                    other.name()
                ));
            }
        }
    }
    out
}

/// The world invariants on `s` as failures of step `step` (`None`: the initial state).
fn world_failures(
    inst: &Instance,
    s: &State,
    step: Option<usize>,
    action: Option<(&str, Span)>,
) -> Vec<Failure> {
    world_problems(inst, s)
        .into_iter()
        .map(|p| Failure {
            step,
            action: action.map(|(a, _)| a.to_string()),
            kind: FailureKind::World,
            message: match step {
                Some(_) => p.clone(),
                None => format!("initial state: {p}"),
            },
            span: action.map(|(_, sp)| sp),
            values: vec![],
            advice: vec![match step {
                Some(i) => format!(
                    "after step {}, {p}: choose other poses for the step (its sampled arguments) or move the body in the way first",
                    i + 1
                ),
                None => "the problem's initial state breaks the world invariants; `c3c lint` on the problem says where".into(),
            }],
        })
        .collect()
}

/// The semantics of the world on one state: the robot's disk inside its support and clear of
/// the bodies on it; each movable body inside its support and clear of the others and the robot
/// (`c3c_task::steps::world_problems`, which the search enforces on every successor).
pub fn world_problems(inst: &Instance, s: &State) -> Vec<String> {
    c3c_task::steps::world_problems(&inst.problem.world, &inst.config(s))
}
