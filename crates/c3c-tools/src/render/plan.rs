//! Reading a `c3c-plan/1` document (the typed `formats::plan::Plan`) and checking it against
//! the instance: the plan as the configurations before and after each step.

use super::*;
use c3c_formats::plan::{Plan, State as PlanState, Status};
use c3c_task::context::ContractContext;
use c3c_task::provider::{Monitor, Route};

/// Parses the text of a `c3c-plan/1` document named `name` (checked against the instance by
/// [`render_svg`]; the binary reads the file).
pub fn read_plan(name: &str, text: &str) -> Result<Plan, String> {
    serde_json::from_str(text).map_err(|e| match e.classify() {
        serde_json::error::Category::Syntax | serde_json::error::Category::Eof => {
            format!("`{name}` is not JSON: {e}")
        }
        _ => format!("`{name}` is not a valid `c3c-plan/1` document: {e}"),
    })
}

/// One step of a plan, as the configurations before and after it.
pub(super) struct Step {
    pub(super) action: String,
    pub(super) before: Config,
    pub(super) after: Config,
    /// What the step's contracts monitor while it runs (empty when its arguments do not name
    /// a grounded action, as in a plan written by hand without `args`).
    pub(super) monitors: Vec<Monitor>,
    /// The ways its contracts certify its motion in the plan's mode
    /// (`c3c_task::monitors::step_routes`; empty as for `monitors`, or when none holds).
    pub(super) routes: Vec<Route>,
}

/// A plan read and checked against the instance.
pub(super) struct PlanView {
    pub(super) steps: Vec<Step>,
    pub(super) mode: Option<Mode>,
    pub(super) status: String,
    pub(super) validated: bool,
    pub(super) cost: Option<f64>,
}

pub(super) fn pose_of(xs: &[f64; 3], at: &str) -> Result<Pose, String> {
    if xs.iter().any(|x| !x.is_finite()) {
        return Err(format!("plan: `{at}` is not a finite pose [x, y, theta]"));
    }
    if xs.iter().any(|x| x.abs() > MAX_COORDINATE) {
        return Err(format!(
            "plan: `{at}` is out of range (coordinates and angles up to {MAX_COORDINATE:e})"
        ));
    }
    Ok(Pose::new(xs[0], xs[1], xs[2]))
}

/// The body named `name`, or an error naming the problem.
pub(super) fn body_named(inst: &Instance, name: &str, at: &str) -> Result<usize, String> {
    inst.problem.world.body_index(name).ok_or_else(|| {
        format!(
            "plan: `{at}` names body `{name}`, which problem `{}` does not have",
            inst.problem.name
        )
    })
}

/// A `state` object of the plan, as a configuration (bodies it does not list keep their
/// poses in `base`).
pub(super) fn state_config(
    inst: &Instance,
    v: &PlanState,
    base: &Config,
    at: &str,
) -> Result<Config, String> {
    let w = &inst.problem.world;
    let mut cfg = base.clone();
    cfg.robot = pose_of(&v.robot.pose, &format!("{at}.robot.pose"))?;
    let on_at = format!("{at}.robot.on");
    cfg.robot_on = body_named(inst, &v.robot.on, &on_at)?;
    let hold_at = format!("{at}.robot.holding");
    cfg.holding = match &v.robot.holding {
        None => None,
        Some(h) => Some(body_named(inst, h, &hold_at)?),
    };
    for (name, b) in &v.bodies {
        let bat = format!("{at}.bodies.{name}");
        let i = body_named(inst, name, &bat)?;
        if w.bodies[i].role != Role::Movable {
            return Err(format!(
                "plan: `{bat}`: `{name}` is not a movable body of problem `{}`",
                inst.problem.name
            ));
        }
        cfg.poses[i] = pose_of(&b.pose, &format!("{bat}.pose"))?;
        let on_at = format!("{bat}.on");
        cfg.on[i] = match &b.on {
            None => None,
            Some(s) => Some(body_named(inst, s, &on_at)?),
        };
    }
    Ok(cfg)
}

pub(super) fn pose_close(a: &Pose, b: &Pose) -> bool {
    let da = c3c_geometry::normalize_angle(a.theta - b.theta).abs();
    a.distance_xy(b) <= 1e-4 && da <= 1e-4
}

pub(super) fn read_plan_view(inst: &Instance, plan: &Plan) -> Result<PlanView, String> {
    let name = &inst.problem.name;
    if plan.problem != *name {
        return Err(format!(
            "the plan is for problem `{}`, not `{name}`: plan this problem with `c3c plan DOMAIN PROBLEM --format json -o PLAN.json`",
            plan.problem
        ));
    }
    if plan.domain != inst.domain.name {
        return Err(format!(
            "the plan is for domain `{}`, not `{}`",
            plan.domain, inst.domain.name
        ));
    }
    let init = inst.config(&inst.init);
    let c = state_config(inst, &plan.initial, &init, "initial")?;
    let w = &inst.problem.world;
    let moved = (0..w.bodies.len()).find(|b| !pose_close(&c.poses[*b], &init.poses[*b]));
    if !pose_close(&c.robot, &init.robot) || c.robot_on != init.robot_on {
        return Err(format!(
            "the plan's initial state does not match problem `{name}`: the robot starts at ({:.3}, {:.3}) on `{}` in the plan, at ({:.3}, {:.3}) on `{}` in the problem",
            c.robot.x, c.robot.y, w.bodies[c.robot_on].name,
            init.robot.x, init.robot.y, w.bodies[init.robot_on].name
        ));
    }
    if let Some(b) = moved {
        return Err(format!(
            "the plan's initial state does not match problem `{name}`: body `{}` starts at ({:.3}, {:.3}) in the plan, at ({:.3}, {:.3}) in the problem",
            w.bodies[b].name, c.poses[b].x, c.poses[b].y, init.poses[b].x, init.poses[b].y
        ));
    }
    // An unsolved plan has no steps: its explanation's best partial plan is drawn instead.
    let best = plan
        .explanation
        .as_ref()
        .and_then(|e| e.best.as_ref())
        .filter(|_| plan.steps.is_empty() && plan.status == Status::Unsolved);
    let (plan_steps, prefix) = match best {
        Some(b) => (&b.steps, "explanation.best.steps"),
        None => (&plan.steps, "steps"),
    };
    let mode = match plan.contracts {
        c3c_formats::plan::Contracts::Global => Mode::Global,
        c3c_formats::plan::Contracts::Local => Mode::Local,
    };
    let cx = ContractContext::new(w, mode);
    let mut steps = vec![];
    let mut before = init;
    for (k, st) in plan_steps.iter().enumerate() {
        let at = format!("{prefix}[{k}]");
        if !inst.domain.actions.iter().any(|a| a.name == st.action) {
            return Err(format!(
                "plan: `{at}` is action `{}`, which domain `{}` does not have",
                st.action, inst.domain.name
            ));
        }
        let after = state_config(inst, &st.state, &before, &format!("{at}.state"))?;
        let ground = c3c_search::validate::read::step_of(inst, k, st).ok();
        let monitors = ground
            .as_ref()
            .map(|g| c3c_task::monitors::step_monitors(inst, g.action, &g.params, &before))
            .unwrap_or_default();
        let routes = ground
            .as_ref()
            .map(|g| c3c_task::monitors::step_routes(inst, &cx, g.action, &g.params, &before))
            .unwrap_or_default();
        steps.push(Step {
            action: st.action.clone(),
            before: before.clone(),
            after: after.clone(),
            monitors,
            routes,
        });
        before = after;
    }
    Ok(PlanView {
        steps,
        mode: Some(mode),
        status: match (plan.status, best) {
            (Status::Solved, _) => "solved".to_string(),
            (Status::Unsolved, Some(b)) => {
                format!("unsolved: the best partial plan, h = {}", b.h)
            }
            (Status::Unsolved, None) => "unsolved".to_string(),
            (Status::Infeasible, _) => "infeasible".to_string(),
        },
        validated: plan.validated,
        cost: Some(best.map_or(plan.stats.plan_cost, |b| b.cost)),
    })
}
