//! The step classifier: what kind of step a plan step is, read from what it changes in the
//! configuration (robot pose, support, what it holds, body poses), never from its action's name,
//! so that a domain's new actions are drawn, executed and checked without Rust code.
//!
//! One classifier for every consumer: `render` draws a step by its kind, the executive maps it to
//! the gait layer's behaviours, and the validator may use it to say which steps a backend can
//! execute ([`classify_step`] is pure and takes only the two configurations).
//!
//! The rules, in order (see `docs/execution.md`, "Steps to behaviours"):
//! 1. what the robot holds changes: nothing held before and a body held after is a
//!    **grasp**; a body held before and nothing after is a **release**; one body for another is
//!    a conflict. A grasp or release must keep the support and move no body.
//! 2. the support changes: a **jump** (holding nothing; a jump that carries a body is a conflict).
//! 3. the held body moves: a **push** (the robot and the body move together).
//! 4. a body the robot does not hold moves: a conflict.
//! 5. the robot's pose changes, position or heading (a turn in place is a walk): a **walk**.
//! 6. nothing changes: **idle**.
//!
//! A change is a difference above [`POSE_TOLERANCE`] in position or heading; the tolerance is far
//! above the `1e-9` grid poses are written on (`c3c-plan/1`), so a plan read back from JSON
//! classifies as the planner's own states do.

use super::{footprint, Config, Statics};
use c3c_geometry::Polygon;
use c3c_geometry::{self as geometry, normalize_angle, Point, Pose, Vec2};
use c3c_model::world::{Role, World};
use std::borrow::Cow;

/// Position (metres) and heading (radians) differences up to this are "unchanged".
pub const POSE_TOLERANCE: f64 = 1e-6;

/// What a step asks of the robot. Bodies are indices into the world's bodies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StepKind {
    /// Nothing in the configuration changes.
    Idle,
    /// Only the robot's pose changes (on the same support, holding the same thing or nothing).
    Walk { target: Pose },
    /// The robot takes hold of `object` at the `contact` pose.
    Grasp { object: usize, contact: Pose },
    /// The robot lets go and ends at `target`.
    Release { object: usize, target: Pose },
    /// The robot's support changes to `to`; it lands at `landing`.
    Jump { to: usize, landing: Pose },
    /// The robot moves the body it holds; it ends at `target`.
    Push { object: usize, target: Pose },
}

impl StepKind {
    /// The kind's name, as `render` labels it and `docs/execution.md` lists it.
    pub fn name(&self) -> &'static str {
        match self {
            StepKind::Idle => "idle",
            StepKind::Walk { .. } => "walk",
            StepKind::Grasp { .. } => "grasp",
            StepKind::Release { .. } => "release",
            StepKind::Jump { .. } => "jump",
            StepKind::Push { .. } => "push",
        }
    }
}

/// A step that changes the configuration in a way no single kind of step does.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum StepConflict {
    #[error("the step grasps and changes support at once")]
    GraspAndJump,
    #[error("the step releases and changes support at once")]
    ReleaseAndJump,
    #[error("the step grasps or releases and moves body {body} at once")]
    HandAndMove { body: usize },
    #[error("the step swaps the held object")]
    SwapHeld,
    #[error("the step jumps while holding an object")]
    JumpHolding,
    #[error("the step moves body {body}, which the robot does not hold")]
    MovesUnheld { body: usize },
}

/// Whether two poses differ by more than [`POSE_TOLERANCE`] in position or heading.
pub fn pose_changed(a: &Pose, b: &Pose) -> bool {
    a.distance_xy(b) > POSE_TOLERANCE || normalize_angle(a.theta - b.theta).abs() > POSE_TOLERANCE
}

/// The bodies whose pose changes between two configurations, in index order.
pub fn moved_bodies(before: &Config, after: &Config) -> Vec<usize> {
    before
        .poses
        .iter()
        .zip(&after.poses)
        .enumerate()
        .filter(|(_, (a, b))| pose_changed(a, b))
        .map(|(i, _)| i)
        .collect()
}

/// The kind of the step from `before` to `after` (the rules of the module documentation).
pub fn classify_step(before: &Config, after: &Config) -> Result<StepKind, StepConflict> {
    let jumps = before.robot_on != after.robot_on;
    let moved = moved_bodies(before, after);
    match (before.holding, after.holding) {
        (None, Some(object)) => {
            if jumps {
                return Err(StepConflict::GraspAndJump);
            }
            if let Some(&body) = moved.first() {
                return Err(StepConflict::HandAndMove { body });
            }
            return Ok(StepKind::Grasp {
                object,
                contact: after.robot,
            });
        }
        (Some(object), None) => {
            if jumps {
                return Err(StepConflict::ReleaseAndJump);
            }
            if let Some(&body) = moved.first() {
                return Err(StepConflict::HandAndMove { body });
            }
            return Ok(StepKind::Release {
                object,
                target: after.robot,
            });
        }
        (Some(a), Some(b)) if a != b => return Err(StepConflict::SwapHeld),
        _ => {}
    }
    if jumps {
        if before.holding.is_some() {
            return Err(StepConflict::JumpHolding);
        }
        if let Some(&body) = moved.first() {
            return Err(StepConflict::MovesUnheld { body });
        }
        return Ok(StepKind::Jump {
            to: after.robot_on,
            landing: after.robot,
        });
    }
    if let Some(&body) = moved.iter().find(|b| Some(**b) != after.holding) {
        return Err(StepConflict::MovesUnheld { body });
    }
    if let (Some(object), false) = (after.holding, moved.is_empty()) {
        return Ok(StepKind::Push {
            object,
            target: after.robot,
        });
    }
    Ok(if pose_changed(&before.robot, &after.robot) {
        StepKind::Walk {
            target: after.robot,
        }
    } else {
        StepKind::Idle
    })
}

/// The world invariants of configuration `cfg`, as the validator states them: the robot's disk
/// inside its support and clear of the bodies on it; each movable body inside its support and
/// clear of the other bodies on that support and of the robot. Empty when all hold.
///
/// The validator (`c3c_search::validate`) checks these after every step, and the search
/// drops every successor that breaks one ([`world_problems_after`]), so a plan the search
/// returns satisfies them by construction.
pub fn world_problems(world: &World, cfg: &Config) -> Vec<String> {
    problems(world, None, cfg, None)
}

/// The world invariants of `after` that can differ from those of `before`: the ones that read
/// the robot (when its pose or support changed), a body whose pose or support changed, or the
/// support of either. With `before` satisfying every invariant (the search's states, from a
/// validated initial state), this is [`world_problems`] of `after`, at the cost of what changed.
/// `statics` (the instance's, of this world) gives the footprints of the bodies that never
/// move and an index of them, so that only those near what changed are tested.
pub fn world_problems_after(
    world: &World,
    statics: &Statics,
    before: &Config,
    after: &Config,
) -> Vec<String> {
    let n = world.bodies.len();
    let changed: Vec<bool> = (0..n)
        .map(|b| before.poses.get(b) != after.poses.get(b) || before.on.get(b) != after.on.get(b))
        .collect();
    let robot = before.robot != after.robot || before.robot_on != after.robot_on;
    if !robot && !changed.contains(&true) {
        return vec![];
    }
    problems(world, Some(statics), after, Some((&changed, robot)))
}

/// The invariants of [`world_problems`]; with `changed` (per body, and the robot's), only those
/// that read something changed; with `statics`, the fixed bodies' footprints from it, and only
/// the fixed bodies whose boxes come near a disk or a body are tested against it (the others
/// are clear of it, their boxes apart).
fn problems(
    world: &World,
    statics: Option<&Statics>,
    cfg: &Config,
    changed: Option<(&[bool], bool)>,
) -> Vec<String> {
    let ch = |b: usize| changed.is_none_or(|(c, _)| c.get(b).copied().unwrap_or(true));
    let robot_changed = changed.is_none_or(|(_, r)| r);
    let fixed = |b: usize| world.bodies[b].role != Role::Movable;
    let fp = |b: usize| -> Cow<'_, Polygon> {
        match statics.filter(|_| fixed(b)) {
            Some(st) => Cow::Borrowed(st.footprint(b)),
            None => Cow::Owned(footprint(world, cfg, b)),
        }
    };
    // The bodies to test against a box `lo..hi`: with `statics`, the fixed bodies whose boxes
    // meet it and every movable body, in index order; else every body.
    let near = |lo: Point, hi: Point| -> Vec<usize> {
        match statics {
            Some(st) => {
                let mut v = st.fixed_near(lo, hi, 0.0);
                v.extend((0..world.bodies.len()).filter(|b| !fixed(*b)));
                v.sort_unstable();
                v
            }
            None => (0..world.bodies.len()).collect(),
        }
    };
    // A body lies within its reach (its farthest vertex) of its pose: two shapes whose reaches
    // keep them more than `FAR` apart can neither overlap nor touch, and are not compared.
    const FAR: f64 = 1e-6;
    let reach = |b: usize| {
        world.bodies[b]
            .polygon
            .points
            .iter()
            .map(|p| p[0] * p[0] + p[1] * p[1])
            .fold(0.0, f64::max)
            .sqrt()
    };
    let apart = |p: Point, q: Point, gap: f64| p.dist(q) > gap + FAR;
    // A disk farther than its radius from the box of a body's polygon (in the body's frame)
    // is clear of the body.
    let far_from_box = |b: usize, c: Point, radius: f64| {
        let (lo, hi) = world.bodies[b].polygon.bounding_box();
        let q = cfg.poses[b].inverse().apply(c);
        let dx = (lo[0] - q[0]).max(q[0] - hi[0]).max(0.0);
        let dy = (lo[1] - q[1]).max(q[1] - hi[1]).max(0.0);
        dx.hypot(dy) > radius + FAR
    };
    let mut out = vec![];
    let r = world.robot.radius;
    if robot_changed || ch(cfg.robot_on) {
        let support = fp(cfg.robot_on);
        if !geometry::disk_inside_polygon(cfg.robot.xy(), r, &support) {
            out.push(format!(
                "the robot is not inside its support `{}`",
                world.bodies[cfg.robot_on].name
            ));
        }
    }
    let c = cfg.robot.xy();
    for b in near([c[0] - r, c[1] - r], [c[0] + r, c[1] + r]) {
        if cfg.on.get(b).copied().flatten() == Some(cfg.robot_on)
            && (robot_changed || ch(b))
            && !apart(c, cfg.poses[b].xy(), reach(b) + r)
            && !far_from_box(b, c, r)
            && !geometry::disk_clear_of_polygon(c, r, &fp(b))
        {
            out.push(format!("the robot overlaps `{}`", world.bodies[b].name));
        }
    }
    for (b, body) in world.bodies.iter().enumerate() {
        if body.role != Role::Movable {
            continue;
        }
        let Some(sup) = cfg.on.get(b).copied().flatten() else {
            continue;
        };
        let mut own: Option<Cow<'_, Polygon>> = None;
        if ch(b) || ch(sup) {
            let f = own.get_or_insert_with(|| fp(b));
            if !geometry::polygon_inside_polygon(f, &fp(sup)) {
                out.push(format!(
                    "`{}` is not inside its support `{}`",
                    body.name, world.bodies[sup].name
                ));
            }
        }
        // A body that did not change is tested against the others that did (never a fixed
        // body); one that changed, against those whose boxes meet its own.
        let others = if ch(b) {
            let (lo, hi) = own.get_or_insert_with(|| fp(b)).bounding_box();
            near(lo, hi)
        } else {
            (0..world.bodies.len())
                .filter(|o| !fixed(*o) && ch(*o))
                .collect()
        };
        for o in others {
            let other = &world.bodies[o];
            if o != b
                && cfg.on.get(o).copied().flatten() == Some(sup)
                && (ch(b) || ch(o))
                && (other.role == Role::Static || o > b)
                && !apart(cfg.poses[b].xy(), cfg.poses[o].xy(), reach(b) + reach(o))
                && geometry::polygons_overlap(own.get_or_insert_with(|| fp(b)), &fp(o))
            {
                out.push(format!("`{}` overlaps `{}`", body.name, other.name));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cfg() -> Config {
        Config {
            robot: Pose::new(0.0, 0.0, 0.0),
            robot_on: 0,
            holding: None,
            poses: vec![Pose::new(0.0, 0.0, 0.0), Pose::new(2.0, 0.0, 0.0)],
            on: vec![None, Some(0)],
        }
    }

    #[test]
    fn each_kind_is_read_from_what_changes() {
        let a = cfg();
        assert_eq!(classify_step(&a, &a), Ok(StepKind::Idle));
        let mut walk = a.clone();
        walk.robot = Pose::new(1.0, 0.0, 0.0);
        assert_eq!(
            classify_step(&a, &walk),
            Ok(StepKind::Walk { target: walk.robot })
        );
        let mut grasp = walk.clone();
        grasp.holding = Some(1);
        assert!(matches!(
            classify_step(&walk, &grasp),
            Ok(StepKind::Grasp { object: 1, .. })
        ));
        let mut push = grasp.clone();
        push.robot = Pose::new(2.0, 0.0, 0.0);
        push.poses[1] = Pose::new(3.0, 0.0, 0.0);
        assert!(matches!(
            classify_step(&grasp, &push),
            Ok(StepKind::Push { object: 1, .. })
        ));
        let mut release = push.clone();
        release.holding = None;
        release.robot = Pose::new(1.7, 0.0, 0.0);
        assert!(matches!(
            classify_step(&push, &release),
            Ok(StepKind::Release { object: 1, .. })
        ));
        let mut jump = a.clone();
        jump.robot_on = 1;
        assert!(matches!(
            classify_step(&a, &jump),
            Ok(StepKind::Jump { to: 1, .. })
        ));
    }

    /// The classifiers render and the executive had disagreed on these; the answer now is one.
    #[test]
    fn the_former_disagreements_have_one_answer() {
        let a = cfg();
        // A turn in place: render said "other" (position only), the executive "walk".
        let mut turn = a.clone();
        turn.robot.theta = 1.0;
        assert!(matches!(
            classify_step(&a, &turn),
            Ok(StepKind::Walk { .. })
        ));
        // A body moved by a robot that holds nothing: render drew a push, the executive refused.
        let mut unheld = a.clone();
        unheld.poses[1].x += 0.5;
        assert_eq!(
            classify_step(&a, &unheld),
            Err(StepConflict::MovesUnheld { body: 1 })
        );
        // A grasp that moves the body: render drew a push, the executive a grasp (and left the
        // body where it was).
        let mut grab = unheld.clone();
        grab.holding = Some(1);
        assert_eq!(
            classify_step(&a, &grab),
            Err(StepConflict::HandAndMove { body: 1 })
        );
        // A jump carrying a body: render drew a jump, the executive refused.
        let mut held = a.clone();
        held.holding = Some(1);
        let mut carry = held.clone();
        carry.robot_on = 1;
        assert_eq!(classify_step(&held, &carry), Err(StepConflict::JumpHolding));
        // Moves below the tolerance (the plan format's rounding) are no change, for both.
        let mut tiny = a.clone();
        tiny.robot.x += 1e-8;
        tiny.poses[1].x += 1e-8;
        assert_eq!(classify_step(&a, &tiny), Ok(StepKind::Idle));
    }
}
