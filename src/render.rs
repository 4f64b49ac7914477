//! `c3c render`: the world of a problem seen from above, as SVG (and PNG through resvg).
//!
//! What is drawn, bottom to top: surfaces shaded by height; the robot's freespace components
//! on its support (the global contract's view) or, with local contracts, the straight sweeps
//! of the plan's walks; regions (those a goal names highlighted); static and movable bodies
//! (movables hatched); a plan as numbered steps (walks as arrows, pushes with the object's
//! swept outline, jumps as arcs, grasps and releases as small diamonds); the robot with its
//! radius and heading; labels; a legend with the heights.
//!
//! What a step does is read off the states before and after it (support changed: a jump; a
//! body moved: a push; holding changed: a grasp or release; else a walk), so the steps of any
//! domain are drawn. In global mode a walk follows a shortest route inside its freespace
//! component (the global contract only promises that one exists); in local mode walks are
//! straight, and sweeps that are not clear are marked.
//!
//! Geometry is written in world coordinates inside one group whose transform flips the y
//! axis (the world's y points up); labels are placed in page pixels so that text stays
//! upright. A plan is read from its `c3c-plan/1` JSON (see `docs/formats.md`) and checked
//! against the instance: a plan for another problem, or naming bodies the problem does not
//! have, is an error, never a panic.

use crate::compile::{Config, Instance};
use crate::contracts::{Mode, Providers};
use crate::geometry::hull::convex_hull;
use crate::geometry::{Point, Polygon, Pose, SweepWorld, Vec2};
use crate::model::world::Role;
use crate::model::{Cond, Term};
use serde_json::Value as Json;
use std::fmt::Write as _;
use svg::node::element::{
    Circle, Definitions, Element, Group, Line, Marker, Path, Pattern, Rectangle,
};
use svg::{Document, Node as _};

/// The font every label uses; [`svg_to_png`] loads only this one (embedded), so that the PNG
/// does not depend on the fonts of the machine.
pub const FONT_FAMILY: &str = "DejaVu Sans";
static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// Largest coordinate (or angle) accepted in a plan.
pub const MAX_COORDINATE: f64 = 1e6;

/// Largest PNG side, in pixels.
pub const MAX_PNG_SIDE: u32 = 16384;

/// How to render.
#[derive(Clone, Debug)]
pub struct RenderOptions {
    /// The contracts' view: `Global` draws the freespace components of the robot's support,
    /// `Local` the straight-line sweeps of the plan's walks. `None`: the plan's mode, else
    /// global.
    pub contracts: Option<Mode>,
    /// Draw the plan's final state: bodies and robot at their final poses, solid, with the
    /// initial poses ghosted. Without a plan this is the initial state.
    pub final_state: bool,
    /// Width of the world's drawing, in pixels (the legend comes beside it).
    pub width: f64,
    /// An executed run drawn over the world (`c3c run --render`).
    pub overlay: Option<Overlay>,
}

/// What `c3c run` draws over the world: the robot's trajectory, the unknown obstacles (sensed
/// ones filled), and where the run replanned.
#[derive(Clone, Debug, Default)]
pub struct Overlay {
    /// Trajectory pieces: points and whether the robot was pushing.
    pub pieces: Vec<(Vec<Point>, bool)>,
    /// Unknown cylinders: centre, radius, sensed.
    pub unknown: Vec<(Point, f64, bool)>,
    /// Replans: where the robot was.
    pub replans: Vec<Point>,
    /// Collisions: where.
    pub collisions: Vec<Point>,
    /// The line under the title.
    pub subtitle: String,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            contracts: None,
            final_state: false,
            width: 800.0,
            overlay: None,
        }
    }
}

// ----------------------------------------------------------------------------- plan input

/// Reads a `c3c-plan/1` JSON file (only parsed here; checked against the instance by
/// [`render_svg`]).
pub fn read_plan(path: &std::path::Path) -> Result<Json, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read plan `{}`: {e}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("`{}` is not JSON: {e}", path.display()))
}

/// One step of a plan, as the configurations before and after it.
struct Step {
    action: String,
    before: Config,
    after: Config,
}

/// A plan read and checked against the instance.
struct PlanView {
    steps: Vec<Step>,
    mode: Option<Mode>,
    status: String,
    validated: bool,
    cost: Option<f64>,
}

fn pose_of(v: &Json, at: &str) -> Result<Pose, String> {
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

fn str_of<'a>(v: &'a Json, at: &str) -> Result<&'a str, String> {
    v.as_str()
        .ok_or_else(|| format!("plan: `{at}` is not a string"))
}

/// The body named `name`, or an error naming the problem.
fn body_named(inst: &Instance, name: &str, at: &str) -> Result<usize, String> {
    inst.problem.world.body_index(name).ok_or_else(|| {
        format!(
            "plan: `{at}` names body `{name}`, which problem `{}` does not have",
            inst.problem.name
        )
    })
}

/// A `state` object of the plan, as a configuration (bodies it does not list keep their
/// poses in `base`).
fn state_config(inst: &Instance, v: &Json, base: &Config, at: &str) -> Result<Config, String> {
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

fn pose_close(a: &Pose, b: &Pose) -> bool {
    let da = crate::geometry::normalize_angle(a.theta - b.theta).abs();
    a.distance_xy(b) <= 1e-4 && da <= 1e-4
}

fn read_plan_view(inst: &Instance, plan: &Json) -> Result<PlanView, String> {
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

// ------------------------------------------------------------------------------ routes

/// The point halfway along a polyline.
fn halfway(pts: &[Point]) -> Point {
    let total: f64 = pts.windows(2).map(|w| w[0].dist(w[1])).sum();
    let mut left = total / 2.0;
    for w in pts.windows(2) {
        let l = w[0].dist(w[1]);
        if l >= left && l > 0.0 {
            let t = left / l;
            return [
                w[0][0] + t * (w[1][0] - w[0][0]),
                w[0][1] + t * (w[1][1] - w[0][1]),
            ];
        }
        left -= l;
    }
    pts.last().copied().unwrap_or([0.0, 0.0])
}

// ------------------------------------------------------------------------------ drawing

/// A number for SVG attributes: at most 4 decimals, no trailing zeros.
fn n(x: f64) -> String {
    let s = format!("{x:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    match s {
        "-0" | "" => "0".into(),
        _ => s.into(),
    }
}

fn ring_path(points: &[Point], out: &mut String) {
    for (k, p) in points.iter().enumerate() {
        let _ = write!(
            out,
            "{}{} {} ",
            if k == 0 { "M" } else { "L" },
            n(p[0]),
            n(p[1])
        );
    }
    if !points.is_empty() {
        out.push_str("Z ");
    }
}

/// An open polyline as SVG path data (`M x y L x y ...`).
fn polyline_path(points: &[Point]) -> String {
    let mut d = String::new();
    for (i, p) in points.iter().enumerate() {
        let _ = write!(
            d,
            "{}{} {} ",
            if i == 0 { "M" } else { "L" },
            n(p[0]),
            n(p[1])
        );
    }
    d.trim_end().to_string()
}

fn poly_path(points: &[Point]) -> String {
    let mut d = String::new();
    ring_path(points, &mut d);
    d.trim_end().to_string()
}

/// Interpolated colour of a height: light sand (lowest) to slate blue (highest).
fn height_color(z: f64, zmin: f64, zmax: f64) -> String {
    const STOPS: [[f64; 3]; 5] = [
        [243.0, 240.0, 231.0],
        [221.0, 230.0, 200.0],
        [163.0, 201.0, 178.0],
        [108.0, 155.0, 170.0],
        [74.0, 101.0, 138.0],
    ];
    let t = if zmax - zmin > 1e-12 {
        ((z - zmin) / (zmax - zmin)).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (STOPS.len() - 1) as f64;
    let k = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - k as f64;
    let c: Vec<u8> = (0..3)
        .map(|i| (STOPS[k][i] + f * (STOPS[k + 1][i] - STOPS[k][i])).round() as u8)
        .collect();
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

const INK: &str = "#343a40";
const MOVABLE: &str = "#d9480f";
const ROBOT: &str = "#e03131";
const ROBOT_DARK: &str = "#a51111";
const GOAL_TEXT: &str = "#b35c00";
const MOVABLE_TEXT: &str = "#a33a08";
const GOAL: &str = "#f59f00";
const REGION: &str = "#2b8a3e";
const FREE: &str = "#1c7ed6";
const FREE_OTHER: &str = "#9c36b5";
const C_MOVE: &str = "#1971c2";
const C_PUSH: &str = "#e8590c";
const C_JUMP: &str = "#7048e8";
const C_HAND: &str = "#2f9e44";
const C_OTHER: &str = "#868e96";
const BLOCKED: &str = "#e03131";

#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    Move,
    Push,
    Jump,
    Grasp,
    Release,
    Other,
}

impl Kind {
    fn color(self) -> &'static str {
        match self {
            Kind::Move => C_MOVE,
            Kind::Push => C_PUSH,
            Kind::Jump => C_JUMP,
            Kind::Grasp | Kind::Release => C_HAND,
            Kind::Other => C_OTHER,
        }
    }
    fn marker(self) -> &'static str {
        match self {
            Kind::Move => "url(#arrow-move)",
            Kind::Push => "url(#arrow-push)",
            Kind::Jump => "url(#arrow-jump)",
            Kind::Grasp | Kind::Release => "url(#arrow-hand)",
            Kind::Other => "url(#arrow-other)",
        }
    }
}

/// Bodies whose pose changed between two configurations.
fn moved_bodies(a: &Config, b: &Config) -> Vec<usize> {
    (0..a.poses.len())
        .filter(|i| !pose_close(&a.poses[*i], &b.poses[*i]))
        .collect()
}

/// What a step does, read off the configurations (so any domain's actions are drawn).
fn kind_of(s: &Step) -> Kind {
    if s.before.robot_on != s.after.robot_on {
        Kind::Jump
    } else if !moved_bodies(&s.before, &s.after).is_empty() {
        Kind::Push
    } else if s.before.holding.is_none() && s.after.holding.is_some() {
        Kind::Grasp
    } else if s.before.holding.is_some() && s.after.holding.is_none() {
        Kind::Release
    } else if s.before.robot.distance_xy(&s.after.robot) > 1e-6 {
        Kind::Move
    } else {
        Kind::Other
    }
}

fn kind_label(k: Kind) -> &'static str {
    match k {
        Kind::Move => "walk",
        Kind::Push => "push",
        Kind::Jump => "jump",
        Kind::Grasp => "grasp",
        Kind::Release => "release",
        Kind::Other => "other",
    }
}

/// World to page mapping.
struct View {
    scale: f64,
    x0: f64,
    y1: f64,
    left: f64,
    top: f64,
    width: f64,
    height: f64,
}

impl View {
    fn px(&self, p: Point) -> (f64, f64) {
        (
            self.left + (p[0] - self.x0) * self.scale,
            self.top + (self.y1 - p[1]) * self.scale,
        )
    }
    /// World length of `px` pixels.
    fn u(&self, px: f64) -> f64 {
        px / self.scale
    }
    fn transform(&self) -> String {
        format!(
            "matrix({} 0 0 {} {} {})",
            n(self.scale),
            n(-self.scale),
            n(self.left - self.x0 * self.scale),
            n(self.top + self.y1 * self.scale)
        )
    }
}

/// How a label looks.
struct Style {
    fill: &'static str,
    bold: bool,
    class: &'static str,
}

/// Greedy label placement: each label takes the first free spot around its anchor.
struct Labels {
    boxes: Vec<[f64; 4]>,
    group: Group,
    area: [f64; 4],
}

fn overlaps(a: &[f64; 4], b: &[f64; 4]) -> bool {
    a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]
}

impl Labels {
    fn spot(&self, x: f64, y: f64, w: f64, h: f64) -> (f64, f64) {
        const DIRS: [(f64, f64); 8] = [
            (0.0, -1.0),
            (0.0, 1.0),
            (1.0, 0.0),
            (-1.0, 0.0),
            (0.7, -0.7),
            (-0.7, -0.7),
            (0.7, 0.7),
            (-0.7, 0.7),
        ];
        let fits = |cx: f64, cy: f64| {
            let b = [cx - w / 2.0, cy - h / 2.0, cx + w / 2.0, cy + h / 2.0];
            b[0] >= self.area[0]
                && b[2] <= self.area[2]
                && b[1] >= self.area[1]
                && b[3] <= self.area[3]
                && !self.boxes.iter().any(|o| overlaps(o, &b))
        };
        if fits(x, y) {
            return (x, y);
        }
        for ring in 1..=6 {
            let r = ring as f64 * (h * 0.8).max(8.0);
            for (dx, dy) in DIRS {
                let (cx, cy) = (x + dx * r * (w / h).clamp(1.0, 2.5), y + dy * r);
                if fits(cx, cy) {
                    return (cx, cy);
                }
            }
        }
        (x, y)
    }

    fn reserve(&mut self, cx: f64, cy: f64, w: f64, h: f64) {
        self.boxes
            .push([cx - w / 2.0, cy - h / 2.0, cx + w / 2.0, cy + h / 2.0]);
    }

    /// A text label centred near (x, y) (page pixels).
    fn text(&mut self, x: f64, y: f64, content: &str, style: &Style) {
        let size = LABEL_SIZE;
        let w = 0.62 * size * content.chars().count() as f64 + 4.0;
        let h = size * 1.2;
        let (cx, cy) = self.spot(x, y, w, h);
        self.reserve(cx, cy, w, h);
        let mut t = text(content)
            .set("x", n(cx))
            .set("y", n(cy + 0.36 * size))
            .set("font-size", n(size))
            .set("fill", style.fill)
            .set("class", style.class);
        if style.bold {
            t = t.set("font-weight", "bold");
        }
        self.group.append(t);
    }

    /// A numbered step badge near (x, y).
    fn badge(&mut self, x: f64, y: f64, number: usize, color: &str) {
        let label = number.to_string();
        let r = if label.len() > 2 { 10.5 } else { 9.0 };
        let (cx, cy) = self.spot(x, y, 2.0 * r + 2.0, 2.0 * r + 2.0);
        self.reserve(cx, cy, 2.0 * r + 2.0, 2.0 * r + 2.0);
        let g = Group::new()
            .set("class", "step")
            .add(
                Circle::new()
                    .set("cx", n(cx))
                    .set("cy", n(cy))
                    .set("r", n(r))
                    .set("fill", color)
                    .set("stroke", "white")
                    .set("stroke-width", 1.5)
                    .set("paint-order", "normal"),
            )
            .add(
                text(label)
                    .set("x", n(cx))
                    .set("y", n(cy + 3.8))
                    .set("font-size", 10.5)
                    .set("font-weight", "bold")
                    .set("fill", "white")
                    .set("stroke", "none")
                    .set("class", "step-label"),
            );
        self.group.append(g);
    }
}

/// A `<text>` element written on one line (the `svg` crate's own `Text` puts its content on
/// lines of its own).
struct TextEl(Element);

impl TextEl {
    fn set<V: Into<svg::node::Value>>(mut self, name: &str, value: V) -> TextEl {
        self.0.assign(name, value);
        self
    }
}

impl From<TextEl> for Box<dyn svg::Node> {
    fn from(t: TextEl) -> Self {
        Box::new(t.0)
    }
}

fn text(content: impl Into<String>) -> TextEl {
    let mut e = Element::new("text");
    e.append(svg::node::Text::new(content));
    TextEl(e)
}

fn path(d: String) -> Path {
    Path::new().set("d", d)
}

fn arrow_marker(id: &str, color: &str) -> Marker {
    Marker::new()
        .set("id", id)
        .set("viewBox", "0 0 10 10")
        .set("refX", 8)
        .set("refY", 5)
        .set("markerWidth", 4.5)
        .set("markerHeight", 4.5)
        .set("orient", "auto")
        .set("markerUnits", "strokeWidth")
        .add(path("M0 0 L10 5 L0 10 L2.5 5 Z".into()).set("fill", color))
}

/// Objects (bodies and regions) a goal condition names, as world object ids.
fn goal_objects(inst: &Instance) -> Vec<usize> {
    fn visit(t: &Term, out: &mut Vec<usize>) {
        match t {
            Term::Object(o) => out.push(*o),
            Term::Var(_, args) | Term::Func(_, args) => {
                for a in args {
                    visit(a, out);
                }
            }
            _ => {}
        }
    }
    let mut out = vec![];
    for g in inst.goal() {
        let terms: Vec<&Term> = match &g.cond {
            Cond::Eq(a, b) | Cond::Neq(a, b) => vec![a, b],
            Cond::Contract(_, args) => args.iter().collect(),
        };
        for t in terms {
            visit(t, &mut out);
        }
    }
    out
}

fn fp(inst: &Instance, cfg: &Config, b: usize) -> Polygon {
    inst.problem.world.bodies[b]
        .polygon
        .transformed(&cfg.poses[b])
}

/// Where the robot's disk touches a body: the point of the disk's boundary towards it.
fn contact_point(inst: &Instance, cfg: &Config, b: usize) -> Point {
    let c = fp(inst, cfg, b).centroid();
    let (x, y) = (cfg.robot.x, cfg.robot.y);
    let (dx, dy) = (c[0] - x, c[1] - y);
    let d = (dx * dx + dy * dy).sqrt().max(1e-12);
    let r = inst.problem.world.robot.radius;
    [x + dx / d * r, y + dy / d * r]
}

fn short_list(names: &[&str], max_chars: usize) -> String {
    let mut out = String::new();
    for (k, name) in names.iter().enumerate() {
        let more = names.len() - k;
        let sep = if k == 0 { "" } else { ", " };
        if out.len() + sep.len() + name.len() > max_chars && k > 0 {
            let _ = write!(out, " +{more}");
            return out;
        }
        out.push_str(sep);
        out.push_str(name);
    }
    out
}

fn truncate(s: &str, max: usize) -> String {
    if s.chars().count() <= max {
        s.to_string()
    } else {
        let t: String = s.chars().take(max.saturating_sub(1)).collect();
        format!("{t}…")
    }
}

fn dashed(px_on: f64, px_off: f64, v: &View) -> String {
    format!("{} {}", n(v.u(px_on)), n(v.u(px_off)))
}

/// Label sizes, page pixels.
const LABEL_SIZE: f64 = 12.0;
const LEGEND_SIZE: f64 = 12.0;
const LEGEND_W: f64 = 290.0;
const ROW: f64 = 21.0;

/// Everything a rendering needs, computed once.
struct Scene<'a> {
    inst: &'a Instance,
    plan: Option<PlanView>,
    mode: Mode,
    init: Config,
    /// The configuration drawn solid: the initial one, or the plan's last with `final_state`.
    shown: Config,
    /// The plan's last configuration, if it has steps.
    last: Option<Config>,
    is_final: bool,
    view: View,
    zmin: f64,
    zmax: f64,
    goal_objs: Vec<usize>,
    providers: Providers<'a>,
    /// Body indices, lowest top first.
    order: Vec<usize>,
    overlay: Option<Overlay>,
}

/// A drawn step: where its number goes, the number and the kind.
struct Badge {
    at: Point,
    number: usize,
    kind: Kind,
}

impl<'a> Scene<'a> {
    fn new(inst: &'a Instance, plan: Option<PlanView>, opts: &RenderOptions) -> Scene<'a> {
        let w = &inst.problem.world;
        let mode = opts
            .contracts
            .or(plan.as_ref().and_then(|p| p.mode))
            .unwrap_or(Mode::Global);
        let init = inst.config(&inst.init);
        let last = plan
            .as_ref()
            .and_then(|p| p.steps.last())
            .map(|s| s.after.clone());
        let is_final = opts.final_state && last.is_some();
        let shown = match (&last, is_final) {
            (Some(c), true) => c.clone(),
            _ => init.clone(),
        };
        let radius = w.robot.radius;

        // The extent of everything drawn.
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        let mut grow = |p: Point| {
            if p[0].is_finite() && p[1].is_finite() {
                for k in 0..2 {
                    lo[k] = lo[k].min(p[k]);
                    hi[k] = hi[k].max(p[k]);
                }
            }
        };
        let mut configs: Vec<&Config> = vec![&init];
        if let Some(p) = &plan {
            configs.extend(p.steps.iter().map(|s| &s.after));
        }
        for c in &configs {
            for b in 0..w.bodies.len() {
                for p in fp(inst, c, b).points {
                    grow(p);
                }
            }
            grow([c.robot.x - radius, c.robot.y - radius]);
            grow([c.robot.x + radius, c.robot.y + radius]);
        }
        for r in &w.regions {
            for p in &r.polygon.points {
                grow(*p);
            }
        }
        if let Some(o) = &opts.overlay {
            for (pts, _) in &o.pieces {
                for p in pts {
                    grow(*p);
                }
            }
            for (c, r, _) in &o.unknown {
                grow([c[0] - r, c[1] - r]);
                grow([c[0] + r, c[1] + r]);
            }
        }
        if !(lo[0].is_finite() && hi[0].is_finite() && lo[1].is_finite() && hi[1].is_finite()) {
            lo = [0.0, 0.0];
            hi = [1.0, 1.0];
        }
        let pad = 0.02 * (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-3);
        let (bw, bh) = (hi[0] - lo[0] + 2.0 * pad, hi[1] - lo[1] + 2.0 * pad);
        let width = if opts.width.is_finite() && opts.width >= 100.0 {
            opts.width.min(8000.0)
        } else {
            800.0
        };
        let scale = (width / bw).min(1.1 * width / bh);
        let view = View {
            scale,
            x0: lo[0] - pad,
            y1: hi[1] + pad,
            left: 20.0,
            top: 72.0,
            width: bw * scale,
            height: bh * scale,
        };
        let zmin = w.bodies.iter().map(|b| b.z).fold(f64::INFINITY, f64::min);
        let zmax = w
            .bodies
            .iter()
            .map(|b| b.z)
            .fold(f64::NEG_INFINITY, f64::max);
        let mut order: Vec<usize> = (0..w.bodies.len()).collect();
        order.sort_by(|a, b| w.bodies[*a].z.total_cmp(&w.bodies[*b].z));
        Scene {
            inst,
            plan,
            mode,
            init,
            shown,
            last,
            is_final,
            view,
            zmin,
            zmax,
            goal_objs: goal_objects(inst),
            providers: Providers::new(w, Mode::Global),
            order,
            overlay: opts.overlay.clone(),
        }
    }

    fn world(&self) -> &'a crate::model::world::World {
        &self.inst.problem.world
    }
    fn u(&self, px: f64) -> f64 {
        self.view.u(px)
    }
    fn steps(&self) -> &[Step] {
        self.plan
            .as_ref()
            .map(|p| p.steps.as_slice())
            .unwrap_or(&[])
    }
    fn z_color(&self, z: f64) -> String {
        height_color(z, self.zmin, self.zmax)
    }
    fn goal_body(&self, b: usize) -> bool {
        self.goal_objs.contains(&self.world().object_of_body(b))
    }
    fn goal_region(&self, r: usize) -> bool {
        self.goal_objs
            .contains(&(1 + self.world().bodies.len() + r))
    }

    fn defs(&self) -> Definitions {
        Definitions::new()
            .add(arrow_marker("arrow-move", C_MOVE))
            .add(arrow_marker("arrow-push", C_PUSH))
            .add(arrow_marker("arrow-jump", C_JUMP))
            .add(arrow_marker("arrow-hand", C_HAND))
            .add(arrow_marker("arrow-other", C_OTHER))
            .add(
                Pattern::new()
                    .set("id", "hatch")
                    .set("patternUnits", "userSpaceOnUse")
                    .set("width", n(self.u(7.0)))
                    .set("height", n(self.u(7.0)))
                    .set("patternTransform", "rotate(45)")
                    .add(
                        Rectangle::new()
                            .set("x", 0)
                            .set("y", 0)
                            .set("width", n(self.u(2.2)))
                            .set("height", n(self.u(7.0)))
                            .set("fill", MOVABLE)
                            .set("fill-opacity", 0.28),
                    ),
            )
    }

    fn surfaces(&self, g: &mut Group) {
        let w = self.world();
        for &b in self
            .order
            .iter()
            .filter(|b| w.bodies[**b].role == Role::Surface)
        {
            g.append(
                path(poly_path(&fp(self.inst, &self.shown, b).points))
                    .set("class", "surface")
                    .set("fill", self.z_color(w.bodies[b].z))
                    .set("stroke", INK)
                    .set("stroke-width", n(self.u(1.5))),
            );
        }
    }

    /// The freespace components of the robot's support (global) or the straight sweeps of the
    /// plan's walks (local). Returns a note for the legend.
    fn contracts_view(&self, g: &mut Group) -> String {
        let w = self.world();
        let radius = w.robot.radius;
        if self.mode == Mode::Global {
            let support = self.shown.robot_on;
            let free = self.providers.freespace(&self.shown, support, radius, &[]);
            let comps = free.components();
            let mine = free.component_of(self.shown.robot.xy(), crate::contracts::COMPONENT_TOL);
            let mut fg = Group::new().set("class", "freespace");
            for (k, c) in comps.iter().enumerate() {
                let mut d = String::new();
                let ext: Vec<Point> = c.exterior().coords().map(|p| [p.x, p.y]).collect();
                ring_path(&ext, &mut d);
                for hole in c.interiors() {
                    let h: Vec<Point> = hole.coords().map(|p| [p.x, p.y]).collect();
                    ring_path(&h, &mut d);
                }
                let own = Some(k) == mine;
                let color = if own { FREE } else { FREE_OTHER };
                fg.append(
                    path(d.trim_end().to_string())
                        .set("fill", color)
                        .set("fill-opacity", if own { 0.14 } else { 0.07 })
                        .set("fill-rule", "evenodd")
                        .set("stroke", color)
                        .set("stroke-opacity", 0.65)
                        .set("stroke-width", n(self.u(1.0)))
                        .set("stroke-dasharray", dashed(4.0, 3.0, &self.view)),
                );
            }
            g.append(fg);
            format!(
                "{} component{} on {}",
                comps.len(),
                if comps.len() == 1 { "" } else { "s" },
                w.bodies[support].name
            )
        } else {
            let mut sg = Group::new()
                .set("class", "sweeps")
                .set("stroke", FREE)
                .set("stroke-opacity", 0.16)
                .set("stroke-linecap", "round")
                .set("stroke-width", n(2.0 * radius))
                .set("fill", "none");
            let (mut count, mut blocked) = (0, 0);
            for s in self.steps() {
                let walk = s.before.robot_on == s.after.robot_on
                    && moved_bodies(&s.before, &s.after).is_empty();
                if walk && s.before.robot.distance_xy(&s.after.robot) > 1e-6 {
                    count += 1;
                    let support = s.before.robot_on;
                    let obstacles: Vec<Polygon> = (0..w.bodies.len())
                        .filter(|b| s.before.on[*b] == Some(support))
                        .map(|b| fp(self.inst, &s.before, b))
                        .collect();
                    let (a, b) = (s.before.robot.xy(), s.after.robot.xy());
                    let free = SweepWorld::new(&fp(self.inst, &s.before, support), &obstacles)
                        .capsule_free(a, b, radius);
                    let mut p = path(format!("M{} {} L{} {}", n(a[0]), n(a[1]), n(b[0]), n(b[1])));
                    if !free {
                        blocked += 1;
                        p = p.set("stroke", BLOCKED).set("stroke-opacity", 0.22);
                    }
                    sg.append(p);
                }
            }
            g.append(sg);
            let mut note = format!(
                "{count} straight sweep{}",
                if count == 1 { "" } else { "s" }
            );
            if blocked > 0 {
                let _ = write!(note, ", {blocked} blocked");
            }
            note
        }
    }

    fn regions(&self, g: &mut Group) {
        for (r, reg) in self.world().regions.iter().enumerate() {
            let goal = self.goal_region(r);
            let color = if goal { GOAL } else { REGION };
            g.append(
                path(poly_path(&reg.polygon.points))
                    .set("class", "region")
                    .set("fill", color)
                    .set("fill-opacity", if goal { 0.3 } else { 0.12 })
                    .set("stroke", color)
                    .set("stroke-width", n(self.u(if goal { 2.5 } else { 1.5 })))
                    .set("stroke-dasharray", dashed(7.0, 4.0, &self.view)),
            );
        }
    }

    /// Ghosts of the bodies the plan moved: their initial poses (final state) or their final
    /// poses (otherwise).
    fn ghosts(&self, g: &mut Group) {
        let Some(end) = &self.last else { return };
        let (ghost_of, solid) = if self.is_final {
            (&self.init, end)
        } else {
            (end, &self.init)
        };
        let w = self.world();
        for b in moved_bodies(solid, ghost_of) {
            g.append(
                path(poly_path(&fp(self.inst, ghost_of, b).points))
                    .set("class", "ghost")
                    .set("fill", self.z_color(w.bodies[b].z))
                    .set("fill-opacity", 0.4)
                    .set("stroke", MOVABLE)
                    .set("stroke-opacity", 0.65)
                    .set("stroke-width", n(self.u(1.2)))
                    .set("stroke-dasharray", dashed(4.0, 3.0, &self.view)),
            );
        }
    }

    /// The bodies that are not surfaces, lowest first; `above` is drawn right after its body.
    fn bodies(&self, g: &mut Group, mut above: Option<(usize, Group)>) {
        let w = self.world();
        for &b in self
            .order
            .iter()
            .filter(|b| w.bodies[**b].role != Role::Surface)
        {
            let body = &w.bodies[b];
            let d = poly_path(&fp(self.inst, &self.shown, b).points);
            if self.goal_body(b) {
                g.append(
                    path(d.clone())
                        .set("fill", "none")
                        .set("stroke", GOAL)
                        .set("stroke-opacity", 0.85)
                        .set("stroke-width", n(self.u(7.0))),
                );
            }
            let movable = body.role == Role::Movable;
            g.append(
                path(d.clone())
                    .set("class", if movable { "movable" } else { "static" })
                    .set("fill", self.z_color(body.z))
                    .set("stroke", if movable { MOVABLE } else { INK })
                    .set("stroke-width", n(self.u(if movable { 2.2 } else { 1.3 }))),
            );
            if movable {
                g.append(path(d).set("fill", "url(#hatch)").set("stroke", "none"));
            }
            if above.as_ref().is_some_and(|(on, _)| *on == b) {
                if let Some((_, layer)) = above.take() {
                    g.append(layer);
                }
            }
        }
    }

    /// The route a walk is drawn along: in global mode a shortest route inside the freespace
    /// component it stays in, else (or if there is none) the straight segment.
    fn walk_route(&self, s: &Step) -> Vec<Point> {
        let (a, b) = (s.before.robot.xy(), s.after.robot.xy());
        if self.mode == Mode::Global {
            let radius = self.world().robot.radius;
            let free = self
                .providers
                .freespace(&s.before, s.before.robot_on, radius, &[]);
            let tol = crate::contracts::COMPONENT_TOL;
            if let (Some(i), Some(j)) = (free.component_of(a, tol), free.component_of(b, tol)) {
                if i == j {
                    if let Some(r) =
                        crate::geometry::route::shortest_route(&free.components()[i], a, b)
                    {
                        return r;
                    }
                }
            }
        }
        vec![a, b]
    }

    fn diamond(&self, p: Point, filled: bool) -> Path {
        let r = self.u(5.5);
        path(format!(
            "M{} {} L{} {} L{} {} L{} {} Z",
            n(p[0] + r),
            n(p[1]),
            n(p[0]),
            n(p[1] + r),
            n(p[0] - r),
            n(p[1]),
            n(p[0]),
            n(p[1] - r)
        ))
        .set("fill", if filled { C_HAND } else { "white" })
        .set("stroke", C_HAND)
        .set("stroke-width", n(self.u(1.6)))
    }

    /// The plan's steps; returns where their numbers go.
    fn plan_layer(&self, g: &mut Group) -> Vec<Badge> {
        let inst = self.inst;
        let radius = self.world().robot.radius;
        let mut badges = vec![];
        let mut swept = Group::new().set("class", "pushes");
        let mut pg = Group::new().set("class", "plan").set("fill", "none");
        for (k, s) in self.steps().iter().enumerate() {
            let kind = kind_of(s);
            if kind == Kind::Push {
                for b in moved_bodies(&s.before, &s.after) {
                    let (p0, p1) = (fp(inst, &s.before, b), fp(inst, &s.after, b));
                    let mut all = p0.points.clone();
                    all.extend(p1.points.iter().copied());
                    swept.append(
                        path(poly_path(&convex_hull(&all)))
                            .set("fill", C_PUSH)
                            .set("fill-opacity", 0.1)
                            .set("stroke", C_PUSH)
                            .set("stroke-opacity", 0.35)
                            .set("stroke-width", n(self.u(0.8))),
                    );
                    swept.append(
                        path(poly_path(&p0.points))
                            .set("fill", "none")
                            .set("stroke", C_PUSH)
                            .set("stroke-opacity", 0.75)
                            .set("stroke-width", n(self.u(1.2)))
                            .set("stroke-dasharray", dashed(3.0, 2.5, &self.view)),
                    );
                    swept.append(
                        path(poly_path(&p1.points))
                            .set("fill", "none")
                            .set("stroke", C_PUSH)
                            .set("stroke-opacity", 0.9)
                            .set("stroke-width", n(self.u(1.4))),
                    );
                }
            }
            let (a, b) = (s.before.robot.xy(), s.after.robot.xy());
            let len = a.dist(b);
            // Walks (alone or to grasp or after a release) in the walk colour.
            let line = match kind {
                Kind::Grasp | Kind::Release => Kind::Move,
                k => k,
            };
            let mut mid = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
            if kind == Kind::Jump {
                // A quadratic arc bulging to the left of the direction of travel.
                let h = (0.45 * len).max(self.u(36.0));
                let (nx, ny) = if len > 1e-9 {
                    (-(b[1] - a[1]) / len, (b[0] - a[0]) / len)
                } else {
                    (0.0, 1.0)
                };
                let c = [mid[0] + nx * h, mid[1] + ny * h];
                mid = [
                    0.25 * a[0] + 0.5 * c[0] + 0.25 * b[0],
                    0.25 * a[1] + 0.5 * c[1] + 0.25 * b[1],
                ];
                pg.append(
                    path(format!(
                        "M{} {} Q{} {} {} {}",
                        n(a[0]),
                        n(a[1]),
                        n(c[0]),
                        n(c[1]),
                        n(b[0]),
                        n(b[1])
                    ))
                    .set("class", "jump")
                    .set("stroke", C_JUMP)
                    .set("stroke-width", n(self.u(2.2)))
                    .set("stroke-dasharray", dashed(6.0, 3.0, &self.view))
                    .set("marker-end", Kind::Jump.marker()),
                );
                pg.append(
                    Circle::new()
                        .set("cx", n(a[0]))
                        .set("cy", n(a[1]))
                        .set("r", n(self.u(2.8)))
                        .set("fill", C_JUMP),
                );
            } else if len > 1e-6 {
                let pts = if kind == Kind::Push {
                    vec![a, b]
                } else {
                    self.walk_route(s)
                };
                mid = halfway(&pts);
                pg.append(
                    path(polyline_path(&pts))
                        .set("class", kind_label(kind))
                        .set("stroke", line.color())
                        .set("stroke-width", n(self.u(2.2)))
                        .set("marker-end", line.marker()),
                );
            }
            match kind {
                Kind::Grasp => {
                    if let Some(m) = s.after.holding {
                        pg.append(self.diamond(contact_point(inst, &s.after, m), true));
                    }
                }
                Kind::Release => {
                    if let Some(m) = s.before.holding {
                        pg.append(self.diamond(contact_point(inst, &s.before, m), false));
                    }
                }
                _ => {}
            }
            // The robot's disk where the step ends, faint.
            pg.append(
                Circle::new()
                    .set("cx", n(b[0]))
                    .set("cy", n(b[1]))
                    .set("r", n(radius))
                    .set("stroke", line.color())
                    .set("stroke-opacity", 0.45)
                    .set("stroke-width", n(self.u(1.0)))
                    .set("stroke-dasharray", dashed(2.0, 2.0, &self.view)),
            );
            badges.push(Badge {
                at: mid,
                number: k + 1,
                kind,
            });
        }
        g.append(swept);
        g.append(pg);
        badges
    }

    fn overlay_layer(&self, g: &mut Group) {
        let Some(o) = &self.overlay else { return };
        let mut layer = Group::new().set("class", "run");
        for (c, r, sensed) in &o.unknown {
            let mut disk = Circle::new()
                .set("cx", n(c[0]))
                .set("cy", n(c[1]))
                .set("r", n(*r))
                .set("stroke", INK)
                .set("stroke-width", n(self.u(1.2)));
            disk = if *sensed {
                disk.set("fill", INK).set("fill-opacity", 0.85)
            } else {
                disk.set("fill", "none")
                    .set("stroke-dasharray", dashed(2.0, 2.0, &self.view))
            };
            layer.append(disk);
        }
        for (pts, pushing) in &o.pieces {
            if pts.len() < 2 {
                continue;
            }
            layer.append(
                path(polyline_path(pts))
                    .set("fill", "none")
                    .set("stroke", if *pushing { C_PUSH } else { C_MOVE })
                    .set("stroke-width", n(self.u(2.2)))
                    .set("stroke-linecap", "round")
                    .set("stroke-opacity", 0.9),
            );
        }
        for p in &o.replans {
            let s = self.u(6.0);
            layer.append(
                path(format!(
                    "M{} {} L{} {} M{} {} L{} {}",
                    n(p[0] - s),
                    n(p[1] - s),
                    n(p[0] + s),
                    n(p[1] + s),
                    n(p[0] - s),
                    n(p[1] + s),
                    n(p[0] + s),
                    n(p[1] - s)
                ))
                .set("stroke", C_JUMP)
                .set("stroke-width", n(self.u(2.5))),
            );
        }
        for p in &o.collisions {
            layer.append(
                Circle::new()
                    .set("cx", n(p[0]))
                    .set("cy", n(p[1]))
                    .set("r", n(self.u(7.0)))
                    .set("fill", "none")
                    .set("stroke", "#d62728")
                    .set("stroke-width", n(self.u(2.0))),
            );
        }
        g.append(layer);
    }

    fn robot(&self, pose: &Pose, ghost: bool) -> Group {
        let radius = self.world().robot.radius;
        let (x, y) = (pose.x, pose.y);
        let (s, c) = pose.theta.sin_cos();
        let disk = Circle::new()
            .set("cx", n(x))
            .set("cy", n(y))
            .set("r", n(radius))
            .set("fill", ROBOT);
        let g = Group::new().set("class", if ghost { "robot-ghost" } else { "robot" });
        if ghost {
            return g.add(
                disk.set("fill-opacity", 0.12)
                    .set("stroke", ROBOT)
                    .set("stroke-width", n(self.u(1.4)))
                    .set("stroke-dasharray", dashed(3.0, 2.0, &self.view)),
            );
        }
        g.add(
            disk.set("fill-opacity", 0.88)
                .set("stroke", ROBOT_DARK)
                .set("stroke-width", n(self.u(1.6))),
        )
        .add(
            Line::new()
                .set("x1", n(x))
                .set("y1", n(y))
                .set("x2", n(x + c * radius))
                .set("y2", n(y + s * radius))
                .set("stroke", "white")
                .set("stroke-width", n(self.u(2.0)))
                .set("stroke-linecap", "round"),
        )
    }

    fn robots(&self, g: &mut Group) {
        if let Some(end) = &self.last {
            let ghost = if self.is_final { &self.init } else { end };
            g.append(self.robot(&ghost.robot, true));
        }
        g.append(self.robot(&self.shown.robot, false));
    }

    /// Step numbers, then names of the robot, regions and bodies, placed to avoid each other.
    fn labels(&self, badges: &[Badge]) -> Group {
        let w = self.world();
        let v = &self.view;
        let mut labels = Labels {
            boxes: vec![],
            group: Group::new()
                .set("class", "labels")
                .set("font-family", FONT_FAMILY)
                .set("text-anchor", "middle")
                .set("stroke", "white")
                .set("stroke-width", 3)
                .set("stroke-linejoin", "round")
                .set("paint-order", "stroke"),
            area: [v.left, v.top, v.left + v.width, v.top + v.height],
        };
        let (rx, ry) = v.px(self.shown.robot.xy());
        let rr = w.robot.radius * v.scale;
        labels.reserve(rx, ry, 2.0 * rr + 4.0, 2.0 * rr + 4.0);
        for b in badges {
            let (x, y) = v.px(b.at);
            labels.badge(x, y, b.number, b.kind.color());
        }
        let style = Style {
            fill: ROBOT_DARK,
            bold: true,
            class: "robot-label",
        };
        labels.text(rx, ry + rr + 10.0, &w.robot.name, &style);
        for (r, reg) in w.regions.iter().enumerate() {
            let goal = self.goal_region(r);
            let (x, y) = v.px(reg.polygon.centroid());
            let color = if goal { GOAL_TEXT } else { REGION };
            let style = Style {
                fill: color,
                bold: goal,
                class: "region-label",
            };
            labels.text(x, y, &reg.name, &style);
        }
        for &b in self.order.iter().rev() {
            let body = &w.bodies[b];
            let poly = fp(self.inst, &self.shown, b);
            let goal = self.goal_body(b);
            let color = if goal {
                GOAL_TEXT
            } else if body.role == Role::Movable {
                MOVABLE_TEXT
            } else {
                INK
            };
            let (x, y) = if body.role == Role::Surface {
                // Surfaces are labelled in their top-left corner, out of the way.
                let (plo, phi) = poly.bounding_box();
                let (x, y) = v.px([plo[0], phi[1]]);
                let len = body.name.chars().count() as f64 * 0.62 * LABEL_SIZE;
                (x + 6.0 + len / 2.0, y + 11.0)
            } else {
                v.px(poly.centroid())
            };
            let style = Style {
                fill: color,
                bold: goal,
                class: "body-label",
            };
            labels.text(x, y, &body.name, &style);
        }
        labels.group
    }

    fn title(&self, page_w: f64) -> Group {
        let inst = self.inst;
        let goals: Vec<String> = inst
            .goal()
            .iter()
            .map(|g| inst.cond_text(&g.cond, &[]))
            .collect();
        let mut sub = format!("goal: {}", goals.join(" and "));
        if let Some(p) = &self.plan {
            let k = p.steps.len();
            let _ = write!(
                sub,
                "   ·   plan: {k} step{}",
                if k == 1 { "" } else { "s" }
            );
            if let Some(c) = p.cost.filter(|_| k > 0) {
                let _ = write!(sub, ", cost {c:.2}");
            }
            if p.status != "solved" || !p.validated {
                let _ = write!(
                    sub,
                    " ({}{})",
                    p.status,
                    if p.validated {
                        ""
                    } else {
                        ", failed re-validation"
                    }
                );
            }
            if self.is_final {
                sub.push_str("   ·   final state");
            }
        }
        if let Some(o) = &self.overlay {
            let _ = write!(sub, "   ·   {}", o.subtitle);
        }
        Group::new()
            .set("font-family", FONT_FAMILY)
            .set("fill", INK)
            .add(
                text(format!(
                    "{} (domain {})",
                    inst.problem.name, inst.domain.name
                ))
                .set("x", n(self.view.left))
                .set("y", 30)
                .set("font-size", 19)
                .set("font-weight", "bold"),
            )
            .add(
                text(truncate(&sub, ((page_w - 40.0) / 7.5) as usize))
                    .set("x", n(self.view.left))
                    .set("y", 54)
                    .set("font-size", 13),
            )
    }

    fn scale_bar(&self) -> Group {
        let v = &self.view;
        let target = 120.0 / v.scale;
        let mag = 10f64.powf(target.log10().floor());
        let bar_m = [1.0, 2.0, 5.0, 10.0]
            .iter()
            .map(|f| f * mag)
            .filter(|l| *l <= target)
            .fold(mag, f64::max);
        let bar_px = bar_m * v.scale;
        let y = v.top + v.height + 18.0;
        Group::new()
            .set("class", "scale-bar")
            .set("font-family", FONT_FAMILY)
            .add(
                path(format!(
                    "M{} {} L{} {} L{} {} L{} {}",
                    n(v.left),
                    n(y - 5.0),
                    n(v.left),
                    n(y),
                    n(v.left + bar_px),
                    n(y),
                    n(v.left + bar_px),
                    n(y - 5.0)
                ))
                .set("fill", "none")
                .set("stroke", INK)
                .set("stroke-width", 1.5),
            )
            .add(
                text(format!("{} m", n(bar_m)))
                    .set("x", n(v.left + bar_px + 6.0))
                    .set("y", n(y + 1.0))
                    .set("font-size", LEGEND_SIZE)
                    .set("fill", INK),
            )
    }

    /// The legend beside the world; returns it and its bottom (page y).
    fn legend(&self, note: &str) -> (Group, f64) {
        let w = self.world();
        let v = &self.view;
        let lx = v.left + v.width + 24.0;
        let mut l = Legend {
            x: lx,
            y: v.top + 6.0,
            g: Group::new()
                .set("class", "legend")
                .set("font-family", FONT_FAMILY)
                .set("font-size", LEGEND_SIZE)
                .set("fill", INK),
        };
        l.header("Heights (top of each body)");
        let mut levels: Vec<f64> = w.bodies.iter().map(|b| b.z).collect();
        levels.sort_by(f64::total_cmp);
        levels.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        for z in &levels {
            let names: Vec<&str> = w
                .bodies
                .iter()
                .filter(|b| (b.z - z).abs() < 1e-9)
                .map(|b| b.name.as_str())
                .collect();
            l.swatch(&self.z_color(*z), INK, 0.8, None, 1.0);
            l.entry(&format!("z = {}: {}", n(*z), short_list(&names, 27)));
        }
        l.gap();
        l.header("World");
        l.swatch("#ffffff", INK, 1.3, None, 1.0);
        l.entry("static body");
        l.swatch("#ffffff", MOVABLE, 2.2, None, 1.0);
        l.g.append(
            Rectangle::new()
                .set("x", n(lx))
                .set("y", n(l.y - 7.0))
                .set("width", 22)
                .set("height", 14)
                .set("fill", "url(#legend-hatch)"),
        );
        l.entry("movable body");
        l.g.append(
            Circle::new()
                .set("cx", n(lx + 11.0))
                .set("cy", n(l.y))
                .set("r", 7)
                .set("fill", ROBOT)
                .set("fill-opacity", 0.88)
                .set("stroke", ROBOT_DARK)
                .set("stroke-width", 1.2),
        );
        l.entry(&format!(
            "robot {} (radius {} m)",
            truncate(&w.robot.name, 14),
            n(w.robot.radius)
        ));
        if !w.regions.is_empty() {
            l.swatch(REGION, REGION, 1.3, Some("4 2"), 0.15);
            l.entry("region");
        }
        l.swatch(GOAL, GOAL, 2.5, None, 0.3);
        l.entry("named by the goal");
        if self.mode == Mode::Global {
            l.swatch(FREE, FREE, 1.0, Some("3 2"), 0.16);
            l.entry("freespace: the robot's component");
            l.swatch(FREE_OTHER, FREE_OTHER, 1.0, Some("3 2"), 0.1);
            l.entry("freespace: other components");
        } else {
            l.swatch(FREE, FREE, 1.0, None, 0.16);
            l.entry("straight sweep of a walk");
            l.swatch(BLOCKED, BLOCKED, 1.0, None, 0.2);
            l.entry("sweep that is not clear");
        }
        l.y -= 4.0;
        l.note(&format!(
            "{} contracts: {}",
            self.mode.name(),
            truncate(note, 30)
        ));
        let Some(plan) = &self.plan else {
            return (l.g, l.y);
        };
        l.gap();
        l.header("Plan (numbered steps)");
        l.arrow(Kind::Move, false);
        l.entry(if self.mode == Mode::Global {
            "walk (a route in the freespace)"
        } else {
            "walk"
        });
        l.swatch(C_PUSH, C_PUSH, 1.0, None, 0.15);
        l.entry("push: object swept, start to end");
        l.arrow(Kind::Jump, true);
        l.entry("jump");
        l.diamond(lx + 5.0, true);
        l.diamond(lx + 17.0, false);
        l.entry("grasp, release");
        l.g.append(
            Circle::new()
                .set("cx", n(lx + 11.0))
                .set("cy", n(l.y))
                .set("r", 7)
                .set("fill", "none")
                .set("stroke", ROBOT)
                .set("stroke-dasharray", "2 2"),
        );
        l.entry(if self.is_final {
            "robot and bodies at the start"
        } else {
            "robot and bodies at the end"
        });
        if plan.steps.is_empty() {
            return (l.g, l.y);
        }
        l.gap();
        l.header("Steps");
        l.y -= 2.0;
        let rows = ((v.top + v.height - l.y) / 16.0).max(24.0) as usize;
        for (k, s) in plan.steps.iter().enumerate() {
            if k + 1 == rows && plan.steps.len() > rows {
                l.g.append(
                    text(format!("… {} more", plan.steps.len() - k))
                        .set("x", n(lx + 2.0))
                        .set("y", n(l.y + 4.0))
                        .set("font-size", 11),
                );
                l.y += 16.0;
                break;
            }
            let kind = kind_of(s);
            let name = |b: Option<usize>| b.map(|b| w.bodies[b].name.clone()).unwrap_or_default();
            let what = match kind {
                Kind::Jump => format!("onto {}", w.bodies[s.after.robot_on].name),
                Kind::Push => moved_bodies(&s.before, &s.after)
                    .iter()
                    .map(|b| w.bodies[*b].name.clone())
                    .collect::<Vec<_>>()
                    .join(", "),
                Kind::Grasp => name(s.after.holding),
                Kind::Release => name(s.before.holding),
                _ => String::new(),
            };
            l.g.append(
                Circle::new()
                    .set("cx", n(lx + 8.0))
                    .set("cy", n(l.y))
                    .set("r", 7)
                    .set("fill", kind.color()),
            );
            l.g.append(
                text((k + 1).to_string())
                    .set("x", n(lx + 8.0))
                    .set("y", n(l.y + 3.5))
                    .set("font-size", 9)
                    .set("font-weight", "bold")
                    .set("text-anchor", "middle")
                    .set("fill", "white"),
            );
            l.g.append(
                text(truncate(&format!("{} {what}", s.action), 34))
                    .set("x", n(lx + 22.0))
                    .set("y", n(l.y + 4.0))
                    .set("font-size", 11.5),
            );
            l.y += 16.0;
        }
        (l.g, l.y)
    }

    fn document(&self) -> String {
        let mut world = Group::new()
            .set("class", "world")
            .set("transform", self.view.transform())
            .set("stroke-linejoin", "round");
        self.surfaces(&mut world);
        // The contracts' view goes right above the robot's support.
        let on_surface = self.world().bodies[self.shown.robot_on].role == Role::Surface;
        let mut view = Group::new();
        let note = self.contracts_view(&mut view);
        if on_surface {
            world.append(view.clone());
        }
        self.regions(&mut world);
        self.ghosts(&mut world);
        self.bodies(
            &mut world,
            (!on_surface).then_some((self.shown.robot_on, view)),
        );
        let badges = self.plan_layer(&mut world);
        self.overlay_layer(&mut world);
        self.robots(&mut world);
        let labels = self.labels(&badges);
        let (legend, bottom) = self.legend(&note);
        let v = &self.view;
        let page_w = (v.left + v.width + 24.0 + LEGEND_W).ceil();
        let page_h = (v.top + v.height + 36.0).max(bottom + 12.0).ceil();
        let legend_hatch = Pattern::new()
            .set("id", "legend-hatch")
            .set("patternUnits", "userSpaceOnUse")
            .set("width", 7)
            .set("height", 7)
            .set("patternTransform", "rotate(45)")
            .add(
                Rectangle::new()
                    .set("width", 2.2)
                    .set("height", 7)
                    .set("fill", MOVABLE)
                    .set("fill-opacity", 0.35),
            );
        let doc = Document::new()
            .set("width", n(page_w))
            .set("height", n(page_h))
            .set("viewBox", format!("0 0 {} {}", n(page_w), n(page_h)))
            .set("font-family", FONT_FAMILY)
            .add(self.defs().add(legend_hatch))
            .add(
                Rectangle::new()
                    .set("width", "100%")
                    .set("height", "100%")
                    .set("fill", "white"),
            )
            .add(self.title(page_w))
            .add(world)
            .add(labels)
            .add(self.scale_bar())
            .add(legend);
        format!("{doc}\n")
    }
}

/// The legend's rows, top to bottom.
struct Legend {
    x: f64,
    y: f64,
    g: Group,
}

impl Legend {
    fn header(&mut self, t: &str) {
        self.g.append(
            text(t)
                .set("x", n(self.x))
                .set("y", n(self.y + 4.0))
                .set("font-size", 13)
                .set("font-weight", "bold"),
        );
        self.y += ROW;
    }
    fn gap(&mut self) {
        self.y += 8.0;
    }
    /// The text of a row, after its symbol; moves to the next row.
    fn entry(&mut self, t: &str) {
        self.g
            .append(text(t).set("x", n(self.x + 32.0)).set("y", n(self.y + 4.0)));
        self.y += ROW;
    }
    fn note(&mut self, t: &str) {
        self.g.append(
            text(t)
                .set("x", n(self.x + 32.0))
                .set("y", n(self.y + 4.0))
                .set("font-size", 11)
                .set("fill", "#5c636a"),
        );
        self.y += ROW;
    }
    fn swatch(&mut self, fill: &str, stroke: &str, sw: f64, dash: Option<&str>, opacity: f64) {
        let mut r = Rectangle::new()
            .set("x", n(self.x))
            .set("y", n(self.y - 7.0))
            .set("width", 22)
            .set("height", 14)
            .set("fill", fill)
            .set("fill-opacity", n(opacity))
            .set("stroke", stroke)
            .set("stroke-width", n(sw));
        if let Some(d) = dash {
            r = r.set("stroke-dasharray", d);
        }
        self.g.append(r);
    }
    fn arrow(&mut self, kind: Kind, curve: bool) {
        let (x, y) = (self.x, self.y);
        let p = if curve {
            path(format!(
                "M{} {} Q{} {} {} {}",
                n(x),
                n(y + 5.0),
                n(x + 11.0),
                n(y - 9.0),
                n(x + 21.0),
                n(y + 4.0)
            ))
            .set("stroke-dasharray", "5 2.5")
        } else {
            path(format!("M{} {} L{} {}", n(x), n(y), n(x + 20.0), n(y)))
        };
        self.g.append(
            p.set("fill", "none")
                .set("stroke", kind.color())
                .set("stroke-width", 2)
                .set("marker-end", kind.marker()),
        );
    }
    fn diamond(&mut self, x: f64, filled: bool) {
        let y = self.y;
        self.g.append(
            path(format!(
                "M{} {} L{} {} L{} {} L{} {} Z",
                n(x + 5.0),
                n(y),
                n(x),
                n(y - 5.0),
                n(x - 5.0),
                n(y),
                n(x),
                n(y + 5.0)
            ))
            .set("fill", if filled { C_HAND } else { "white" })
            .set("stroke", C_HAND)
            .set("stroke-width", 1.5),
        );
    }
}

/// Renders the world of `inst` (and a `c3c-plan/1` plan, if given) as an SVG document.
///
/// Errors (never panics) on a plan that is malformed or does not belong to the instance: another
/// format, problem or domain, an initial state that differs, or names the problem lacks.
pub fn render_svg(
    inst: &Instance,
    plan: Option<&Json>,
    opts: &RenderOptions,
) -> Result<String, String> {
    let plan = plan.map(|p| read_plan_view(inst, p)).transpose()?;
    Ok(Scene::new(inst, plan, opts).document())
}

/// Rasterises an SVG (as written by [`render_svg`]) to PNG bytes, `scale` pixels per SVG unit,
/// with the embedded DejaVu Sans as the only font.
pub fn svg_to_png(svg: &str, scale: f32) -> Result<Vec<u8>, String> {
    if !(scale.is_finite() && scale > 0.0) {
        return Err(format!("the PNG scale must be positive, not {scale}"));
    }
    let mut options = resvg::usvg::Options {
        font_family: FONT_FAMILY.to_string(),
        ..Default::default()
    };
    options.fontdb_mut().load_font_data(FONT.to_vec());
    let tree = resvg::usvg::Tree::from_str(svg, &options)
        .map_err(|e| format!("cannot read the SVG: {e}"))?;
    let size = tree.size();
    let (w, h) = (
        (size.width() * scale).ceil(),
        (size.height() * scale).ceil(),
    );
    if !(w >= 1.0 && h >= 1.0 && w <= MAX_PNG_SIDE as f32 && h <= MAX_PNG_SIDE as f32) {
        return Err(format!(
            "a PNG of {w} x {h} pixels is out of range (1 to {MAX_PNG_SIDE} a side)"
        ));
    }
    let mut pixmap = resvg::tiny_skia::Pixmap::new(w as u32, h as u32)
        .ok_or_else(|| format!("cannot allocate a {w} x {h} image"))?;
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    pixmap
        .encode_png()
        .map_err(|e| format!("cannot encode the PNG: {e}"))
}
