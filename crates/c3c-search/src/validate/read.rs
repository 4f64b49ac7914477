//! Reading a plan to validate: a `c3c-plan/1` document, or the text form `c3c plan` prints
//! (one `(action arg ...)` per step; objects by name, poses as `(x y theta)`, reals as
//! numbers; `;` comments). Each step is matched to its grounded action.

use super::{Failure, FailureKind, PlanStep};
use c3c_formats::plan as format;
use c3c_geometry::Pose;
use c3c_model::world::Role;
use c3c_syntax::sexp::{self, Sexp, SexpKind};
use c3c_syntax::{FileId, SourceMap};
use c3c_task::{same, Instance, Mode, State, Value};

/// A plan read for validation.
pub struct ReadPlan {
    pub steps: Vec<PlanStep>,
    /// The states the plan records after each step (JSON plans only).
    pub recorded: Vec<format::State>,
    /// The contract mode the plan says it was made in, if it says.
    pub mode: Option<Mode>,
}

/// Why a plan could not be read.
#[derive(Debug)]
pub enum ReadError {
    /// Not a plan of this domain and problem (exit code 2).
    Input(String),
    /// A well-formed step that is not a grounded action of the problem: the plan is invalid.
    Invalid(Box<Failure>),
}

impl ReadError {
    fn input(m: impl Into<String>) -> ReadError {
        ReadError::Input(m.into())
    }
}

/// Reads a plan from `text` (named `name`): JSON if it starts with `{`, else the text form.
pub fn read_plan(inst: &Instance, name: &str, text: &str) -> Result<ReadPlan, ReadError> {
    if text.trim_start().starts_with('{') {
        let doc: format::Plan = serde_json::from_str(text).map_err(|e| {
            ReadError::input(format!("`{name}` is not a `c3c-plan/1` document: {e}"))
        })?;
        from_document(inst, &doc)
    } else {
        from_text(inst, name, text)
    }
}

/// The steps of a `c3c-plan/1` document, checked to be for `inst`.
pub fn from_document(inst: &Instance, doc: &format::Plan) -> Result<ReadPlan, ReadError> {
    if doc.problem != inst.problem.name {
        return Err(ReadError::input(format!(
            "the plan is for problem `{}`, not `{}`",
            doc.problem, inst.problem.name
        )));
    }
    if doc.domain != inst.domain.name {
        return Err(ReadError::input(format!(
            "the plan is for domain `{}`, not `{}`",
            doc.domain, inst.domain.name
        )));
    }
    if let Some(diff) = state_difference(inst, &doc.initial, &inst.init) {
        return Err(ReadError::input(format!(
            "the plan's initial state is not problem `{}`'s: {diff}",
            inst.problem.name
        )));
    }
    let steps = doc
        .steps
        .iter()
        .enumerate()
        .map(|(k, st)| step_of(inst, k, st))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(ReadPlan {
        steps,
        recorded: doc.steps.iter().map(|s| s.state.clone()).collect(),
        mode: Some(match doc.contracts {
            format::Contracts::Global => Mode::Global,
            format::Contracts::Local => Mode::Local,
        }),
    })
}

/// Step `k` of a `c3c-plan/1` document as a grounded action and its parameters.
pub fn step_of(inst: &Instance, k: usize, st: &format::Step) -> Result<PlanStep, ReadError> {
    let at = format!("steps[{k}]");
    let a = action_named(inst, &st.action).ok_or_else(|| unknown_action(inst, &at, &st.action))?;
    let mut params = vec![];
    for p in &inst.domain.actions[a].params {
        let v = st.args.get(&p.name).ok_or_else(|| {
            ReadError::input(format!(
                "plan: `{at}.args` has no `{}` (action `{}`)",
                p.name, st.action
            ))
        })?;
        let v = match v {
            None => Value::None,
            Some(format::Value::Object(o)) => object(inst, o, &format!("{at}.args.{}", p.name))?,
            Some(format::Value::Pose(x)) => pose(x, &format!("{at}.args.{}", p.name))?,
            Some(format::Value::Real(r)) if r.is_finite() => Value::Real(*r),
            Some(format::Value::Real(_)) => {
                return Err(ReadError::input(format!(
                    "plan: `{at}.args.{}` is not finite",
                    p.name
                )))
            }
        };
        params.push(v);
    }
    ground(inst, k, a, params)
}

/// The steps of the text form of a plan.
pub fn from_text(inst: &Instance, name: &str, text: &str) -> Result<ReadPlan, ReadError> {
    let mut sources = SourceMap::default();
    let file: FileId = sources.add(name.to_string(), text.to_string());
    let forms = sexp::parse(file, text).map_err(|d| {
        ReadError::input(format!(
            "`{name}` is not a plan: {} at {}",
            d.message,
            d.primary
                .as_ref()
                .map(|l| sources.location(l.span))
                .unwrap_or_else(|| name.to_string())
        ))
    })?;
    let at = |s: &Sexp| sources.location(s.span);
    let mut steps = vec![];
    for (k, form) in forms.iter().enumerate() {
        let items = form.as_list().ok_or_else(|| {
            ReadError::input(format!("{}: a step is a list `(action arg ...)`", at(form)))
        })?;
        let Some((head, args)) = items.split_first() else {
            return Err(ReadError::input(format!("{}: an empty step", at(form))));
        };
        let SexpKind::Symbol(action) = &head.kind else {
            return Err(ReadError::input(format!(
                "{}: a step starts with an action name",
                at(head)
            )));
        };
        let a =
            action_named(inst, action).ok_or_else(|| unknown_action(inst, &at(head), action))?;
        let decl = &inst.domain.actions[a];
        if args.len() != decl.params.len() {
            return Err(ReadError::input(format!(
                "{}: `{action}` takes {} arguments ({}), the step gives {}",
                at(form),
                decl.params.len(),
                decl.params
                    .iter()
                    .map(|p| format!("?{}", p.name))
                    .collect::<Vec<_>>()
                    .join(" "),
                args.len()
            )));
        }
        let mut params = vec![];
        for arg in args {
            let v = match &arg.kind {
                SexpKind::Symbol(s) if &**s == "none" => Value::None,
                SexpKind::Symbol(s) => object(inst, s, &at(arg))?,
                SexpKind::Number(n) => Value::Real(*n),
                SexpKind::List(xs) => {
                    let nums: Vec<f64> = xs
                        .iter()
                        .filter_map(|x| match x.kind {
                            SexpKind::Number(n) => Some(n),
                            _ => None,
                        })
                        .collect();
                    match nums[..] {
                        [x, y, t] if xs.len() == 3 => pose(&[x, y, t], &at(arg))?,
                        _ => {
                            return Err(ReadError::input(format!(
                                "{}: a pose is `(x y theta)`",
                                at(arg)
                            )))
                        }
                    }
                }
                _ => {
                    return Err(ReadError::input(format!(
                        "{}: an argument is an object, `none`, a number or a pose `(x y theta)`",
                        at(arg)
                    )))
                }
            };
            params.push(v);
        }
        steps.push(ground(inst, k, a, params)?);
    }
    let header = text.lines().find(|l| l.trim_start().starts_with(';'));
    let mode = header.and_then(|h| {
        if h.contains("contracts global") {
            Some(Mode::Global)
        } else if h.contains("contracts local") {
            Some(Mode::Local)
        } else {
            None
        }
    });
    Ok(ReadPlan {
        steps,
        recorded: vec![],
        mode,
    })
}

fn action_named(inst: &Instance, name: &str) -> Option<usize> {
    inst.domain.actions.iter().position(|a| a.name == name)
}

fn unknown_action(inst: &Instance, at: &str, name: &str) -> ReadError {
    let names: Vec<&str> = inst
        .domain
        .actions
        .iter()
        .map(|a| a.name.as_str())
        .collect();
    ReadError::input(format!(
        "{at}: `{name}` is not an action of domain `{}` (its actions: {})",
        inst.domain.name,
        names.join(", ")
    ))
}

fn object(inst: &Instance, name: &str, at: &str) -> Result<Value, ReadError> {
    inst.problem
        .objects
        .iter()
        .position(|(n, ..)| n == name)
        .map(Value::Obj)
        .ok_or_else(|| {
            ReadError::input(format!(
                "{at}: `{name}` is not an object of problem `{}`",
                inst.problem.name
            ))
        })
}

fn pose(x: &[f64; 3], at: &str) -> Result<Value, ReadError> {
    if x.iter().any(|v| !v.is_finite() || v.abs() > 1e6) {
        return Err(ReadError::input(format!(
            "{at}: a pose's coordinates and angle are finite, up to 1e6"
        )));
    }
    Ok(Value::Pose(Pose::new(x[0], x[1], x[2])))
}

/// Step `k` as a grounded action: the grounding whose discrete parameters are `params`'.
fn ground(inst: &Instance, k: usize, a: usize, params: Vec<Value>) -> Result<PlanStep, ReadError> {
    let decl = &inst.domain.actions[a];
    for (p, v) in decl.params.iter().zip(&params) {
        let ok = if p.continuous {
            !matches!(v, Value::Obj(_))
        } else {
            matches!(v, Value::Obj(_) | Value::None)
        };
        if !ok {
            return Err(ReadError::input(format!(
                "step {}: `?{}` of `{}` is {}, not {}",
                k + 1,
                p.name,
                decl.name,
                inst.value_text(v),
                if p.continuous {
                    "a pose or a number"
                } else {
                    "an object"
                }
            )));
        }
    }
    let matches = |binding: &[Value]| {
        binding
            .iter()
            .zip(&params)
            .all(|(b, v)| *b == Value::Unset || same(b, v))
    };
    if let Some(g) = inst
        .actions
        .iter()
        .position(|g| g.action == a && matches(&g.binding))
    {
        return Ok(PlanStep { action: g, params });
    }
    let text = format!(
        "({} {})",
        decl.name,
        params
            .iter()
            .map(|v| inst.value_text(v))
            .collect::<Vec<_>>()
            .join(" ")
    );
    let why = inst.why_never(a, &params);
    Err(ReadError::Invalid(Box::new(Failure {
        step: Some(k),
        action: Some(decl.name.clone()),
        kind: FailureKind::Requirement,
        message: match &why {
            Some(r) => format!("`{text}` can never apply in this problem: {r}"),
            None => format!("`{text}` is not a grounding of `{}` in this problem (an argument has the wrong type)", decl.name),
        },
        span: Some(decl.span),
        values: decl
            .params
            .iter()
            .zip(&params)
            .map(|(p, v)| (format!("?{}", p.name), inst.value_text(v)))
            .collect(),
        advice: vec![format!(
            "change the objects of step {}: with these, a requirement of `{}` is false in every state",
            k + 1,
            decl.name
        )],
    })))
}

/// How the recorded state `doc` differs from `s` (poses within 1e-6), if it does.
pub fn state_difference(inst: &Instance, doc: &format::State, s: &State) -> Option<String> {
    let w = &inst.problem.world;
    let cfg = inst.config(s);
    let close = |a: &[f64; 3], b: &Pose| {
        (a[0] - b.x).abs() <= 1e-6
            && (a[1] - b.y).abs() <= 1e-6
            && c3c_geometry::normalize_angle(a[2] - b.theta).abs() <= 1e-6
    };
    let pose_text = |p: &[f64; 3]| format!("({:.3} {:.3} {:.3})", p[0], p[1], p[2]);
    let name = |b: usize| w.bodies[b].name.clone();
    if !close(&doc.robot.pose, &cfg.robot) || doc.robot.on != name(cfg.robot_on) {
        return Some(format!(
            "the plan records the robot at {} on `{}`, the effects put it at {} on `{}`",
            pose_text(&doc.robot.pose),
            doc.robot.on,
            inst.value_text(&Value::Pose(cfg.robot)),
            name(cfg.robot_on)
        ));
    }
    if doc.robot.holding != cfg.holding.map(name) {
        return Some(format!(
            "the plan records the robot holding `{}`, the effects give `{}`",
            doc.robot.holding.as_deref().unwrap_or("none"),
            cfg.holding.map(name).unwrap_or_else(|| "none".into())
        ));
    }
    for (b, body) in w.bodies.iter().enumerate() {
        if body.role != Role::Movable {
            continue;
        }
        let Some(d) = doc.bodies.get(&body.name) else {
            return Some(format!("the plan records no state of `{}`", body.name));
        };
        if !close(&d.pose, &cfg.poses[b]) || d.on != cfg.on[b].map(name) {
            return Some(format!(
                "the plan records `{}` at {}, the effects put it at {}",
                body.name,
                pose_text(&d.pose),
                inst.value_text(&Value::Pose(cfg.poses[b]))
            ));
        }
    }
    for (g, gv) in inst.vars.iter().enumerate() {
        if inst.domain.variables[gv.var].world.is_some() {
            continue;
        }
        let v = s.0.get(g).copied().unwrap_or(Value::Unset);
        let recorded = doc.variables.get(&gv.label);
        let same_value = match (recorded, v) {
            (None, _) => false,
            (Some(None), Value::None | Value::Unset) => true,
            (Some(Some(format::Value::Object(o))), Value::Obj(i)) => {
                inst.problem.objects[i].0 == *o
            }
            (Some(Some(format::Value::Real(r))), Value::Real(x)) => (r - x).abs() <= 1e-6,
            (Some(Some(format::Value::Pose(p))), Value::Pose(x)) => close(p, &x),
            _ => false,
        };
        if !same_value {
            return Some(format!(
                "the plan records `{}` = {}, the effects give {}",
                gv.label,
                match recorded {
                    Some(Some(format::Value::Object(o))) => o.clone(),
                    Some(Some(format::Value::Real(r))) => format!("{r:.3}"),
                    Some(Some(format::Value::Pose(p))) => pose_text(p),
                    Some(None) => "none".into(),
                    None => "nothing".into(),
                },
                inst.value_text(&v)
            ));
        }
    }
    None
}
