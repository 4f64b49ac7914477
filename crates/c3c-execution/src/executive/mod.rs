//! The executive: runs a plan step by step on a [`Backend`], with the reactive layer below it,
//! watches the running step's contract against what the robot senses, and asks the
//! deliberative layer for a new plan when the contract breaks.
//!
//! **Steps to behaviours.** A step is read from what it changes in the configuration, not from
//! its action's name (so a domain's new actions execute without Rust code):
//! * the robot takes hold of a body: walk to a pre-contact pose, then **Mount** (the straight
//!   last approach to the contact pose);
//! * it lets go: **Dismount** (let go, back off), then walk to the step's robot pose;
//! * its support changes: **Jump-Up** or **Jump-Across** from where it stands to the landing pose;
//! * it holds a body that moves: **Push-Walk** the robot-object pair to the step's target, then
//!   turn the pair about its disk centre (which stays put, so the pair stays inside the disk the
//!   contract certified) to the planned heading, so the pushed body ends at its planned pose;
//! * only its pose changes: **Walk** to the target, then turn in place to its heading (the
//!   disk does not move, so the contract still holds).
//!
//! Targets are re-expressed in the frame of the body they belong to (a grasp contact in the
//! object's, a spot on a movable support in the support's), since pushed bodies end where the
//! reactive layer left them, not exactly where the plan put them.
//!
//! **Walking and pushing.** With global contracts, Walk and Push-Walk are driven by the reactive
//! layer ([`c3c_reactive::Controller`]) toward the target (the robot's centre as a unicycle;
//! for pushing, the centre of the pair's circumscribed disk as a fully actuated point), until
//! within [`RunOptions::tolerance`]; a short straight approach then settles on the target if the
//! map says it is clear. With local contracts, the robot follows the plan's straight lines:
//! turn in place, then drive straight (the pair's disk centre moves on a straight line).
//!
//! **Contracts and replanning.** The executive monitors what the contracts say: the monitors
//! of a step are [`c3c_task::monitors::step_monitors`] (each requirement's
//! `Contract::monitor`), and the mode decides how one is checked (see [`monitor`]). Newly sensed
//! obstacles are added to the robot's map. Global: if a running monitor's disk and its target
//! fall into different freespace components of the map, the contract is broken. Local: if the
//! running monitor's straight sweep from where the disk is, or a later step's, meets a sensed
//! obstacle, the plan is abandoned. After every step its effect (the planned configuration
//! after it) is compared with the backend's state within [`RunOptions::effect`]; a miss, or a
//! plan that ends without the goal holding, is a replan too. Every replan has a
//! [`ReplanCause`]: `contract-broken`, `effect-not-reached`, `behaviour-refused` (a transitional
//! behaviour the robot refused), `stall` (a motion that makes no progress). The deliberative
//! layer replans from the actual state with the updated map (the sensed obstacles become static
//! bodies of the new problem: see [`super::replan`]).
//!
//! The executive's parts: [`monitor`] (the map, perception and the contract monitors),
//! [`straight`] (straight motions and the final approach), [`reactive`] (walking and pushing
//! with the reactive layer, stall detection), [`route`] (the route executor, `--executor route`),
//! [`replanning`] (the loop: plan, execute step by step, replan), [`trace`] (the `c3c-run/1`
//! document). Steps are classified by [`c3c_task::steps`]; plans come from
//! [`super::deliberation`], the executive's one door to the planning pipeline.

mod guard;
mod monitor;
mod reactive;
mod replanning;
mod route;
mod straight;
pub mod trace;

pub use c3c_formats::run::{
    Event, PlanRecord, PushError, ReplanCause, ReplanCauses, RunEnd, RunOutcome,
};
pub use replanning::execute;
pub use route::Executor;
pub use straight::ON_LINE_DONE;

use super::unknown::Cylinder;
use super::{Backend, Transition};
use c3c_geometry::{Point, Pose};
use c3c_model::world::Role;
use c3c_providers::contracts::Mode;
use c3c_reactive::ReactiveParams;
use c3c_task::provider::Monitor;
use c3c_task::steps::{classify_step, StepKind};
use c3c_task::{Config, Instance};
use std::fmt::Write as _;
use std::time::Duration;

#[derive(Clone, Debug)]
pub struct RunOptions {
    pub mode: Mode,
    pub seed: u64,
    /// Planning time limit of the first plan.
    pub plan_timeout: Duration,
    /// When the first plan's time limit started (`c3c run`: the start of the command, so its
    /// compile counts); `None`: when its search starts.
    pub plan_clock: Option<std::time::Instant>,
    /// Planning time limit of each replan (at most `plan_timeout`; default 10 s). A replan runs
    /// on a problem the first plan never saw, often one the sensed obstacles made infeasible:
    /// the proofs of "no plan" ([`c3c_search::proofs::before_search`], run by every plan) end
    /// those they can prove at once (run end `replan-infeasible`); the others end at this limit
    /// or the sample budget (`replan-unsolved`) instead of the first plan's whole time limit.
    pub replan_timeout: Duration,
    /// Sample budget per (re)plan (`None`: only the time limit).
    pub plan_max_samples: Option<u64>,
    pub max_replans: usize,
    /// Simulated time limit of the whole run, seconds.
    pub sim_limit: f64,
    pub reactive: ReactiveParams,
    /// What drives Walk and Push-Walk under global contracts (`--executor`).
    pub executor: Executor,
    /// Control periods between two scans of the range sensor.
    pub sense_every: usize,
    /// The reactive layer hands over to the final straight approach this close to the target.
    pub tolerance: f64,
    /// Sensed obstacles are grown by this much in the map (localisation error).
    pub grow: f64,
    /// How far a step's effect may be from the plan's before the executive replans.
    pub effect: EffectTolerance,
}

/// How far the state a step reaches may be from the step's planned effect (its `after`
/// configuration) before the executive replans from the actual state (cause
/// `effect-not-reached`). Supports and the grasp must match exactly.
#[derive(Clone, Debug)]
pub struct EffectTolerance {
    /// The robot's position, metres. The default is the reactive hand-over tolerance
    /// ([`RunOptions::tolerance`]): a walk whose straight approach is not clear stops that close.
    pub robot_position: f64,
    /// The robot's heading, radians (2 degrees). Every behaviour ends at its target's heading:
    /// a walk with its final turn in place (`Exec::face`), a Push-Walk with its turn about the
    /// pair's disk centre, Mount and the jumps with their own final turns.
    pub robot_heading: f64,
    /// A moved body's position, metres (issue 9: 2 cm).
    pub body_position: f64,
    /// A moved body's heading, radians (issue 9: 2 degrees).
    pub body_heading: f64,
}

impl Default for EffectTolerance {
    fn default() -> Self {
        EffectTolerance {
            robot_position: 0.1,
            robot_heading: 2f64.to_radians(),
            body_position: 0.02,
            body_heading: 2f64.to_radians(),
        }
    }
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            mode: Mode::Global,
            seed: 0,
            plan_timeout: Duration::from_secs(60),
            plan_clock: None,
            replan_timeout: Duration::from_secs(10),
            plan_max_samples: None,
            max_replans: 10,
            sim_limit: 1200.0,
            reactive: ReactiveParams::default(),
            executor: Executor::Reactive,
            sense_every: 10,
            tolerance: 0.1,
            grow: 0.05,
            effect: EffectTolerance::default(),
        }
    }
}

/// What a run did: its plans, events, the obstacles sensed and the outcome.
pub struct Run {
    pub plans: Vec<PlanRecord>,
    pub events: Vec<Event>,
    pub sensed: Vec<Cylinder>,
    pub outcome: RunOutcome,
}

/// Why a behaviour stopped early.
enum Stop {
    /// The contract broke, the robot refused or stalled, or an effect was not reached: replan.
    Replan(ReplanCause, String),
    /// The run cannot go on.
    Fail(String),
}

struct Exec<'a, B: Backend> {
    b: &'a mut B,
    opts: &'a RunOptions,
    events: Vec<Event>,
    /// Obstacles in the map (detection id -> cylinder), in the order sensed.
    sensed: Vec<(usize, Cylinder)>,
    /// How many of `sensed` the current instance's world contains.
    in_world: usize,
    /// Set when a scan adds obstacles; cleared by the monitor.
    fresh: bool,
    steps: u64,
    ctl_time: f64,
    ctl_max: f64,
    contract_breaks: usize,
    /// Control steps where the safety filter stopped the robot's forward motion.
    filtered: u64,
    /// Motions driven by the route executor (`--executor route`).
    fallbacks: u64,
    /// Control periods since the last scan.
    since_sense: usize,
    /// The contract monitors of the running step.
    watch: Watch,
    /// The pushed bodies' errors at the end of each push step.
    push_errors: Vec<PushError>,
}

/// The contract monitors of the running step (from [`c3c_task::monitors::step_monitors`]) and
/// how their planned disks map to where the robot actually is.
#[derive(Clone, Debug, Default)]
struct Watch {
    /// The running step's monitors: checked from where the disk is now to its target.
    running: Vec<Monitor>,
    /// The later steps' monitors, as planned (local contracts only: their straight sweeps).
    later: Vec<Monitor>,
    /// The robot's planned pose before the step: a running monitor's disk rides with the robot
    /// (it is the robot's disk or the pushed pair's), so its `from` is carried by
    /// `actual robot pose ∘ planned⁻¹`.
    planned_from: Pose,
    /// The step's target as planned (the robot's pose after it) and as executed (re-expressed
    /// on the body it belongs to): a running monitor's `to` is carried by `actual ∘ planned⁻¹`.
    planned_to: Pose,
    actual_to: Pose,
}

/// The point a drive tracks: the robot's centre, or with `offset` (a point in the robot's
/// frame, the pushed pair's disk centre) that point.
fn tracked(p: &Pose, offset: Option<Point>) -> Point {
    match offset {
        Some(o) => p.apply(o),
        None => p.xy(),
    }
}

/// Distance between two points (the kernel's, under the name the executive's code uses).
fn dist(a: Point, b: Point) -> f64 {
    c3c_geometry::Vec2::dist(a, b)
}

use c3c_geometry::predicates::point_segment_distance as seg_point_distance;

impl<'a, B: Backend> Exec<'a, B> {
    fn event(&mut self, kind: &str, detail: impl Into<String>) {
        let t = self.b.state().time;
        self.events.push(Event {
            t,
            kind: kind.into(),
            detail: detail.into(),
        });
    }

    fn time_left(&self) -> bool {
        self.b.state().time < self.opts.sim_limit
    }

    /// A target of the plan, re-expressed on the body it is relative to (as planned at `planned`).
    fn reexpress(&self, inst: &Instance, planned: &Config, body: usize, p: Pose) -> Pose {
        let w = &inst.problem.world;
        if w.bodies[body].role != Role::Movable {
            return p;
        }
        let actual = self.b.body_pose(body);
        actual.compose(&planned.poses[body].relative(&p))
    }

    /// Runs one step: `watch` holds its monitors (its targets are filled in here).
    fn run_step(
        &mut self,
        inst: &Instance,
        before: &Config,
        after: &Config,
        mut watch: Watch,
    ) -> Result<(), Stop> {
        let plan = classify_step(before, after)
            .map_err(|e| Stop::Fail(format!("the gait layer cannot execute this step: {e}")))?;
        let s = self.b.state();
        watch.planned_from = before.robot;
        watch.planned_to = after.robot;
        watch.actual_to = match plan {
            StepKind::Grasp { object, contact } => self.reexpress(inst, before, object, contact),
            StepKind::Jump { to, landing } => self.reexpress(inst, before, to, landing),
            _ => self.reexpress(inst, before, s.support, after.robot),
        };
        self.watch = watch;
        match plan {
            StepKind::Idle => Ok(()),
            StepKind::Walk { target } => {
                let t = self.reexpress(inst, before, s.support, target);
                let from = self.reexpress(inst, before, s.support, before.robot);
                self.walk(inst, Some(from), t)
            }
            StepKind::Grasp { object, contact } => {
                let c = self.reexpress(inst, before, object, contact);
                // A pre-contact pose: backed off from the contact, facing the object (global),
                // or on the plan's straight line from the step's planned start to the contact
                // (local: the walk follows that line and Mount's approach continues on it, so
                // the robot stays in the sweep the contract certified).
                let reach = self.b.profile().pre_contact;
                let from = self.reexpress(inst, before, s.support, before.robot);
                let pre = if self.opts.mode == Mode::Local {
                    let d = dist(from.xy(), c.xy());
                    if d <= reach {
                        None
                    } else {
                        let f = (d - reach) / d;
                        Some(Pose::new(
                            from.x + f * (c.x - from.x),
                            from.y + f * (c.y - from.y),
                            c.theta,
                        ))
                    }
                } else {
                    Some(Pose::new(
                        c.x - reach * c.theta.cos(),
                        c.y - reach * c.theta.sin(),
                        c.theta,
                    ))
                };
                if let Some(pre) = pre {
                    self.walk(inst, Some(from), pre)?;
                }
                self.perceive(true);
                self.b
                    .transition(&Transition::Mount { object, contact: c })
                    .map_err(|e| {
                        Stop::Replan(ReplanCause::BehaviourRefused, format!("Mount refused: {e}"))
                    })?;
                self.event(
                    "behaviour",
                    format!("mount `{}`", inst.problem.world.bodies[object].name),
                );
                Ok(())
            }
            StepKind::Release { target, .. } => {
                self.b
                    .transition(&Transition::Dismount)
                    .map_err(|e| Stop::Fail(format!("Dismount refused: {e}")))?;
                self.event("behaviour", "dismount");
                let t = self.reexpress(inst, before, s.support, target);
                let from = self.reexpress(inst, before, s.support, before.robot);
                self.walk(inst, Some(from), t)
            }
            StepKind::Jump { to, landing } => {
                let l = self.reexpress(inst, before, to, landing);
                let b = self
                    .b
                    .transition(&Transition::Jump { to, landing: l })
                    .map_err(|e| {
                        Stop::Replan(ReplanCause::BehaviourRefused, format!("jump refused: {e}"))
                    })?;
                self.event(
                    "behaviour",
                    format!("{} onto `{}`", b.name(), inst.problem.world.bodies[to].name),
                );
                self.perceive(true);
                Ok(())
            }
            StepKind::Push { object, target } => {
                let t = self.reexpress(inst, before, s.support, target);
                self.push(inst, object, t)
            }
        }
    }
}

impl<'a, B: Backend> Exec<'a, B> {
    /// Compares the state the backend reached with the step's planned effect `after` (from
    /// `before`): the robot's support, grasp and position, and the pose of every body the step
    /// moved (targets re-expressed on the bodies they belong to, as the behaviours drive them).
    /// Records the pushed bodies' errors, and an `effect` event with what was reached. Beyond
    /// [`RunOptions::effect`]: a replan from here, cause `effect-not-reached`.
    fn check_effect(
        &mut self,
        inst: &Instance,
        before: &Config,
        after: &Config,
    ) -> Result<(), Stop> {
        let w = &inst.problem.world;
        let tol = &self.opts.effect;
        let s = self.b.state();
        let name = |b: usize| w.bodies[b].name.clone();
        let mut misses: Vec<String> = vec![];
        if s.support != after.robot_on {
            misses.push(format!(
                "the robot stands on `{}`, not `{}`",
                name(s.support),
                name(after.robot_on)
            ));
        }
        if s.holding != after.holding {
            let h =
                |x: Option<usize>| x.map_or("nothing".to_string(), |b| format!("`{}`", name(b)));
            misses.push(format!(
                "the robot holds {}, not {}",
                h(s.holding),
                h(after.holding)
            ));
        }
        let target = self.reexpress(inst, after, after.robot_on, after.robot);
        let d_robot = dist(s.pose.xy(), target.xy());
        if d_robot > tol.robot_position {
            misses.push(format!(
                "the robot is {d_robot:.3} m from its planned position ({:.2}, {:.2})",
                target.x, target.y
            ));
        }
        let dh_robot = c3c_geometry::normalize_angle(s.pose.theta - target.theta).abs();
        if dh_robot > tol.robot_heading {
            misses.push(format!(
                "the robot's heading is {:.1} deg from its planned heading {:.3} (tolerance {:.1} deg)",
                dh_robot.to_degrees(),
                target.theta,
                tol.robot_heading.to_degrees()
            ));
        }
        let mut reached = format!(
            "robot at ({:.3}, {:.3}, {:.3}) on `{}`, {:.3} m and {:.2} deg from plan",
            s.pose.x,
            s.pose.y,
            s.pose.theta,
            name(s.support),
            d_robot,
            dh_robot.to_degrees()
        );
        for b in 0..w.bodies.len() {
            if w.bodies[b].role != Role::Movable || b >= before.poses.len() {
                continue;
            }
            let (p0, p1) = (before.poses[b], after.poses[b]);
            let moved = p0.distance_xy(&p1) > 1e-9
                || c3c_geometry::normalize_angle(p1.theta - p0.theta).abs() > 1e-9;
            if !moved {
                continue;
            }
            let planned = match after.on.get(b).copied().flatten() {
                Some(support) => self.reexpress(inst, after, support, p1),
                None => p1,
            };
            let actual = self.b.body_pose(b);
            let dp = dist(actual.xy(), planned.xy());
            let dh = c3c_geometry::normalize_angle(actual.theta - planned.theta).abs();
            // Rounded to 1e-6 (metres, degrees), like the outcome's other figures.
            let round = |x: f64| (x * 1e6).round() / 1e6;
            self.push_errors.push(PushError {
                body: name(b),
                position_m: round(dp),
                heading_deg: round(dh.to_degrees()),
            });
            let _ = write!(
                reached,
                "; `{}` at ({:.3}, {:.3}, {:.3}), {:.3} m and {:.2} deg from plan",
                name(b),
                actual.x,
                actual.y,
                actual.theta,
                dp,
                dh.to_degrees()
            );
            if dp > tol.body_position || dh > tol.body_heading {
                misses.push(format!(
                    "`{}` is {dp:.3} m and {:.1} deg from its planned pose (tolerance {} m, {:.1} deg)",
                    name(b),
                    dh.to_degrees(),
                    tol.body_position,
                    tol.body_heading.to_degrees()
                ));
            }
        }
        self.event("effect", reached);
        if misses.is_empty() {
            return Ok(());
        }
        let msg = format!("effect not reached: {}", misses.join("; "));
        self.event("effect-not-reached", msg.clone());
        Err(Stop::Replan(ReplanCause::EffectNotReached, msg))
    }
}
