//! Colours, the step kinds as drawn (from the task layer's step classifier), and small SVG
//! element helpers.

use super::*;

pub(super) const INK: &str = "#343a40";
pub(super) const MOVABLE: &str = "#d9480f";
pub(super) const ROBOT: &str = "#e03131";
pub(super) const ROBOT_DARK: &str = "#a51111";
pub(super) const GOAL_TEXT: &str = "#b35c00";
pub(super) const MOVABLE_TEXT: &str = "#a33a08";
pub(super) const GOAL: &str = "#f59f00";
pub(super) const REGION: &str = "#2b8a3e";
pub(super) const FREE: &str = "#1c7ed6";
pub(super) const FREE_OTHER: &str = "#9c36b5";
pub(super) const C_MOVE: &str = "#1971c2";
pub(super) const C_PUSH: &str = "#e8590c";
pub(super) const C_JUMP: &str = "#7048e8";
pub(super) const C_HAND: &str = "#2f9e44";
pub(super) const C_OTHER: &str = "#868e96";
pub(super) const BLOCKED: &str = "#e03131";

#[derive(Clone, Copy, PartialEq, Eq)]
pub(super) enum Kind {
    Move,
    Push,
    Jump,
    Grasp,
    Release,
    Other,
}

impl Kind {
    pub(super) fn color(self) -> &'static str {
        match self {
            Kind::Move => C_MOVE,
            Kind::Push => C_PUSH,
            Kind::Jump => C_JUMP,
            Kind::Grasp | Kind::Release => C_HAND,
            Kind::Other => C_OTHER,
        }
    }
    pub(super) fn marker(self) -> &'static str {
        match self {
            Kind::Move => "url(#arrow-move)",
            Kind::Push => "url(#arrow-push)",
            Kind::Jump => "url(#arrow-jump)",
            Kind::Grasp | Kind::Release => "url(#arrow-hand)",
            Kind::Other => "url(#arrow-other)",
        }
    }
}

/// What a step does, by the task layer's one classifier (so any domain's actions are drawn);
/// a step no single kind describes is drawn as "other".
pub(super) fn kind_of(s: &Step) -> Kind {
    match classify_step(&s.before, &s.after) {
        Ok(StepKind::Walk { .. }) => Kind::Move,
        Ok(StepKind::Push { .. }) => Kind::Push,
        Ok(StepKind::Jump { .. }) => Kind::Jump,
        Ok(StepKind::Grasp { .. }) => Kind::Grasp,
        Ok(StepKind::Release { .. }) => Kind::Release,
        Ok(StepKind::Idle) | Err(_) => Kind::Other,
    }
}

pub(super) fn kind_label(k: Kind) -> &'static str {
    match k {
        Kind::Move => "walk",
        Kind::Push => "push",
        Kind::Jump => "jump",
        Kind::Grasp => "grasp",
        Kind::Release => "release",
        Kind::Other => "other",
    }
}

/// A `<text>` element written on one line (the `svg` crate's own `Text` puts its content on
/// lines of its own).
pub(super) struct TextEl(Element);

impl TextEl {
    pub(super) fn set<V: Into<svg::node::Value>>(mut self, name: &str, value: V) -> TextEl {
        self.0.assign(name, value);
        self
    }
}

impl From<TextEl> for Box<dyn svg::Node> {
    fn from(t: TextEl) -> Self {
        Box::new(t.0)
    }
}

pub(super) fn text(content: impl Into<String>) -> TextEl {
    let mut e = Element::new("text");
    e.append(svg::node::Text::new(content));
    TextEl(e)
}

pub(super) fn path(d: String) -> Path {
    Path::new().set("d", d)
}

pub(super) fn arrow_marker(id: &str, color: &str) -> Marker {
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
pub(super) fn goal_objects(inst: &Instance) -> Vec<usize> {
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

pub(super) fn fp(inst: &Instance, cfg: &Config, b: usize) -> Polygon {
    inst.problem.world.bodies[b]
        .polygon
        .transformed(&cfg.poses[b])
}

/// Where the robot's disk touches a body: the point of the disk's boundary towards it.
pub(super) fn contact_point(inst: &Instance, cfg: &Config, b: usize) -> Point {
    let c = fp(inst, cfg, b).centroid();
    let (x, y) = (cfg.robot.x, cfg.robot.y);
    let (dx, dy) = (c[0] - x, c[1] - y);
    let d = (dx * dx + dy * dy).sqrt().max(1e-12);
    let r = inst.problem.world.robot.radius;
    [x + dx / d * r, y + dy / d * r]
}

pub(super) fn short_list(names: &[&str], max_chars: usize) -> String {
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

pub(super) fn truncate(s: &str, max: usize) -> String {
    if s.chars().count() <= max {
        s.to_string()
    } else {
        let t: String = s.chars().take(max.saturating_sub(1)).collect();
        format!("{t}…")
    }
}

pub(super) fn dashed(px_on: f64, px_off: f64, v: &View) -> String {
    format!("{} {}", n(v.u(px_on)), n(v.u(px_off)))
}
