//! Independent plan validator ("replay") for c3c plans.
//!
//! Reads the world (`c3c world PROBLEM --format json`, format `c3c-world/1`) and
//! a plan (`c3c plan ... --format json`, format `c3c-plan/1`) as plain JSON and
//! replays the plan step by step against the world semantics, without using
//! any of the planner's code. Only `serde_json` and `geo` are used.
//!
//! A dev-only crate of the workspace: the integration tests of the `c3c` package (plan replay,
//! execution traces, the happy-path fixtures) use it as a dev-dependency, and it depends on no
//! crate of the workspace (`tests/independence.rs` checks its manifest), so its own tests run
//! once, with `cargo test -p c3c-replay` or the workspace's `cargo test`.
//!
//! # Rules checked
//!
//! Documents: both `format` fields; the plan's `status` must be `solved`; the
//! plan's `problem` must be the world's. The plan's `initial` state must agree
//! with the world: every movable body's pose and support as in the world, and
//! the robot's pose / support / holding where the world gives them.
//!
//! Every state (the initial one and the one after each step):
//! * the state names every movable body of the world and nothing else; every
//!   support exists; the held body (if any) is movable and on the robot's support;
//! * the robot's disk lies inside its support's polygon and is clear of every
//!   body standing on that support (the held body included);
//! * every movable body's polygon lies inside its support's polygon and is clear
//!   of the other bodies on that support (static-static pairs are the world's
//!   business and are not checked).
//!
//! Touching is allowed: containment and clearance use a tolerance of [`TOL`].
//! Disk tests are exact (distance from the centre to the polygon boundary
//! against the radius); polygon tests check that every boundary point of one
//! polygon is inside (or outside) the other up to [`TOL`], exactly, by covering
//! each edge with the intervals where it is on the right side or within [`TOL`]
//! of the other boundary. A state problem that persists unchanged from the
//! previous state is reported once, where it first appears.
//!
//! Every step, comparing the state before and after:
//! * bodies never change support; a body that is not held before the step does
//!   not move; for `move`, `jump`, `grasp` and `release` no body moves at all;
//! * `move`: the robot keeps its support and holds nothing;
//! * `jump`: the support changes from A to B, `|z(B) - z(A)| <= max_jump_height`
//!   and the horizontal take-off/landing distance `<= max_jump_distance` (both
//!   up to [`JUMP_TOL`]); the robot holds nothing;
//! * `grasp`: holding goes from nothing to a movable body M; the robot keeps its
//!   support (it may approach); afterwards the disk is within [`GRIP_DISTANCE`]
//!   (+[`TOL`]) of M's polygon;
//! * `release`: holding goes from M to nothing; the robot keeps its support (it
//!   may retreat); M does not move;
//! * `push`: the robot holds M before and after and keeps its support; M's pose
//!   in the robot frame (robot⁻¹ ∘ M) is unchanged up to [`TOL`] in x, y and the
//!   normalized angle;
//! * for `grasp`, `release` and `push`: if the step's arguments name movable
//!   bodies, the held body is one of them;
//! * any other action: only the state rules and "non-held bodies do not move"
//!   are checked, and its name is listed in [`Report::unchecked_actions`].
//!
//! Malformed JSON never panics: it becomes a violation. A step whose state
//! cannot be read is reported and the transitions into and out of it are
//! skipped.
//!
//! Steps are numbered from 1, in [`Violation::step`] and in messages alike.

use std::collections::{BTreeMap, BTreeSet};
use std::f64::consts::{PI, TAU};
use std::fmt;

use geo::{
    Contains, Coord, Distance, Euclidean, InteriorPoint, LineString, Point, Polygon, Validation,
};
use serde_json::Value;

/// The world format this validator reads.
pub const WORLD_FORMAT: &str = "c3c-world/1";
/// The plan format this validator reads.
pub const PLAN_FORMAT: &str = "c3c-plan/1";
/// Tolerance for containment, clearance, pose equality and grip distance.
pub const TOL: f64 = 1e-6;
/// Tolerance for the jump height and distance limits.
pub const JUMP_TOL: f64 = 1e-9;
/// Largest distance between the robot's disk and the body it grasps.
pub const GRIP_DISTANCE: f64 = 0.05;
/// Actions whose specific rules this validator knows.
pub const KNOWN_ACTIONS: [&str; 5] = ["move", "jump", "grasp", "release", "push"];

// ---------------------------------------------------------------------------
// Report
// ---------------------------------------------------------------------------

/// One broken rule.
#[derive(Debug, Clone, PartialEq)]
pub struct Violation {
    /// The step (numbered from 1) whose state or transition breaks the rule;
    /// `None` for the world, the plan as a whole, or its initial state.
    pub step: Option<usize>,
    /// The step's action name (empty when `step` is `None`, `?` when unreadable).
    pub action: String,
    /// The full message, e.g. "step 4 `jump`: height difference 1.400 exceeds
    /// max_jump_height 1.000 (from `floor` at z 0.000 to `shelf` at z 1.400)".
    pub message: String,
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

/// The outcome of [`validate`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Report {
    /// Number of steps in the plan (0 if `steps` is unreadable).
    pub steps: usize,
    /// Every broken rule, in plan order.
    pub violations: Vec<Violation>,
    /// Names of actions that had no specific rules (each once, in order of
    /// first appearance); only the generic rules were checked for them.
    pub unchecked_actions: Vec<String>,
}

impl Report {
    /// True when no rule is broken (unchecked actions do not make a plan invalid).
    pub fn is_valid(&self) -> bool {
        self.violations.is_empty()
    }

    /// The violation messages, in order.
    pub fn messages(&self) -> Vec<String> {
        self.violations.iter().map(|v| v.message.clone()).collect()
    }

    /// Panics with the whole report unless the plan is valid.
    pub fn assert_valid(&self) {
        assert!(self.is_valid(), "plan does not replay:\n{self}");
    }

    fn push(&mut self, at: &At, message: String) {
        self.violations.push(Violation {
            step: at.step(),
            action: at.action(),
            message: format!("{}: {message}", at.prefix()),
        });
    }
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_valid() {
            write!(f, "plan of {} steps replays without violations", self.steps)?;
        } else {
            write!(
                f,
                "plan of {} steps: {} violation(s)",
                self.steps,
                self.violations.len()
            )?;
            for v in &self.violations {
                write!(f, "\n  {v}")?;
            }
        }
        if !self.unchecked_actions.is_empty() {
            write!(
                f,
                "\n  unchecked actions: {}",
                self.unchecked_actions.join(", ")
            )?;
        }
        Ok(())
    }
}

/// Where a violation is.
#[derive(Debug, Clone)]
enum At {
    World,
    Plan,
    Initial,
    Step(usize, String),
}

impl At {
    fn step(&self) -> Option<usize> {
        match self {
            At::Step(k, _) => Some(*k),
            _ => None,
        }
    }

    fn action(&self) -> String {
        match self {
            At::Step(_, a) => a.clone(),
            _ => String::new(),
        }
    }

    fn prefix(&self) -> String {
        match self {
            At::World => "world".to_string(),
            At::Plan => "plan".to_string(),
            At::Initial => "initial state".to_string(),
            At::Step(k, a) => format!("step {k} `{a}`"),
        }
    }
}

// ---------------------------------------------------------------------------
// Model
// ---------------------------------------------------------------------------

/// A planar pose: rotate by `theta`, then translate by (`x`, `y`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    pub x: f64,
    pub y: f64,
    pub theta: f64,
}

impl Pose {
    /// Maps a body-frame point to the world frame.
    pub fn apply(&self, p: [f64; 2]) -> [f64; 2] {
        let (s, c) = self.theta.sin_cos();
        [self.x + c * p[0] - s * p[1], self.y + s * p[0] + c * p[1]]
    }

    /// `self⁻¹ ∘ other`: `other` expressed in this pose's frame (angle normalized).
    pub fn relative(&self, other: &Pose) -> Pose {
        let (s, c) = self.theta.sin_cos();
        let (dx, dy) = (other.x - self.x, other.y - self.y);
        Pose {
            x: c * dx + s * dy,
            y: -s * dx + c * dy,
            theta: angle_diff(other.theta, self.theta),
        }
    }

    /// Equal up to [`TOL`] in x, y and the normalized angle difference.
    pub fn same_as(&self, other: &Pose) -> bool {
        (self.x - other.x).abs() <= TOL
            && (self.y - other.y).abs() <= TOL
            && angle_diff(self.theta, other.theta).abs() <= TOL
    }

    /// Horizontal distance between the two positions.
    pub fn distance(&self, other: &Pose) -> f64 {
        (self.x - other.x).hypot(self.y - other.y)
    }
}

impl fmt::Display for Pose {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "({}, {}, {})", num(self.x), num(self.y), num(self.theta))
    }
}

/// `a - b` normalized to (-π, π].
pub fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(TAU);
    if d > PI {
        d - TAU
    } else {
        d
    }
}

/// Three decimals, without a "-0.000".
pub fn num(x: f64) -> String {
    let s = format!("{x:.3}");
    if s == "-0.000" {
        "0.000".to_string()
    } else {
        s
    }
}

/// A body's role in the world.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    Surface,
    Static,
    Movable,
}

/// A body of the world.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    pub name: String,
    pub role: Role,
    pub z: f64,
    pub on: Option<String>,
    pub pose: Pose,
    /// The polygon in the body frame.
    pub polygon: Vec<[f64; 2]>,
}

/// The robot as the world describes it.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotSpec {
    pub name: String,
    pub radius: f64,
    pub max_jump_height: f64,
    pub max_jump_distance: f64,
    /// Initial pose, if the world gives it.
    pub pose: Option<Pose>,
    /// Initial support, if the world gives it.
    pub on: Option<String>,
    /// Initial holding, if the world gives it (`Some(None)` = explicitly nothing).
    pub holding: Option<Option<String>>,
}

/// The world document.
#[derive(Debug, Clone, PartialEq)]
pub struct World {
    pub problem: String,
    pub robot: RobotSpec,
    pub bodies: Vec<Body>,
}

impl World {
    /// Reads a `c3c-world/1` document; every malformed field is one error.
    pub fn from_json(v: &Value) -> Result<World, Vec<String>> {
        let mut errs = Vec::new();
        if !v.is_object() {
            return Err(vec![format!(
                "expected a JSON object, got {}",
                describe(Some(v))
            )]);
        }
        check_format(v, WORLD_FORMAT, &mut errs);
        let problem = collect(req_str(v, "", "problem"), &mut errs).unwrap_or_default();
        let robot = collect(parse_robot_spec(v), &mut errs);
        let mut bodies = Vec::new();
        match v.get("bodies") {
            Some(Value::Array(items)) => {
                for (i, item) in items.iter().enumerate() {
                    match parse_body(item, i) {
                        Ok(b) => bodies.push(b),
                        Err(mut e) => errs.append(&mut e),
                    }
                }
            }
            other => errs.push(format!(
                "`bodies`: expected an array, got {}",
                describe(other)
            )),
        }
        // Cross-references.
        let mut seen = BTreeSet::new();
        for b in &bodies {
            if !seen.insert(b.name.as_str()) {
                errs.push(format!("body name `{}` is used twice", b.name));
            }
        }
        for b in &bodies {
            match (&b.role, &b.on) {
                (Role::Surface, Some(s)) => errs.push(format!(
                    "`bodies.{}.on`: a surface stands on nothing, but it names `{s}`",
                    b.name
                )),
                (Role::Surface, None) => {}
                (_, None) => errs.push(format!(
                    "`bodies.{}.on`: a {} body must stand on a support, but it is null",
                    b.name,
                    if b.role == Role::Movable {
                        "movable"
                    } else {
                        "static"
                    }
                )),
                (_, Some(s)) if s == &b.name => errs.push(format!(
                    "`bodies.{}.on`: a body cannot stand on itself",
                    b.name
                )),
                (_, Some(s)) if !seen.contains(s.as_str()) => errs.push(format!(
                    "`bodies.{}.on`: `{s}` is not a body of the world",
                    b.name
                )),
                _ => {}
            }
        }
        if let Some(Some(s)) = robot.as_ref().map(|r| &r.on) {
            if !seen.contains(s.as_str()) {
                errs.push(format!("`robot.on`: `{s}` is not a body of the world"));
            }
        }
        match (errs.is_empty(), robot) {
            (true, Some(robot)) => Ok(World {
                problem,
                robot,
                bodies,
            }),
            _ => Err(errs),
        }
    }

    /// The body of that name.
    pub fn body(&self, name: &str) -> Option<&Body> {
        self.bodies.iter().find(|b| b.name == name)
    }

    /// True if `name` is a movable body.
    pub fn is_movable(&self, name: &str) -> bool {
        self.body(name).is_some_and(|b| b.role == Role::Movable)
    }

    /// The movable bodies, in world order.
    pub fn movable(&self) -> impl Iterator<Item = &Body> {
        self.bodies.iter().filter(|b| b.role == Role::Movable)
    }

    /// A body's pose in `state` (movable bodies) or in the world (the others).
    pub fn pose_in(&self, state: &State, name: &str) -> Option<Pose> {
        let b = self.body(name)?;
        match b.role {
            Role::Movable => state.bodies.get(name).map(|s| s.pose),
            _ => Some(b.pose),
        }
    }

    /// A body's support in `state` (movable bodies) or in the world (the others).
    pub fn support_in(&self, state: &State, name: &str) -> Option<String> {
        let b = self.body(name)?;
        match b.role {
            Role::Movable => state.bodies.get(name).map(|s| s.on.clone()),
            _ => b.on.clone(),
        }
    }

    /// A body's polygon in world coordinates in `state`.
    pub fn polygon_in(&self, state: &State, name: &str) -> Option<Shape> {
        let b = self.body(name)?;
        let pose = self.pose_in(state, name)?;
        Some(Shape::new(
            b.polygon.iter().map(|p| pose.apply(*p)).collect(),
        ))
    }
}

/// The robot part of a state.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotState {
    pub pose: Pose,
    pub on: String,
    pub holding: Option<String>,
}

/// A movable body in a state.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyState {
    pub pose: Pose,
    pub on: String,
}

/// A plan state: the robot and every movable body.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    pub robot: RobotState,
    pub bodies: BTreeMap<String, BodyState>,
}

impl State {
    /// Reads a state; `path` names it in messages (e.g. `initial`, `state`).
    pub fn from_json(v: &Value, path: &str) -> Result<State, Vec<String>> {
        let mut errs = Vec::new();
        let Some(v) = v.as_object().map(|_| v) else {
            return Err(vec![format!(
                "`{path}`: expected an object, got {}",
                describe(Some(v))
            )]);
        };
        let robot = match v.get("robot") {
            Some(r @ Value::Object(_)) => {
                let rp = format!("{path}.robot");
                let pose = collect(req_pose(r, &rp, "pose"), &mut errs);
                let on = collect(req_str(r, &rp, "on"), &mut errs);
                let holding = collect(
                    match r.get("holding") {
                        None => Err(format!("`{rp}.holding` is missing")),
                        Some(Value::Null) => Ok(None),
                        Some(Value::String(s)) => Ok(Some(s.clone())),
                        other => Err(format!(
                            "`{rp}.holding`: expected a body name or null, got {}",
                            describe(other)
                        )),
                    },
                    &mut errs,
                );
                match (pose, on, holding) {
                    (Some(pose), Some(on), Some(holding)) => Some(RobotState { pose, on, holding }),
                    _ => None,
                }
            }
            other => {
                errs.push(format!(
                    "`{path}.robot`: expected an object, got {}",
                    describe(other)
                ));
                None
            }
        };
        let mut bodies = BTreeMap::new();
        match v.get("bodies") {
            Some(Value::Object(map)) => {
                for (name, b) in map {
                    let bp = format!("{path}.bodies.{name}");
                    if !b.is_object() {
                        errs.push(format!(
                            "`{bp}`: expected an object, got {}",
                            describe(Some(b))
                        ));
                        continue;
                    }
                    let pose = collect(req_pose(b, &bp, "pose"), &mut errs);
                    let on = collect(req_str(b, &bp, "on"), &mut errs);
                    if let (Some(pose), Some(on)) = (pose, on) {
                        bodies.insert(name.clone(), BodyState { pose, on });
                    }
                }
            }
            other => errs.push(format!(
                "`{path}.bodies`: expected an object, got {}",
                describe(other)
            )),
        }
        match (errs.is_empty(), robot) {
            (true, Some(robot)) => Ok(State { robot, bodies }),
            _ => Err(errs),
        }
    }
}

// ---------------------------------------------------------------------------
// JSON helpers
// ---------------------------------------------------------------------------

/// A short rendering of an offending value.
fn describe(v: Option<&Value>) -> String {
    match v {
        None => "nothing".to_string(),
        Some(v) => {
            let s = v.to_string();
            if s.chars().count() > 60 {
                format!("{}…", s.chars().take(60).collect::<String>())
            } else {
                s
            }
        }
    }
}

fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

fn collect<T>(r: Result<T, String>, errs: &mut Vec<String>) -> Option<T> {
    match r {
        Ok(t) => Some(t),
        Err(e) => {
            errs.push(e);
            None
        }
    }
}

fn check_format(v: &Value, expected: &str, errs: &mut Vec<String>) {
    match v.get("format") {
        Some(Value::String(s)) if s == expected => {}
        other => errs.push(format!(
            "`format`: expected \"{expected}\", got {}",
            describe(other)
        )),
    }
}

fn req_str(v: &Value, path: &str, key: &str) -> Result<String, String> {
    match v.get(key) {
        Some(Value::String(s)) => Ok(s.clone()),
        None => Err(format!("`{}` is missing", join(path, key))),
        other => Err(format!(
            "`{}`: expected a string, got {}",
            join(path, key),
            describe(other)
        )),
    }
}

fn opt_str(v: &Value, path: &str, key: &str) -> Result<Option<String>, String> {
    match v.get(key) {
        None | Some(Value::Null) => Ok(None),
        Some(Value::String(s)) => Ok(Some(s.clone())),
        other => Err(format!(
            "`{}`: expected a string or null, got {}",
            join(path, key),
            describe(other)
        )),
    }
}

fn finite(v: Option<&Value>) -> Option<f64> {
    v.and_then(Value::as_f64).filter(|x| x.is_finite())
}

fn req_num(v: &Value, path: &str, key: &str) -> Result<f64, String> {
    match v.get(key) {
        None => Err(format!("`{}` is missing", join(path, key))),
        other => finite(other).ok_or_else(|| {
            format!(
                "`{}`: expected a number, got {}",
                join(path, key),
                describe(other)
            )
        }),
    }
}

fn as_pose(v: Option<&Value>, path: &str) -> Result<Pose, String> {
    let bad = || {
        format!(
            "`{path}`: expected [x, y, theta] (3 numbers), got {}",
            describe(v)
        )
    };
    let a = v.and_then(Value::as_array).ok_or_else(bad)?;
    if a.len() != 3 {
        return Err(bad());
    }
    match (finite(a.first()), finite(a.get(1)), finite(a.get(2))) {
        (Some(x), Some(y), Some(theta)) => Ok(Pose { x, y, theta }),
        _ => Err(bad()),
    }
}

fn req_pose(v: &Value, path: &str, key: &str) -> Result<Pose, String> {
    match v.get(key) {
        None => Err(format!("`{}` is missing", join(path, key))),
        other => as_pose(other, &join(path, key)),
    }
}

fn as_polygon(v: Option<&Value>, path: &str) -> Result<Vec<[f64; 2]>, String> {
    let bad = || {
        format!(
            "`{path}`: expected [[x, y], ...] (at least 3 points), got {}",
            describe(v)
        )
    };
    let a = v.and_then(Value::as_array).ok_or_else(bad)?;
    let mut pts: Vec<[f64; 2]> = Vec::with_capacity(a.len());
    for p in a {
        let xy = p.as_array().filter(|xy| xy.len() == 2).ok_or_else(bad)?;
        match (finite(xy.first()), finite(xy.get(1))) {
            (Some(x), Some(y)) => {
                if pts.last() != Some(&[x, y]) {
                    pts.push([x, y]);
                }
            }
            _ => return Err(bad()),
        }
    }
    if pts.len() > 1 && pts.first() == pts.last() {
        pts.pop();
    }
    if pts.len() < 3 {
        return Err(bad());
    }
    let shape = Shape::new(pts.clone());
    if let Err(e) = shape.poly.check_validation() {
        return Err(format!("`{path}`: not a simple polygon: {e}"));
    }
    Ok(pts)
}

fn parse_robot_spec(v: &Value) -> Result<RobotSpec, String> {
    let r = match v.get("robot") {
        Some(r @ Value::Object(_)) => r,
        other => {
            return Err(format!(
                "`robot`: expected an object, got {}",
                describe(other)
            ))
        }
    };
    let name = req_str(r, "robot", "name")?;
    let radius = req_num(r, "robot", "radius")?;
    if radius <= 0.0 {
        return Err(format!(
            "`robot.radius`: must be positive, got {}",
            num(radius)
        ));
    }
    let max_jump_height = req_num(r, "robot", "max_jump_height")?;
    let max_jump_distance = req_num(r, "robot", "max_jump_distance")?;
    for (k, x) in [
        ("max_jump_height", max_jump_height),
        ("max_jump_distance", max_jump_distance),
    ] {
        if x < 0.0 {
            return Err(format!("`robot.{k}`: must not be negative, got {}", num(x)));
        }
    }
    let pose = match r.get("pose") {
        None | Some(Value::Null) => None,
        p => Some(as_pose(p, "robot.pose")?),
    };
    let on = opt_str(r, "robot", "on")?;
    let holding = match r.get("holding") {
        None => None,
        Some(_) => Some(opt_str(r, "robot", "holding")?),
    };
    Ok(RobotSpec {
        name,
        radius,
        max_jump_height,
        max_jump_distance,
        pose,
        on,
        holding,
    })
}

fn parse_body(v: &Value, i: usize) -> Result<Body, Vec<String>> {
    let mut errs = Vec::new();
    let idx = format!("bodies[{i}]");
    if !v.is_object() {
        return Err(vec![format!(
            "`{idx}`: expected an object, got {}",
            describe(Some(v))
        )]);
    }
    let name = collect(req_str(v, &idx, "name"), &mut errs);
    let path = name.as_ref().map_or(idx.clone(), |n| format!("bodies.{n}"));
    let role = collect(
        match v.get("role").and_then(Value::as_str) {
            Some("surface") => Ok(Role::Surface),
            Some("static") => Ok(Role::Static),
            Some("movable") => Ok(Role::Movable),
            _ => Err(format!(
                "`{path}.role`: expected \"surface\", \"static\" or \"movable\", got {}",
                describe(v.get("role"))
            )),
        },
        &mut errs,
    );
    let z = collect(req_num(v, &path, "z"), &mut errs);
    let on = collect(opt_str(v, &path, "on"), &mut errs);
    let pose = collect(req_pose(v, &path, "pose"), &mut errs);
    let polygon = collect(
        as_polygon(v.get("polygon"), &join(&path, "polygon")),
        &mut errs,
    );
    match (name, role, z, on, pose, polygon) {
        (Some(name), Some(role), Some(z), Some(on), Some(pose), Some(polygon)) => Ok(Body {
            name,
            role,
            z,
            on,
            pose,
            polygon,
        }),
        _ => Err(errs),
    }
}

// ---------------------------------------------------------------------------
// Geometry
// ---------------------------------------------------------------------------

/// A simple polygon in world coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct Shape {
    /// The vertices, without repeating the first one.
    pub points: Vec<[f64; 2]>,
    poly: Polygon<f64>,
}

fn coord(p: [f64; 2]) -> Coord<f64> {
    Coord { x: p[0], y: p[1] }
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

fn lerp(a: [f64; 2], b: [f64; 2], t: f64) -> [f64; 2] {
    [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]
}

impl Shape {
    /// A shape from its vertices (either orientation).
    pub fn new(points: Vec<[f64; 2]>) -> Shape {
        let ring: LineString<f64> = points.iter().map(|p| coord(*p)).collect();
        let poly = Polygon::new(ring, vec![]);
        Shape { points, poly }
    }

    /// The edges, closing the ring.
    pub fn edges(&self) -> impl Iterator<Item = ([f64; 2], [f64; 2])> + '_ {
        let n = self.points.len();
        (0..n).map(move |i| (self.points[i], self.points[(i + 1) % n]))
    }

    /// True if `p` is in the interior (not on the boundary).
    pub fn contains_point(&self, p: [f64; 2]) -> bool {
        self.poly.contains(&Point::new(p[0], p[1]))
    }

    /// Distance from `p` to the boundary.
    pub fn boundary_distance(&self, p: [f64; 2]) -> f64 {
        Euclidean.distance(&Point::new(p[0], p[1]), self.poly.exterior())
    }

    /// Distance to the boundary, positive inside and negative outside.
    pub fn signed_depth(&self, p: [f64; 2]) -> f64 {
        let d = self.boundary_distance(p);
        if self.contains_point(p) {
            d
        } else {
            -d
        }
    }
}

/// How far a disk sticks out of `s` (≤ 0 when inside).
pub fn disk_excess_outside(c: [f64; 2], r: f64, s: &Shape) -> f64 {
    r - s.signed_depth(c)
}

/// How deep a disk overlaps `s` (≤ 0 when clear).
pub fn disk_penetration(c: [f64; 2], r: f64, s: &Shape) -> f64 {
    r + s.signed_depth(c)
}

/// Distance between a disk and `s` (negative when they overlap).
pub fn disk_gap(c: [f64; 2], r: f64, s: &Shape) -> f64 {
    -s.signed_depth(c) - r
}

/// How far `a` sticks out of `b`: 0 if every boundary point of `a` is inside
/// `b` or within `tol` of its boundary, else an estimate (from samples) of the
/// largest distance from a boundary point of `a` to `b`.
pub fn polygon_excess_outside(a: &Shape, b: &Shape, tol: f64) -> f64 {
    boundary_excursion(a, b, false, tol)
}

/// How deep `a` and `b` overlap: 0 if their interiors are disjoint up to `tol`,
/// else an estimate of the deepest boundary point of one inside the other.
pub fn polygon_penetration(a: &Shape, b: &Shape, tol: f64) -> f64 {
    boundary_excursion(a, b, true, tol)
        .max(boundary_excursion(b, a, true, tol))
        .max(interior_overlap(a, b, tol))
        .max(interior_overlap(b, a, tol))
}

/// Catches (nearly) coincident polygons, whose boundaries never go deep into
/// each other: an interior point of `a` deeper than `tol` in both.
fn interior_overlap(a: &Shape, b: &Shape, tol: f64) -> f64 {
    let Some(p) = a.poly.interior_point() else {
        return 0.0;
    };
    let p = [p.x(), p.y()];
    let (da, db) = (a.signed_depth(p), b.signed_depth(p));
    if da > tol && db > tol {
        da.min(db)
    } else {
        0.0
    }
}

/// The largest distance to `b`'s boundary over the points of `a`'s boundary
/// that are on the wrong side of `b` (inside it when `bad_inside`, outside it
/// otherwise) by more than `tol`; 0 if there are none.
fn boundary_excursion(a: &Shape, b: &Shape, bad_inside: bool, tol: f64) -> f64 {
    let mut worst: f64 = 0.0;
    for (p0, p1) in a.edges() {
        for (t0, t1) in bad_intervals(p0, p1, b, bad_inside, tol) {
            for k in 0..=8 {
                let p = lerp(p0, p1, t0 + (t1 - t0) * f64::from(k) / 8.0);
                worst = worst.max(b.boundary_distance(p));
            }
        }
    }
    worst
}

/// The parameter intervals of segment `p0`→`p1` whose points are on the wrong
/// side of `b` and farther than `tol` from its boundary. Exact: the segment is
/// covered by the intervals where it is within `tol` of an edge of `b` (line ×
/// capsule) and the sub-segments between its crossings with `b`'s boundary
/// that lie on the right side; what remains uncovered is bad.
fn bad_intervals(
    p0: [f64; 2],
    p1: [f64; 2],
    b: &Shape,
    bad_inside: bool,
    tol: f64,
) -> Vec<(f64, f64)> {
    let d = sub(p1, p0);
    let dd = dot(d, d);
    if dd <= 1e-24 {
        return Vec::new();
    }
    let mut good: Vec<(f64, f64)> = Vec::new();
    let mut cuts = vec![0.0, 1.0];
    for (q0, q1) in b.edges() {
        if let Some(iv) = capsule_interval(p0, d, q0, q1, tol) {
            good.push(iv);
        }
        let e = sub(q1, q0);
        let w = sub(q0, p0);
        let den = cross(d, e);
        if den.abs() > 1e-15 * dd.sqrt() * dot(e, e).sqrt() {
            let t = cross(w, e) / den;
            let s = cross(w, d) / den;
            if (-1e-6..=1.0 + 1e-6).contains(&s) && (0.0..=1.0).contains(&t) {
                cuts.push(t);
            }
        }
        // Vertices of `b` on (or near) the segment also split it.
        let t = dot(w, d) / dd;
        if (0.0..=1.0).contains(&t) {
            cuts.push(t);
        }
    }
    cuts.sort_by(f64::total_cmp);
    for w in cuts.windows(2) {
        if w[1] - w[0] > 1e-15 {
            let inside = b.contains_point(lerp(p0, p1, 0.5 * (w[0] + w[1])));
            if inside != bad_inside {
                good.push((w[0], w[1]));
            }
        }
    }
    good.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut bad = Vec::new();
    let mut covered = 0.0_f64;
    for (lo, hi) in good {
        if lo > covered + 1e-12 {
            bad.push((covered, lo));
        }
        covered = covered.max(hi);
    }
    if covered < 1.0 - 1e-12 {
        bad.push((covered, 1.0));
    }
    bad
}

/// Parameters t in [0, 1] where `p0 + t d` is within `r` of segment `q0`→`q1`
/// (the line × capsule intersection, an interval since the capsule is convex).
fn capsule_interval(
    p0: [f64; 2],
    d: [f64; 2],
    q0: [f64; 2],
    q1: [f64; 2],
    r: f64,
) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for c in [q0, q1] {
        if let Some((a, b)) = line_disk(p0, d, c, r) {
            lo = lo.min(a);
            hi = hi.max(b);
        }
    }
    let e = sub(q1, q0);
    let len = dot(e, e).sqrt();
    if len > 0.0 {
        let u = [e[0] / len, e[1] / len];
        let n = [-u[1], u[0]];
        let w = sub(p0, q0);
        let mut t0 = f64::NEG_INFINITY;
        let mut t1 = f64::INFINITY;
        if clip(dot(w, u), dot(d, u), 0.0, len, &mut t0, &mut t1)
            && clip(dot(w, n), dot(d, n), -r, r, &mut t0, &mut t1)
            && t0 <= t1
        {
            lo = lo.min(t0);
            hi = hi.max(t1);
        }
    }
    let (lo, hi) = (lo.max(0.0), hi.min(1.0));
    (lo <= hi).then_some((lo, hi))
}

/// Parameters where `p0 + t d` is within `r` of `c`.
fn line_disk(p0: [f64; 2], d: [f64; 2], c: [f64; 2], r: f64) -> Option<(f64, f64)> {
    let w = sub(p0, c);
    let a = dot(d, d);
    let b = 2.0 * dot(d, w);
    let cc = dot(w, w) - r * r;
    let disc = b * b - 4.0 * a * cc;
    if disc < 0.0 {
        return None;
    }
    let sq = disc.sqrt();
    Some(((-b - sq) / (2.0 * a), (-b + sq) / (2.0 * a)))
}

/// Restricts [t0, t1] to the t with lo ≤ alpha + beta t ≤ hi; false if empty.
fn clip(alpha: f64, beta: f64, lo: f64, hi: f64, t0: &mut f64, t1: &mut f64) -> bool {
    if beta.abs() < 1e-300 {
        return (lo..=hi).contains(&alpha);
    }
    let (mut u, mut v) = ((lo - alpha) / beta, (hi - alpha) / beta);
    if u > v {
        std::mem::swap(&mut u, &mut v);
    }
    *t0 = t0.max(u);
    *t1 = t1.min(v);
    true
}

// ---------------------------------------------------------------------------
// Validation
// ---------------------------------------------------------------------------

/// Replays `plan` in `world` and reports every broken rule. Never panics.
pub fn validate(world: &Value, plan: &Value) -> Report {
    let mut report = Report::default();
    let steps = plan.get("steps").and_then(Value::as_array);
    report.steps = steps.map_or(0, Vec::len);
    let world = match World::from_json(world) {
        Ok(w) => w,
        Err(errs) => {
            for e in errs {
                report.push(&At::World, e);
            }
            return report;
        }
    };

    // The plan document.
    if !plan.is_object() {
        report.push(
            &At::Plan,
            format!("expected a JSON object, got {}", describe(Some(plan))),
        );
        return report;
    }
    let mut errs = Vec::new();
    check_format(plan, PLAN_FORMAT, &mut errs);
    match plan.get("status") {
        Some(Value::String(s)) if s == "solved" => {}
        Some(Value::String(s)) => errs.push(format!("status is `{s}`, not `solved`")),
        other => errs.push(format!(
            "`status`: expected a string, got {}",
            describe(other)
        )),
    }
    match plan.get("problem") {
        Some(Value::String(p)) if *p != world.problem => errs.push(format!(
            "the plan is for problem `{p}`, but the world is problem `{}`",
            world.problem
        )),
        Some(Value::String(_)) => {}
        other => errs.push(format!(
            "`problem`: expected a string, got {}",
            describe(other)
        )),
    }
    if steps.is_none() {
        errs.push(format!(
            "`steps`: expected an array, got {}",
            describe(plan.get("steps"))
        ));
    }
    for e in errs {
        report.push(&At::Plan, e);
    }

    // The initial state.
    let mut prev: Option<(State, BTreeSet<String>)> = None;
    match plan.get("initial") {
        None => report.push(&At::Plan, "`initial` is missing".to_string()),
        Some(v) => match State::from_json(v, "initial") {
            Err(errs) => {
                for e in errs {
                    report.push(&At::Initial, e);
                }
            }
            Ok(state) => {
                for e in initial_agreement(&world, &state) {
                    report.push(&At::Initial, e);
                }
                let problems = state_problems(&world, &state);
                for e in &problems {
                    report.push(&At::Initial, e.clone());
                }
                prev = Some((state, problems.into_iter().collect()));
            }
        },
    }

    // The steps.
    for (i, step) in steps.into_iter().flatten().enumerate() {
        let action = step.get("action").and_then(Value::as_str);
        let at = At::Step(i + 1, action.unwrap_or("?").to_string());
        if !step.is_object() {
            report.push(
                &at,
                format!("expected a step object, got {}", describe(Some(step))),
            );
            prev = None;
            continue;
        }
        if action.is_none() {
            report.push(
                &at,
                format!(
                    "`action`: expected a string, got {}",
                    describe(step.get("action"))
                ),
            );
        }
        let args = match step.get("args") {
            None | Some(Value::Null) => None,
            Some(a @ Value::Object(_)) => Some(a),
            other => {
                report.push(
                    &at,
                    format!("`args`: expected an object, got {}", describe(other)),
                );
                None
            }
        };
        let next = match step.get("state") {
            None => {
                report.push(&at, "`state` is missing".to_string());
                None
            }
            Some(v) => match State::from_json(v, "state") {
                Ok(s) => Some(s),
                Err(errs) => {
                    for e in errs {
                        report.push(&at, e);
                    }
                    None
                }
            },
        };
        let Some(next) = next else {
            prev = None;
            continue;
        };
        let problems = state_problems(&world, &next);
        let seen_before = prev.as_ref().map(|(_, p)| p);
        for e in &problems {
            if seen_before.is_none_or(|p| !p.contains(e)) {
                report.push(&at, e.clone());
            }
        }
        if let (Some((before, _)), Some(action)) = (&prev, action) {
            if !KNOWN_ACTIONS.contains(&action)
                && !report.unchecked_actions.iter().any(|a| a == action)
            {
                report.unchecked_actions.push(action.to_string());
            }
            for e in transition_problems(&world, before, &next, action, args) {
                report.push(&at, e);
            }
        }
        prev = Some((next, problems.into_iter().collect()));
    }
    report
}

/// The plan's initial state against what the world says.
fn initial_agreement(world: &World, state: &State) -> Vec<String> {
    let mut out = Vec::new();
    let r = &world.robot;
    if let Some(p) = r.pose {
        if !p.same_as(&state.robot.pose) {
            out.push(format!(
                "robot starts at {} but the world has it at {p}",
                state.robot.pose
            ));
        }
    }
    if let Some(on) = &r.on {
        if *on != state.robot.on {
            out.push(format!(
                "robot starts on `{}` but the world has it on `{on}`",
                state.robot.on
            ));
        }
    }
    if let Some(h) = &r.holding {
        if *h != state.robot.holding {
            out.push(format!(
                "robot starts holding {} but the world has it holding {}",
                holding_name(state.robot.holding.as_deref()),
                holding_name(h.as_deref())
            ));
        }
    }
    for b in world.movable() {
        let Some(s) = state.bodies.get(&b.name) else {
            continue; // reported by state_problems
        };
        if !b.pose.same_as(&s.pose) {
            out.push(format!(
                "body `{}` starts at {} but the world has it at {}",
                b.name, s.pose, b.pose
            ));
        }
        if b.on.as_deref() != Some(s.on.as_str()) {
            out.push(format!(
                "body `{}` starts on `{}` but the world has it on `{}`",
                b.name,
                s.on,
                b.on.as_deref().unwrap_or("nothing")
            ));
        }
    }
    out
}

fn holding_name(h: Option<&str>) -> String {
    h.map_or("nothing".to_string(), |m| format!("`{m}`"))
}

/// Everything wrong with one state on its own.
pub fn state_problems(world: &World, state: &State) -> Vec<String> {
    let mut out = Vec::new();
    // References.
    for b in world.movable() {
        if !state.bodies.contains_key(&b.name) {
            out.push(format!(
                "movable body `{}` is missing from the state",
                b.name
            ));
        }
    }
    for (name, s) in &state.bodies {
        match world.body(name) {
            None => out.push(format!("`{name}` in the state is not a body of the world")),
            Some(b) if b.role != Role::Movable => out.push(format!(
                "`{name}` in the state is not a movable body of the world"
            )),
            Some(_) if world.body(&s.on).is_none() => out.push(format!(
                "body `{name}` is on `{}`, which is not a body of the world",
                s.on
            )),
            _ => {}
        }
    }
    let robot = &state.robot;
    let support_known = world.body(&robot.on).is_some();
    if !support_known {
        out.push(format!(
            "robot stands on `{}`, which is not a body of the world",
            robot.on
        ));
    }
    if let Some(m) = &robot.holding {
        if !world.is_movable(m) {
            out.push(format!(
                "robot holds `{m}`, which is not a movable body of the world"
            ));
        } else if let Some(on) = world.support_in(state, m) {
            if on != robot.on {
                out.push(format!(
                    "robot holds `{m}`, which is on `{on}`, not on the robot's support `{}`",
                    robot.on
                ));
            }
        }
    }

    // Robot: inside its support, clear of the bodies on it.
    let r = world.robot.radius;
    let c = [robot.pose.x, robot.pose.y];
    if let Some(support) = world.polygon_in(state, &robot.on) {
        let excess = disk_excess_outside(c, r, &support);
        if excess > TOL {
            out.push(format!(
                "robot (radius {}) extends {} outside its support `{}`",
                num(r),
                num(excess),
                robot.on
            ));
        }
    }
    if support_known {
        for b in &world.bodies {
            if b.name == robot.on || world.support_in(state, &b.name).as_ref() != Some(&robot.on) {
                continue;
            }
            if let Some(shape) = world.polygon_in(state, &b.name) {
                let depth = disk_penetration(c, r, &shape);
                if depth > TOL {
                    out.push(format!("robot overlaps `{}` by {}", b.name, num(depth)));
                }
            }
        }
    }

    // Movable bodies: inside their support, clear of the others on it.
    for b in world.movable() {
        let (Some(on), Some(shape)) = (
            world.support_in(state, &b.name),
            world.polygon_in(state, &b.name),
        ) else {
            continue;
        };
        if let Some(support) = world.polygon_in(state, &on) {
            let excess = polygon_excess_outside(&shape, &support, TOL);
            if excess > TOL {
                out.push(format!(
                    "body `{}` extends {} outside its support `{on}`",
                    b.name,
                    num(excess)
                ));
            }
        }
    }
    for (i, a) in world.bodies.iter().enumerate() {
        for b in &world.bodies[i + 1..] {
            if a.role != Role::Movable && b.role != Role::Movable {
                continue;
            }
            let on = world.support_in(state, &a.name);
            if on.is_none() || on != world.support_in(state, &b.name) {
                continue;
            }
            if let (Some(sa), Some(sb)) = (
                world.polygon_in(state, &a.name),
                world.polygon_in(state, &b.name),
            ) {
                let depth = polygon_penetration(&sa, &sb, TOL);
                if depth > TOL {
                    // Name a movable body first.
                    let (first, second) = if a.role == Role::Movable {
                        (a, b)
                    } else {
                        (b, a)
                    };
                    out.push(format!(
                        "body `{}` overlaps `{}` by {}",
                        first.name,
                        second.name,
                        num(depth)
                    ));
                }
            }
        }
    }
    out
}

/// Everything wrong with going from `before` to `after` by `action`.
pub fn transition_problems(
    world: &World,
    before: &State,
    after: &State,
    action: &str,
    args: Option<&Value>,
) -> Vec<String> {
    let mut out = Vec::new();
    let held_before = before.robot.holding.as_deref();
    let held_after = after.robot.holding.as_deref();
    // Only `push` (rigidly, checked below) and unknown actions may move the held body.
    let held_may_move = action == "push" || !KNOWN_ACTIONS.contains(&action);

    for b in world.movable() {
        let (Some(p), Some(n)) = (before.bodies.get(&b.name), after.bodies.get(&b.name)) else {
            continue;
        };
        if p.on != n.on {
            out.push(format!(
                "body `{}` changed support from `{}` to `{}`; bodies never change support",
                b.name, p.on, n.on
            ));
        }
        if !p.pose.same_as(&n.pose) {
            if held_before != Some(b.name.as_str()) {
                out.push(format!(
                    "body `{}` moved from {} to {} but is not held",
                    b.name, p.pose, n.pose
                ));
            } else if !held_may_move {
                out.push(format!(
                    "body `{}` moved from {} to {}, but `{action}` moves no body",
                    b.name, p.pose, n.pose
                ));
            }
        }
    }

    let keep_support = |out: &mut Vec<String>| {
        if before.robot.on != after.robot.on {
            out.push(format!(
                "robot changed support from `{}` to `{}`; only `jump` changes the robot's support",
                before.robot.on, after.robot.on
            ));
        }
    };
    let holding_changed = |out: &mut Vec<String>| {
        out.push(format!(
            "what the robot holds changed from {} to {}; only `grasp` and `release` change it",
            holding_name(held_before),
            holding_name(held_after)
        ));
    };

    match action {
        "move" => {
            keep_support(&mut out);
            if held_before != held_after {
                holding_changed(&mut out);
            } else if let Some(m) = held_before {
                out.push(format!(
                    "`move` requires empty hands, but the robot holds `{m}`"
                ));
            }
        }
        "jump" => {
            if let Some(m) = held_before.or(held_after) {
                out.push(format!(
                    "the robot must not hold anything while jumping, but holds `{m}`"
                ));
            }
            let (from, to) = (&before.robot.on, &after.robot.on);
            if from == to {
                out.push(format!(
                    "`jump` must change the robot's support, but it stays on `{from}`"
                ));
            } else if let (Some(a), Some(b)) = (world.body(from), world.body(to)) {
                let dz = (b.z - a.z).abs();
                let max = world.robot.max_jump_height;
                if dz > max + JUMP_TOL {
                    out.push(format!(
                        "height difference {} exceeds max_jump_height {} (from `{from}` at z {} to `{to}` at z {})",
                        num(dz),
                        num(max),
                        num(a.z),
                        num(b.z)
                    ));
                }
            }
            let dist = before.robot.pose.distance(&after.robot.pose);
            let max = world.robot.max_jump_distance;
            if dist > max + JUMP_TOL {
                out.push(format!(
                    "jump distance {} exceeds max_jump_distance {}",
                    num(dist),
                    num(max)
                ));
            }
        }
        "grasp" => {
            keep_support(&mut out);
            if let Some(m) = held_before {
                out.push(format!("the robot already holds `{m}`"));
            }
            match held_after {
                None => out.push("the robot holds nothing after `grasp`".to_string()),
                Some(m) => {
                    check_args_name(world, args, m, &mut out);
                    if let Some(shape) = world.polygon_in(after, m) {
                        let c = [after.robot.pose.x, after.robot.pose.y];
                        let gap = disk_gap(c, world.robot.radius, &shape);
                        if gap > GRIP_DISTANCE + TOL {
                            out.push(format!(
                                "the robot is {} from `{m}`, beyond the grip distance {}",
                                num(gap),
                                num(GRIP_DISTANCE)
                            ));
                        }
                    }
                }
            }
        }
        "release" => {
            keep_support(&mut out);
            match held_before {
                None => out.push("the robot holds nothing to release".to_string()),
                Some(m) => check_args_name(world, args, m, &mut out),
            }
            if let Some(m) = held_after {
                out.push(format!("the robot still holds `{m}` after `release`"));
            }
        }
        "push" => {
            keep_support(&mut out);
            match held_before {
                None => out.push(
                    "`push` requires holding a body, but the robot holds nothing".to_string(),
                ),
                Some(m) => {
                    check_args_name(world, args, m, &mut out);
                    if held_after != held_before {
                        holding_changed(&mut out);
                    } else if let (Some(p), Some(n)) = (before.bodies.get(m), after.bodies.get(m)) {
                        let rel_before = before.robot.pose.relative(&p.pose);
                        let rel_after = after.robot.pose.relative(&n.pose);
                        if !rel_before.same_as(&rel_after) {
                            out.push(format!(
                                "`{m}` does not move rigidly with the robot: its pose in the robot frame changed from {rel_before} to {rel_after}"
                            ));
                        }
                    }
                }
            }
        }
        _ => {}
    }
    out
}

/// If the step's arguments name movable bodies, the held one must be among them.
fn check_args_name(world: &World, args: Option<&Value>, held: &str, out: &mut Vec<String>) {
    let Some(Value::Object(map)) = args else {
        return;
    };
    let named: Vec<&str> = map
        .values()
        .filter_map(Value::as_str)
        .filter(|s| world.is_movable(s))
        .collect();
    if !named.is_empty() && !named.contains(&held) {
        let list: Vec<String> = named.iter().map(|s| format!("`{s}`")).collect();
        out.push(format!(
            "the arguments name {} but the held body is `{held}`",
            list.join(", ")
        ));
    }
}

// ---------------------------------------------------------------------------
// Goal helpers
// ---------------------------------------------------------------------------

/// The state after the last step (the initial state if there are no steps);
/// `None` if it cannot be read.
pub fn final_state(plan: &Value) -> Option<State> {
    let last = match plan.get("steps").and_then(Value::as_array) {
        Some(steps) if !steps.is_empty() => steps.last()?.get("state")?,
        _ => plan.get("initial")?,
    };
    State::from_json(last, "state").ok()
}

/// True if the robot ends on `support`.
pub fn robot_on(plan: &Value, support: &str) -> bool {
    final_state(plan).is_some_and(|s| s.robot.on == support)
}

/// True if `body` ends entirely inside `polygon_world` (world coordinates),
/// up to [`TOL`]. False if anything cannot be read.
pub fn body_inside(world: &Value, plan: &Value, body: &str, polygon_world: &[[f64; 2]]) -> bool {
    let (Ok(world), Some(state)) = (World::from_json(world), final_state(plan)) else {
        return false;
    };
    if polygon_world.len() < 3 {
        return false;
    }
    let Some(shape) = world.polygon_in(&state, body) else {
        return false;
    };
    polygon_excess_outside(&shape, &Shape::new(polygon_world.to_vec()), TOL) <= TOL
}

// ---------------------------------------------------------------------------
// Tests
// ---------------------------------------------------------------------------

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    const HALF_PI: f64 = std::f64::consts::FRAC_PI_2;

    fn square(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<[f64; 2]> {
        vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
    }

    fn world() -> Value {
        json!({
            "format": "c3c-world/1",
            "problem": "yard",
            "robot": {"name": "rover", "radius": 0.3, "max_jump_height": 1.0,
                      "max_jump_distance": 3.0, "pose": [1.0, 3.0, 0.0], "on": "floor"},
            "bodies": [
                {"name": "floor", "role": "surface", "z": 0.0, "on": null, "pose": [0.0, 0.0, 0.0],
                 "polygon": [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]]},
                {"name": "shelf", "role": "surface", "z": 0.8, "on": null, "pose": [12.0, 0.0, 0.0],
                 "polygon": [[0.0, 0.0], [3.0, 0.0], [3.0, 3.0], [0.0, 3.0]]},
                {"name": "loft", "role": "surface", "z": 2.2, "on": null, "pose": [12.0, 4.0, 0.0],
                 "polygon": [[0.0, 0.0], [3.0, 0.0], [3.0, 3.0], [0.0, 3.0]], "colour": "red"},
                {"name": "table", "role": "static", "z": 0.7, "on": "floor", "pose": [5.0, 8.0, 0.0],
                 "polygon": [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]]},
                {"name": "cart", "role": "movable", "z": 0.4, "on": "floor", "pose": [3.0, 3.0, 0.0],
                 "polygon": [[-0.5, -0.25], [0.5, -0.25], [0.5, 0.25], [-0.5, 0.25]]}
            ]
        })
    }

    fn state(robot: [f64; 3], on: &str, holding: Option<&str>, cart: [f64; 3]) -> Value {
        json!({"robot": {"pose": robot, "on": on, "holding": holding},
               "bodies": {"cart": {"pose": cart, "on": "floor"}}})
    }

    fn step(action: &str, args: Value, state: Value) -> Value {
        json!({"action": action, "args": args, "state": state})
    }

    /// move, grasp, push (turning a quarter), release, move, jump.
    fn plan() -> Value {
        let cart0 = [3.0, 3.0, 0.0];
        let cart1 = [6.0, 3.82, HALF_PI];
        json!({
            "format": "c3c-plan/1", "status": "solved", "domain": "quadruped", "problem": "yard",
            "contracts": [], "seed": 7, "stats": {"expanded": 12},
            "initial": state([1.0, 3.0, 0.0], "floor", None, cart0),
            "steps": [
                step("move", json!({"r": "rover"}), state([1.5, 3.0, 0.0], "floor", None, cart0)),
                step("grasp", json!({"r": "rover", "b": "cart"}),
                     state([2.18, 3.0, 0.0], "floor", Some("cart"), cart0)),
                step("push", json!({"r": "rover", "b": "cart"}),
                     state([6.0, 3.0, HALF_PI], "floor", Some("cart"), cart1)),
                step("release", json!({"r": "rover", "b": "cart"}),
                     state([6.0, 2.0, HALF_PI], "floor", None, cart1)),
                step("move", json!({"r": "rover"}), state([9.6, 1.5, 0.0], "floor", None, cart1)),
                step("jump", json!({"r": "rover", "from": "floor", "to": "shelf"}),
                     state([12.5, 1.5, 0.0], "shelf", None, cart1)),
            ]
        })
    }

    fn set(v: &mut Value, pointer: &str, new: Value) {
        *v.pointer_mut(pointer)
            .unwrap_or_else(|| panic!("no {pointer}")) = new;
    }

    /// Sets the cart's pose in the states of steps `from..` (numbered from 1).
    fn set_cart_from(plan: &mut Value, from: usize, pose: [f64; 3]) {
        let n = plan["steps"].as_array().unwrap().len();
        for k in from..=n {
            set(
                plan,
                &format!("/steps/{}/state/bodies/cart/pose", k - 1),
                json!(pose),
            );
        }
    }

    fn truncate(plan: &mut Value, n: usize) {
        plan["steps"].as_array_mut().unwrap().truncate(n);
    }

    fn messages(world: &Value, plan: &Value) -> Vec<String> {
        validate(world, plan).messages()
    }

    #[test]
    fn valid_plan_passes() {
        let report = validate(&world(), &plan());
        report.assert_valid();
        assert_eq!(report.steps, 6);
        assert!(report.unchecked_actions.is_empty());
        assert!(report.to_string().contains("without violations"));
    }

    #[test]
    fn jump_too_high() {
        let mut p = plan();
        set(&mut p, "/steps/4/state/robot/pose", json!([9.6, 5.5, 0.0]));
        set(&mut p, "/steps/5/state/robot/pose", json!([12.5, 5.5, 0.0]));
        set(&mut p, "/steps/5/state/robot/on", json!("loft"));
        let report = validate(&world(), &p);
        assert_eq!(
            report.messages(),
            [
                "step 6 `jump`: height difference 2.200 exceeds max_jump_height 1.000 \
              (from `floor` at z 0.000 to `loft` at z 2.200)"
            ]
        );
        let v = &report.violations[0];
        assert_eq!((v.step, v.action.as_str()), (Some(6), "jump"));
    }

    #[test]
    fn jump_too_far() {
        let mut p = plan();
        set(&mut p, "/steps/5/state/robot/pose", json!([14.0, 1.5, 0.0]));
        assert_eq!(
            messages(&world(), &p),
            ["step 6 `jump`: jump distance 4.400 exceeds max_jump_distance 3.000"]
        );
    }

    #[test]
    fn jump_while_holding_and_without_changing_support() {
        let mut p = plan();
        truncate(&mut p, 2);
        p["steps"].as_array_mut().unwrap().push(step(
            "jump",
            json!({}),
            state([2.18, 3.0, 0.0], "floor", Some("cart"), [3.0, 3.0, 0.0]),
        ));
        assert_eq!(
            messages(&world(), &p),
            [
                "step 3 `jump`: the robot must not hold anything while jumping, but holds `cart`",
                "step 3 `jump`: `jump` must change the robot's support, but it stays on `floor`",
            ]
        );
    }

    #[test]
    fn robot_overlapping_an_obstacle() {
        let mut p = plan();
        p["steps"].as_array_mut().unwrap().insert(
            4,
            step(
                "move",
                json!({}),
                state([5.0, 7.3, 0.0], "floor", None, [6.0, 3.82, HALF_PI]),
            ),
        );
        assert_eq!(
            messages(&world(), &p),
            ["step 5 `move`: robot overlaps `table` by 0.100"]
        );
    }

    #[test]
    fn robot_overlapping_the_held_body() {
        let mut p = plan();
        set(&mut p, "/steps/1/state/robot/pose", json!([2.3, 3.0, 0.0]));
        truncate(&mut p, 2);
        assert_eq!(
            messages(&world(), &p),
            ["step 2 `grasp`: robot overlaps `cart` by 0.100"]
        );
    }

    #[test]
    fn cart_pushed_non_rigidly() {
        let mut p = plan();
        set_cart_from(&mut p, 3, [6.2, 3.82, HALF_PI]);
        assert_eq!(
            messages(&world(), &p),
            ["step 3 `push`: `cart` does not move rigidly with the robot: its pose in the robot \
              frame changed from (0.820, 0.000, 0.000) to (0.820, -0.200, 0.000)"]
        );
    }

    #[test]
    fn cart_pushed_into_the_table() {
        let mut p = plan();
        set(
            &mut p,
            "/steps/2/state/robot/pose",
            json!([5.0, 6.5, HALF_PI]),
        );
        set(
            &mut p,
            "/steps/2/state/bodies/cart/pose",
            json!([5.0, 7.32, HALF_PI]),
        );
        truncate(&mut p, 3);
        assert_eq!(
            messages(&world(), &p),
            ["step 3 `push`: body `cart` overlaps `table` by 0.320"]
        );
    }

    #[test]
    fn body_teleporting() {
        let mut p = plan();
        set_cart_from(&mut p, 5, [1.0, 8.0, HALF_PI]);
        assert_eq!(
            messages(&world(), &p),
            [
                "step 5 `move`: body `cart` moved from (6.000, 3.820, 1.571) to \
              (1.000, 8.000, 1.571) but is not held"
            ]
        );
    }

    #[test]
    fn moving_while_holding() {
        let mut p = plan();
        set(&mut p, "/steps/2/action", json!("move"));
        assert_eq!(
            messages(&world(), &p),
            [
                "step 3 `move`: body `cart` moved from (3.000, 3.000, 0.000) to \
                 (6.000, 3.820, 1.571), but `move` moves no body",
                "step 3 `move`: `move` requires empty hands, but the robot holds `cart`",
            ]
        );
    }

    #[test]
    fn robot_off_its_support() {
        let mut p = plan();
        set(&mut p, "/steps/4/state/robot/pose", json!([9.9, 1.5, 0.0]));
        assert_eq!(
            messages(&world(), &p),
            ["step 5 `move`: robot (radius 0.300) extends 0.200 outside its support `floor`"]
        );
    }

    #[test]
    fn body_off_its_support() {
        let mut p = plan();
        set(&mut p, "/steps/2/state/robot/pose", json!([9.0, 3.0, 0.0]));
        set(
            &mut p,
            "/steps/2/state/bodies/cart/pose",
            json!([9.82, 3.0, 0.0]),
        );
        truncate(&mut p, 3);
        assert_eq!(
            messages(&world(), &p),
            ["step 3 `push`: body `cart` extends 0.320 outside its support `floor`"]
        );
        // Turned by a quarter against the robot as well.
        set(
            &mut p,
            "/steps/2/state/bodies/cart/pose",
            json!([9.82, 3.0, -HALF_PI]),
        );
        assert_eq!(
            messages(&world(), &p),
            [
                "step 3 `push`: body `cart` extends 0.070 outside its support `floor`",
                "step 3 `push`: `cart` does not move rigidly with the robot: its pose in the \
                 robot frame changed from (0.820, 0.000, 0.000) to (0.820, 0.000, -1.571)",
            ]
        );
    }

    #[test]
    fn grasp_from_too_far() {
        let mut p = plan();
        set(&mut p, "/steps/1/state/robot/pose", json!([2.0, 3.0, 0.0]));
        truncate(&mut p, 2);
        assert_eq!(
            messages(&world(), &p),
            ["step 2 `grasp`: the robot is 0.200 from `cart`, beyond the grip distance 0.050"]
        );
    }

    #[test]
    fn arguments_naming_another_body() {
        let mut w = world();
        w["bodies"].as_array_mut().unwrap().push(json!(
            {"name": "crate", "role": "movable", "z": 0.3, "on": "floor", "pose": [8.0, 8.0, 0.0],
             "polygon": [[-0.2, -0.2], [0.2, -0.2], [0.2, 0.2], [-0.2, 0.2]]}
        ));
        let mut p = plan();
        let crate_ = json!({"pose": [8.0, 8.0, 0.0], "on": "floor"});
        p["initial"]["bodies"]["crate"] = crate_.clone();
        for k in 0..6 {
            p["steps"][k]["state"]["bodies"]["crate"] = crate_.clone();
        }
        set(&mut p, "/steps/1/args/b", json!("crate"));
        assert_eq!(
            messages(&w, &p),
            ["step 2 `grasp`: the arguments name `crate` but the held body is `cart`"]
        );
    }

    #[test]
    fn malformed_plan_field() {
        let mut p = plan();
        set(&mut p, "/steps/2/state/bodies/cart/pose", json!("oops"));
        assert_eq!(
            messages(&world(), &p),
            [
                "step 3 `push`: `state.bodies.cart.pose`: expected [x, y, theta] (3 numbers), \
              got \"oops\""
            ]
        );
    }

    #[test]
    fn malformed_world_field() {
        let mut w = world();
        set(&mut w, "/robot/radius", json!("big"));
        let report = validate(&w, &plan());
        assert_eq!(
            report.messages(),
            ["world: `robot.radius`: expected a number, got \"big\""]
        );
        assert_eq!(report.steps, 6);
        let mut w = world();
        set(
            &mut w,
            "/bodies/4/polygon",
            json!([[0, 0], [1, 1], [0, 1], [1, 0]]),
        );
        let msgs = messages(&w, &plan());
        assert_eq!(msgs.len(), 1);
        assert!(
            msgs[0].starts_with("world: `bodies.cart.polygon`: not a simple polygon"),
            "{msgs:?}"
        );
    }

    #[test]
    fn garbage_never_panics() {
        let w = world();
        for (world, plan) in [
            (json!(null), json!(null)),
            (json!([1, 2]), plan()),
            (w.clone(), json!(42)),
            (w.clone(), json!({})),
            (w.clone(), json!({"steps": 5, "initial": []})),
            (
                w.clone(),
                json!({"steps": [null, {"action": 3, "state": {"robot": 1}}]}),
            ),
            (
                json!({"robot": {}, "bodies": [1, {"polygon": "x"}]}),
                plan(),
            ),
        ] {
            let report = validate(&world, &plan);
            assert!(!report.is_valid(), "{world} / {plan}");
        }
        let mut p = plan();
        set(
            &mut p,
            "/steps/3",
            json!({"action": "release", "args": [1], "state": {}}),
        );
        let msgs = messages(&w, &p);
        assert_eq!(
            msgs,
            [
                "step 4 `release`: `args`: expected an object, got [1]",
                "step 4 `release`: `state.robot`: expected an object, got nothing",
                "step 4 `release`: `state.bodies`: expected an object, got nothing",
            ]
        );
    }

    #[test]
    fn plan_level_checks() {
        let mut p = plan();
        set(&mut p, "/status", json!("unsolvable"));
        set(&mut p, "/problem", json!("garden"));
        set(&mut p, "/format", json!("c3c-plan/2"));
        assert_eq!(
            messages(&world(), &p),
            [
                "plan: `format`: expected \"c3c-plan/1\", got \"c3c-plan/2\"",
                "plan: status is `unsolvable`, not `solved`",
                "plan: the plan is for problem `garden`, but the world is problem `yard`",
            ]
        );
    }

    #[test]
    fn initial_state_must_agree_with_the_world() {
        let mut w = world();
        set(&mut w, "/robot/pose", json!([1.0, 4.0, 0.0]));
        assert_eq!(
            messages(&w, &plan()),
            [
                "initial state: robot starts at (1.000, 3.000, 0.000) but the world has it at \
              (1.000, 4.000, 0.000)"
            ]
        );
        let mut p = plan();
        set(&mut p, "/initial/bodies/cart/pose", json!([3.5, 3.0, 0.0]));
        let msgs = messages(&world(), &p);
        assert_eq!(
            msgs[0],
            "initial state: body `cart` starts at (3.500, 3.000, 0.000) but the world has it \
             at (3.000, 3.000, 0.000)"
        );
        let mut p = plan();
        p["initial"]["bodies"]
            .as_object_mut()
            .unwrap()
            .remove("cart");
        assert_eq!(
            messages(&world(), &p),
            ["initial state: movable body `cart` is missing from the state"]
        );
    }

    #[test]
    fn persistent_problems_are_reported_once() {
        let mut p = plan();
        // The robot starts overlapping nothing, then stays off its support for two moves.
        set(&mut p, "/steps/0/state/robot/pose", json!([0.1, 3.0, 0.0]));
        set(&mut p, "/steps/1/action", json!("wait"));
        set(
            &mut p,
            "/steps/1/state",
            state([0.1, 3.0, 0.0], "floor", None, [3.0, 3.0, 0.0]),
        );
        truncate(&mut p, 2);
        let report = validate(&world(), &p);
        assert_eq!(
            report.messages(),
            ["step 1 `move`: robot (radius 0.300) extends 0.200 outside its support `floor`"]
        );
        assert_eq!(report.unchecked_actions, ["wait"]);
    }

    #[test]
    fn unknown_actions_are_listed_and_checked_generically() {
        let mut p = plan();
        let cart1 = [6.0, 3.82, HALF_PI];
        let end = state([12.5, 1.5, 0.0], "shelf", None, cart1);
        let steps = p["steps"].as_array_mut().unwrap();
        steps.push(step("wave", json!({}), end.clone()));
        steps.push(step("wave", json!({}), end.clone()));
        steps.push(step("sit", json!({}), end));
        let report = validate(&world(), &p);
        report.assert_valid();
        assert_eq!(report.unchecked_actions, ["wave", "sit"]);
        assert!(report.to_string().contains("unchecked actions: wave, sit"));

        // A non-held body still must not move.
        let mut p = plan();
        set(&mut p, "/steps/5/action", json!("teleport"));
        set(
            &mut p,
            "/steps/5/state/bodies/cart/pose",
            json!([1.0, 1.0, 0.0]),
        );
        let report = validate(&world(), &p);
        assert_eq!(
            report.messages(),
            [
                "step 6 `teleport`: body `cart` moved from (6.000, 3.820, 1.571) to \
              (1.000, 1.000, 0.000) but is not held"
            ]
        );
        assert_eq!(report.unchecked_actions, ["teleport"]);
    }

    #[test]
    fn release_and_grasp_rules() {
        let mut p = plan();
        set(&mut p, "/steps/3/state/robot/holding", json!("cart"));
        set(
            &mut p,
            "/steps/3/state/bodies/cart/pose",
            json!([6.0, 2.82, HALF_PI]),
        );
        truncate(&mut p, 4);
        assert_eq!(
            messages(&world(), &p),
            [
                "step 4 `release`: body `cart` moved from (6.000, 3.820, 1.571) to \
                 (6.000, 2.820, 1.571), but `release` moves no body",
                "step 4 `release`: the robot still holds `cart` after `release`",
            ]
        );
        let mut p = plan();
        set(&mut p, "/steps/1/state/robot/holding", json!(null));
        truncate(&mut p, 2);
        assert_eq!(
            messages(&world(), &p),
            ["step 2 `grasp`: the robot holds nothing after `grasp`"]
        );
    }

    #[test]
    fn goal_helpers() {
        let (w, p) = (world(), plan());
        assert!(robot_on(&p, "shelf"));
        assert!(!robot_on(&p, "floor"));
        assert!(body_inside(&w, &p, "cart", &square(5.75, 3.32, 6.25, 4.32)));
        assert!(body_inside(&w, &p, "cart", &square(5.0, 3.0, 7.0, 5.0)));
        assert!(!body_inside(&w, &p, "cart", &square(5.0, 3.0, 7.0, 4.0)));
        assert!(body_inside(&w, &p, "table", &square(4.0, 7.0, 6.0, 9.0)));
        assert!(!body_inside(
            &w,
            &p,
            "nothing",
            &square(0.0, 0.0, 10.0, 10.0)
        ));
        assert!(!body_inside(
            &json!(null),
            &p,
            "cart",
            &square(0.0, 0.0, 10.0, 10.0)
        ));
        let state = final_state(&p).unwrap();
        assert_eq!(state.robot.holding, None);
        assert_eq!(state.bodies["cart"].on, "floor");
    }

    #[test]
    fn world_reading() {
        let w = World::from_json(&world()).unwrap();
        assert_eq!(w.problem, "yard");
        assert_eq!(w.robot.name, "rover");
        assert_eq!(w.robot.on.as_deref(), Some("floor"));
        assert!(w.is_movable("cart"));
        assert!(!w.is_movable("table"));
        assert_eq!(w.movable().count(), 1);
        let mut bad = world();
        set(&mut bad, "/bodies/3/on", json!("roof"));
        set(&mut bad, "/bodies/0/on", json!("shelf"));
        set(&mut bad, "/bodies/2/name", json!("shelf"));
        assert_eq!(
            World::from_json(&bad).unwrap_err(),
            [
                "body name `shelf` is used twice",
                "`bodies.floor.on`: a surface stands on nothing, but it names `shelf`",
                "`bodies.table.on`: `roof` is not a body of the world",
            ]
        );
    }

    #[test]
    fn poses() {
        let p = Pose {
            x: 1.0,
            y: 2.0,
            theta: HALF_PI,
        };
        let q = p.apply([1.0, 0.0]);
        assert!((q[0] - 1.0).abs() < 1e-12 && (q[1] - 3.0).abs() < 1e-12);
        let rel = p.relative(&Pose {
            x: 1.0,
            y: 3.0,
            theta: PI,
        });
        assert!(rel.same_as(&Pose {
            x: 1.0,
            y: 0.0,
            theta: HALF_PI
        }));
        assert!(Pose {
            x: 0.0,
            y: 0.0,
            theta: PI
        }
        .same_as(&Pose {
            x: 0.0,
            y: 0.0,
            theta: -PI
        }));
        assert!(Pose {
            x: 0.0,
            y: 0.0,
            theta: 0.0
        }
        .same_as(&Pose {
            x: 0.0,
            y: 0.0,
            theta: TAU
        }));
        assert!((angle_diff(0.1, TAU - 0.1) - 0.2).abs() < 1e-12);
        assert_eq!(num(-1e-9), "0.000");
        assert_eq!(num(-0.2), "-0.200");
    }

    #[test]
    fn disk_tests_are_exact() {
        let s = Shape::new(square(0.0, 0.0, 1.0, 1.0));
        // Tangent from inside and from outside: zero.
        assert!(disk_excess_outside([0.5, 0.5], 0.5, &s).abs() < 1e-12);
        assert!(disk_penetration([1.5, 0.5], 0.5, &s).abs() < 1e-12);
        // Near a corner the exact distance counts, not the bounding box.
        let gap = disk_gap([1.3, 1.4], 0.4, &s);
        assert!((gap - 0.1).abs() < 1e-12, "{gap}");
        assert!((disk_penetration([0.5, 0.9], 0.3, &s) - 0.4).abs() < 1e-12);
        assert!((disk_excess_outside([0.5, 0.9], 0.3, &s) - 0.2).abs() < 1e-12);
    }

    #[test]
    fn polygon_containment() {
        let b = Shape::new(square(0.0, 0.0, 4.0, 4.0));
        // Flush against two sides, and a hair (below TOL) outside.
        assert_eq!(
            polygon_excess_outside(&Shape::new(square(0.0, 0.0, 1.0, 4.0)), &b, TOL),
            0.0
        );
        let hair = Shape::new(square(-1e-7, 1.0, 1.0, 2.0));
        assert_eq!(polygon_excess_outside(&hair, &b, TOL), 0.0);
        let out = polygon_excess_outside(&Shape::new(square(-1e-4, 1.0, 1.0, 2.0)), &b, TOL);
        assert!((out - 1e-4).abs() < 1e-9, "{out}");
        // Entirely outside, and larger than the support.
        assert!(polygon_excess_outside(&Shape::new(square(5.0, 5.0, 6.0, 6.0)), &b, TOL) > 1.0);
        assert!(polygon_excess_outside(&Shape::new(square(-1.0, -1.0, 5.0, 5.0)), &b, TOL) > 0.9);
        // Rotated square touching all four sides of a diamond.
        let diamond = Shape::new(vec![[0.0, -1.0], [1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]]);
        let pose = Pose {
            x: 0.0,
            y: 0.0,
            theta: PI / 4.0,
        };
        let h = 0.5_f64.sqrt() / 2.0;
        let rotated = Shape::new(
            square(-h, -h, h, h)
                .into_iter()
                .map(|p| pose.apply(p))
                .collect(),
        );
        assert_eq!(polygon_excess_outside(&rotated, &diamond, TOL), 0.0);
        // Non-convex support: all vertices inside, but an edge crosses the notch.
        let l_shape = Shape::new(vec![
            [0.0, 0.0],
            [4.0, 0.0],
            [4.0, 1.0],
            [1.0, 1.0],
            [1.0, 4.0],
            [0.0, 4.0],
        ]);
        let tri = Shape::new(vec![[0.5, 3.5], [0.5, 0.5], [3.5, 0.5]]);
        let out = polygon_excess_outside(&tri, &l_shape, TOL);
        assert!((out - 1.0).abs() < 1e-9, "{out}");
        let ok = Shape::new(vec![[0.5, 3.5], [0.5, 0.5], [0.9, 0.5]]);
        assert_eq!(polygon_excess_outside(&ok, &l_shape, TOL), 0.0);
    }

    #[test]
    fn polygon_clearance() {
        let a = Shape::new(square(0.0, 0.0, 1.0, 1.0));
        // Sharing an edge, sharing a corner, and overlapping by less than TOL: clear.
        assert_eq!(
            polygon_penetration(&a, &Shape::new(square(1.0, 0.0, 2.0, 1.0)), TOL),
            0.0
        );
        assert_eq!(
            polygon_penetration(&a, &Shape::new(square(1.0, 1.0, 2.0, 2.0)), TOL),
            0.0
        );
        let hair = Shape::new(square(1.0 - 1e-7, 0.2, 2.0, 0.8));
        assert_eq!(polygon_penetration(&a, &hair, TOL), 0.0);
        // Real overlaps.
        let d = polygon_penetration(&a, &Shape::new(square(0.9, 0.2, 2.0, 0.8)), TOL);
        assert!((d - 0.1).abs() < 1e-9, "{d}");
        assert!(polygon_penetration(&a, &a.clone(), TOL) > 0.4);
        let inner = Shape::new(square(0.25, 0.25, 0.75, 0.75));
        assert!((polygon_penetration(&a, &inner, TOL) - 0.25).abs() < 1e-9);
        let plus = Shape::new(square(0.4, -1.0, 0.6, 2.0));
        assert!(polygon_penetration(&a, &plus, TOL) > 0.09);
        let far = Shape::new(square(3.0, 3.0, 4.0, 4.0));
        assert_eq!(polygon_penetration(&a, &far, TOL), 0.0);
    }
}
