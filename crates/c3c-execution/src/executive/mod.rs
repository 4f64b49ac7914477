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
//! * it holds a body that moves: **Push-Walk** the robot-object pair to the step's target;
//! * only its pose changes: **Walk** to the target.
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
//! **Contracts and replanning.** Newly sensed obstacles are added to the robot's map. Global: if
//! the robot (or the pair) and its current target fall into different freespace components of
//! the map, the contract is broken. Local: if the rest of the running step's straight line, or
//! a later step's waypoint on the same support, meets a sensed obstacle, the plan is abandoned.
//! Either way the deliberative layer replans from the current state with the updated map (the
//! sensed obstacles become static bodies of the new problem: see [`super::replan`]). A
//! transitional behaviour the robot refuses (a jump too long after an imprecise push, say), or a
//! walk that makes no progress, also triggers a replan.

//!
//! The executive's parts: [`monitor`] (the map, perception and the contract monitors),
//! [`straight`] (straight motions and the final approach), [`reactive`] (walking and pushing
//! with the reactive layer, stall detection), [`route`] (the route executor, `--executor route`),
//! [`replanning`] (the loop: plan, execute step by step, replan), [`trace`] (the `c3c-run/1`
//! document). Steps are classified by [`c3c_task::steps`]; plans come from
//! [`super::deliberation`], the executive's one door to the planning pipeline.

mod monitor;
mod reactive;
mod replanning;
mod route;
mod straight;
pub mod trace;

pub use c3c_formats::run::{Event, PlanRecord, RunOutcome};
pub use replanning::execute;
pub use route::Executor;

use super::unknown::Cylinder;
use super::{Backend, Transition};
use c3c_geometry::{Point, Pose};
use c3c_model::world::Role;
use c3c_providers::contracts::Mode;
use c3c_reactive::ReactiveParams;
use c3c_task::steps::{classify_step, StepKind};
use c3c_task::{Config, Instance};
use std::time::Duration;

#[derive(Clone, Debug)]
pub struct RunOptions {
    pub mode: Mode,
    pub seed: u64,
    /// Planning time limit per (re)plan.
    pub plan_timeout: Duration,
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
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            mode: Mode::Global,
            seed: 0,
            plan_timeout: Duration::from_secs(60),
            plan_max_samples: None,
            max_replans: 10,
            sim_limit: 1200.0,
            reactive: ReactiveParams::default(),
            executor: Executor::Reactive,
            sense_every: 10,
            tolerance: 0.1,
            grow: 0.05,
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
    /// The contract broke (or the robot refused or stalled): replan.
    Replan(String),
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
    /// The map's planned poses of bodies, to re-express targets: (body, planned pose).
    since_sense: usize,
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

    fn run_step(
        &mut self,
        inst: &Instance,
        before: &Config,
        after: &Config,
        rest: &[(Point, Point, f64)],
    ) -> Result<(), Stop> {
        let plan = classify_step(before, after)
            .map_err(|e| Stop::Fail(format!("the gait layer cannot execute this step: {e}")))?;
        let s = self.b.state();
        match plan {
            StepKind::Idle => Ok(()),
            StepKind::Walk { target } => {
                let t = self.reexpress(inst, before, s.support, target);
                let from = self.reexpress(inst, before, s.support, before.robot);
                self.walk(inst, Some(from), t, rest)
            }
            StepKind::Grasp { object, contact } => {
                let c = self.reexpress(inst, before, object, contact);
                // A pre-contact pose: backed off from the contact, facing the object (global),
                // or on the plan's straight line (local).
                let here = s.pose.xy();
                let reach = self.b.profile().pre_contact;
                let pre = if self.opts.mode == Mode::Local {
                    let d = dist(here, c.xy());
                    if d <= reach {
                        None
                    } else {
                        let f = (d - reach) / d;
                        Some(Pose::new(
                            here[0] + f * (c.x - here[0]),
                            here[1] + f * (c.y - here[1]),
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
                    let from = self.reexpress(inst, before, s.support, before.robot);
                    self.walk(inst, Some(from), pre, rest)?;
                }
                self.perceive(true);
                self.b
                    .transition(&Transition::Mount { object, contact: c })
                    .map_err(|e| Stop::Replan(format!("Mount refused: {e}")))?;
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
                self.walk(inst, Some(from), t, rest)
            }
            StepKind::Jump { to, landing } => {
                let l = self.reexpress(inst, before, to, landing);
                let b = self
                    .b
                    .transition(&Transition::Jump { to, landing: l })
                    .map_err(|e| Stop::Replan(format!("{} refused: {e}", "jump")))?;
                self.event(
                    "behaviour",
                    format!("{} onto `{}`", b.name(), inst.problem.world.bodies[to].name),
                );
                self.perceive(true);
                Ok(())
            }
            StepKind::Push { object, target } => {
                let t = self.reexpress(inst, before, s.support, target);
                self.push(inst, object, t, rest)
            }
        }
    }
}
