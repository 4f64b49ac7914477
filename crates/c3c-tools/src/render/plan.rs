//! Reading a `c3c-plan/1` document and checking it against the instance: the plan as the
//! configurations before and after each step. [`read_plan_view`] is the one reader (the switch
//! to the typed `formats::plan` type is one function).

use super::*;

/// Parses the text of a `c3c-plan/1` document named `name` (checked against the instance by
/// [`render_svg`]; the binary reads the file).
pub fn read_plan(name: &str, text: &str) -> Result<Json, String> {
    serde_json::from_str(text).map_err(|e| format!("`{name}` is not JSON: {e}"))
}

/// One step of a plan, as the configurations before and after it.
pub(super) struct Step {
    pub(super) action: String,
    pub(super) before: Config,
    pub(super) after: Config,
}

/// A plan read and checked against the instance.
pub(super) struct PlanView {
    pub(super) steps: Vec<Step>,
    pub(super) mode: Option<Mode>,
    pub(super) status: String,
    pub(super) validated: bool,
    pub(super) cost: Option<f64>,
}

pub(super) fn pose_of(v: &Json, at: &str) -> Result<Pose, String> {
    let bad = || format!("plan: `{at}` is not a pose [x, y, theta]");
    let a = v.as_array().ok_or_else(bad)?;
    if a.len() != 3 {
        return Err(bad());
    }
    let mut xs = [0.0; 3];
    for (k, x) in a.iter().enumerate() {
        xs[k] = x.as_f64().filter(|x| x.is_finite()).ok_or_else(bad)?;
    }
    if xs.iter().any(|x| x.abs() > MAX_COORDINATE) {
        return Err(format!(
            "plan: `{at}` is out of range (coordinates and angles up to {MAX_COORDINATE:e})"
        ));
    }
    Ok(Pose::new(xs[0], xs[1], xs[2]))
}

pub(super) fn str_of<'a>(v: &'a Json, at: &str) -> Result<&'a str, String> {
    v.as_str()
        .ok_or_else(|| format!("plan: `{at}` is not a string"))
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
    v: &Json,
    base: &Config,
    at: &str,
) -> Result<Config, String> {
    let w = &inst.problem.world;
    let mut cfg = base.clone();
    let robot = v
        .get("robot")
        .ok_or_else(|| format!("plan: `{at}` has no `robot`"))?;
    cfg.robot = pose_of(
        robot.get("pose").unwrap_or(&Json::Null),
        &format!("{at}.robot.pose"),
    )?;
    let on_at = format!("{at}.robot.on");
    cfg.robot_on = body_named(
        inst,
        str_of(robot.get("on").unwrap_or(&Json::Null), &on_at)?,
        &on_at,
    )?;
    let hold_at = format!("{at}.robot.holding");
    cfg.holding = match robot.get("holding") {
        None | Some(Json::Null) => None,
        Some(h) => Some(body_named(inst, str_of(h, &hold_at)?, &hold_at)?),
    };
    if let Some(bodies) = v.get("bodies") {
        let bodies = bodies
            .as_object()
            .ok_or_else(|| format!("plan: `{at}.bodies` is not an object"))?;
        for (name, b) in bodies {
            let bat = format!("{at}.bodies.{name}");
            let i = body_named(inst, name, &bat)?;
            if w.bodies[i].role != Role::Movable {
                return Err(format!(
                    "plan: `{bat}`: `{name}` is not a movable body of problem `{}`",
                    inst.problem.name
                ));
            }
            cfg.poses[i] = pose_of(b.get("pose").unwrap_or(&Json::Null), &format!("{bat}.pose"))?;
            let on_at = format!("{bat}.on");
            cfg.on[i] = match b.get("on") {
                None | Some(Json::Null) => None,
                Some(s) => Some(body_named(inst, str_of(s, &on_at)?, &on_at)?),
            };
        }
    }
    Ok(cfg)
}

pub(super) fn pose_close(a: &Pose, b: &Pose) -> bool {
    let da = c3c_geometry::normalize_angle(a.theta - b.theta).abs();
    a.distance_xy(b) <= 1e-4 && da <= 1e-4
}

pub(super) fn read_plan_view(inst: &Instance, plan: &Json) -> Result<PlanView, String> {
    let name = &inst.problem.name;
    let format = plan.get("format").and_then(Json::as_str);
    if format != Some("c3c-plan/1") {
        return Err(match format {
            Some(f) => format!("the plan is a `{f}` document, not `c3c-plan/1`"),
            None => "the plan is not a `c3c-plan/1` document (no `format` field)".into(),
        });
    }
    let problem = plan.get("problem").and_then(Json::as_str).unwrap_or("?");
    if problem != name {
        return Err(format!(
            "the plan is for problem `{problem}`, not `{name}`: plan this problem with `c3c plan DOMAIN PROBLEM --format json -o PLAN.json`"
        ));
    }
    let domain = plan.get("domain").and_then(Json::as_str).unwrap_or("?");
    if domain != inst.domain.name {
        return Err(format!(
            "the plan is for domain `{domain}`, not `{}`",
            inst.domain.name
        ));
    }
    let init = inst.config(&inst.init);
    if let Some(i) = plan.get("initial") {
        let c = state_config(inst, i, &init, "initial")?;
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
    }
    let steps_json = match plan.get("steps") {
        Some(Json::Array(a)) => a.as_slice(),
        _ => return Err("plan: `steps` is not an array".into()),
    };
    let mut steps = vec![];
    let mut before = init;
    for (k, st) in steps_json.iter().enumerate() {
        let at = format!("steps[{k}]");
        let action = str_of(
            st.get("action").unwrap_or(&Json::Null),
            &format!("{at}.action"),
        )?;
        if !inst.domain.actions.iter().any(|a| a.name == action) {
            return Err(format!(
                "plan: `{at}` is action `{action}`, which domain `{}` does not have",
                inst.domain.name
            ));
        }
        let state = st
            .get("state")
            .ok_or_else(|| format!("plan: `{at}` has no `state`"))?;
        let after = state_config(inst, state, &before, &format!("{at}.state"))?;
        steps.push(Step {
            action: action.to_string(),
            before: before.clone(),
            after: after.clone(),
        });
        before = after;
    }
    let mode = match plan.get("contracts").and_then(Json::as_str) {
        Some("global") => Some(Mode::Global),
        Some("local") => Some(Mode::Local),
        _ => None,
    };
    Ok(PlanView {
        steps,
        mode,
        status: plan
            .get("status")
            .and_then(Json::as_str)
            .unwrap_or("?")
            .to_string(),
        validated: plan
            .get("validated")
            .and_then(Json::as_bool)
            .unwrap_or(true),
        cost: plan
            .get("stats")
            .and_then(|s| s.get("plan_cost"))
            .and_then(Json::as_f64),
    })
}
