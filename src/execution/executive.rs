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
//! layer ([`crate::reactive::Controller`]) toward the target (the robot's centre as a unicycle;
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

use super::replan::{self, Source};
use super::unknown::Cylinder;
use super::{Backend, Behaviour, Detection, Transition};
use crate::compile::{Config, Instance, State, Value};
use crate::contracts::{pair_disk, Mode};
use crate::geometry::predicates::point_segment_distance;
use crate::geometry::{normalize_angle, Freespace, Point, Polygon, Pose, Vec2};
use crate::model::world::Role;
use crate::planning::{Options, Planner, Status};
use crate::reactive::{point_inputs, Controller, ReactiveParams};
use crate::syntax::ast::Problem as AstProblem;
use serde::Serialize;
use serde_json::{json, Value as Json};
use std::time::{Duration, Instant};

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
            sense_every: 10,
            tolerance: 0.1,
            grow: 0.05,
        }
    }
}

/// One plan of the run (the first, or a replan).
#[derive(Clone, Debug, Serialize)]
pub struct PlanRecord {
    pub time: f64,
    pub reason: String,
    pub planning_time_s: f64,
    pub node_expansions: u64,
    pub steps: usize,
    /// The `c3c-plan/1` document.
    pub plan: Json,
    /// The problem text planned (replans only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub problem: Option<String>,
}

#[derive(Clone, Debug, Serialize)]
pub struct Event {
    pub t: f64,
    pub kind: String,
    pub detail: String,
}

#[derive(Clone, Debug, Default, Serialize)]
pub struct RunOutcome {
    pub reached_goal: bool,
    pub collisions: usize,
    pub replans: usize,
    /// Contract breaks detected by the monitor (each led to a replan or the end).
    pub contract_breaks: usize,
    pub min_clearance: f64,
    pub min_clearance_known: f64,
    pub min_clearance_unknown: f64,
    pub sim_time_s: f64,
    pub distance: f64,
    pub steps_executed: usize,
    pub planning_time_s: f64,
    pub unknown_obstacles: usize,
    pub sensed_obstacles: usize,
    /// Mean and largest wall-clock time of one reactive control step, microseconds.
    pub control_steps: u64,
    pub control_step_mean_us: f64,
    pub control_step_max_us: f64,
    /// Control steps where the safety filter held the robot back (the reactive layer's command
    /// would have entered an obstacle of the map).
    pub safety_stops: u64,
    /// Motions the reactive layer could not finish, completed along a shortest route of the
    /// map's component with straight segments.
    pub route_fallbacks: u64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
}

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
    /// Motions finished by the route fallback.
    fallbacks: u64,
    /// The map's planned poses of bodies, to re-express targets: (body, planned pose).
    since_sense: usize,
}

/// What a step asks of the robot.
#[derive(Clone, Debug)]
enum Plan {
    Walk { target: Pose },
    Grasp { object: usize, contact: Pose },
    Release { target: Pose },
    Jump { to: usize, landing: Pose },
    Push { object: usize, target: Pose },
    Nothing,
}

fn classify(before: &Config, after: &Config) -> Result<Plan, String> {
    let moved = before.robot.distance_xy(&after.robot) > 1e-9
        || normalize_angle(before.robot.theta - after.robot.theta).abs() > 1e-9;
    match (before.holding, after.holding) {
        (None, Some(m)) => {
            if before.robot_on != after.robot_on {
                return Err("the step grasps and changes support at once".into());
            }
            return Ok(Plan::Grasp {
                object: m,
                contact: after.robot,
            });
        }
        (Some(_), None) => {
            if before.robot_on != after.robot_on {
                return Err("the step releases and changes support at once".into());
            }
            return Ok(Plan::Release {
                target: after.robot,
            });
        }
        (Some(a), Some(b)) if a != b => {
            return Err("the step swaps the held object".into());
        }
        _ => {}
    }
    if before.robot_on != after.robot_on {
        if before.holding.is_some() {
            return Err("the step jumps while holding an object".into());
        }
        return Ok(Plan::Jump {
            to: after.robot_on,
            landing: after.robot,
        });
    }
    if let Some(m) = after.holding {
        if before.poses[m].distance_xy(&after.poses[m]) > 1e-9
            || normalize_angle(before.poses[m].theta - after.poses[m].theta).abs() > 1e-9
        {
            return Ok(Plan::Push {
                object: m,
                target: after.robot,
            });
        }
    }
    let others = (0..before.poses.len())
        .any(|b| Some(b) != after.holding && before.poses[b].distance_xy(&after.poses[b]) > 1e-9);
    if others {
        return Err("the step moves a body the robot does not hold".into());
    }
    Ok(if moved {
        Plan::Walk {
            target: after.robot,
        }
    } else {
        Plan::Nothing
    })
}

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

    /// Scans when due; adds new detections to the map. Returns whether something new was seen.
    fn perceive(&mut self, force: bool) {
        self.since_sense += 1;
        if !force && self.since_sense < self.opts.sense_every {
            return;
        }
        self.since_sense = 0;
        let dets: Vec<Detection> = self.b.sense();
        for d in dets {
            if self.sensed.iter().any(|(id, _)| *id == d.id) {
                continue;
            }
            let c = Cylinder {
                x: d.centre[0],
                y: d.centre[1],
                radius: d.radius,
                support: d.support,
                on: None,
            };
            self.event(
                "sensed",
                format!(
                    "unknown obstacle at ({:.2}, {:.2}), radius {:.2} m ({} readings)",
                    c.x, c.y, c.radius, d.hits
                ),
            );
            self.sensed.push((d.id, c));
            self.fresh = true;
        }
    }

    /// Sensed obstacles not yet in the instance's world, on `support`.
    fn new_sensed(&self, support: usize) -> Vec<Cylinder> {
        self.sensed[self.in_world..]
            .iter()
            .map(|(_, c)| c.clone())
            .filter(|c| c.support == support)
            .collect()
    }

    fn new_sensed_disks(&self, support: usize) -> Vec<(Point, f64)> {
        self.new_sensed(support)
            .iter()
            .map(|c| (c.centre(), c.radius + self.opts.grow))
            .collect()
    }

    /// The map's footprints of the bodies on `support`, except `except`, at their current poses.
    fn map_obstacles(
        &self,
        inst: &Instance,
        support: usize,
        except: Option<usize>,
    ) -> Vec<Polygon> {
        let w = &inst.problem.world;
        (0..w.bodies.len())
            .filter(|b| *b != support && Some(*b) != except && w.bodies[*b].on == Some(support))
            .map(|b| w.bodies[b].polygon.transformed(&self.pose_of(inst, b)))
            .collect()
    }

    fn pose_of(&self, inst: &Instance, b: usize) -> Pose {
        let w = &inst.problem.world;
        if w.bodies[b].role == Role::Movable {
            self.b.body_pose(b)
        } else {
            w.bodies[b].pose
        }
    }

    fn support_footprint(&self, inst: &Instance, s: usize) -> Polygon {
        inst.problem.world.bodies[s]
            .polygon
            .transformed(&self.pose_of(inst, s))
    }

    /// The global contract of the running motion, on the map: `from` and `to` in one component
    /// of the freespace of a disk of `radius` on `support` (sensed obstacles included).
    fn global_ok(
        &self,
        inst: &Instance,
        support: usize,
        except: Option<usize>,
        radius: f64,
        from: Point,
        to: Point,
    ) -> bool {
        let mut obs = self.map_obstacles(inst, support, except);
        for c in self.new_sensed(support) {
            obs.push(super::unknown::footprint(&c, self.opts.grow));
        }
        let f = Freespace::compute(&self.support_footprint(inst, support), radius, &obs);
        // The robot may stand a little inside the conservative freespace (it touches things).
        let a = f
            .component_of(from, 1e-6)
            .or_else(|| nearest_component(&f, from, 0.05));
        let b = f.component_of(to, 1e-6);
        matches!((a, b), (Some(x), Some(y)) if x == y)
    }

    /// The local contract: the straight segments of the rest of the plan stay clear of the
    /// sensed obstacles.
    fn local_ok(&self, support: usize, segments: &[(Point, Point, f64)]) -> bool {
        let disks = self.new_sensed_disks(support);
        segments.iter().all(|(a, b, r)| {
            disks
                .iter()
                .all(|(c, rc)| point_segment_distance(*c, *a, *b) >= rc + r)
        })
    }

    /// Checks the running contract when something new was sensed.
    fn monitor(&mut self, check: &dyn Fn(&Self) -> bool, what: &str) -> Result<(), Stop> {
        if !self.fresh {
            return Ok(());
        }
        self.fresh = false;
        if check(self) {
            return Ok(());
        }
        self.contract_breaks += 1;
        let msg = format!("contract broken: {what}");
        self.event("contract-broken", msg.clone());
        Err(Stop::Replan(msg))
    }

    /// Drives the robot straight to `to`: turns in place onto the line, then follows it (steering
    /// back onto it), to within 2 mm. Commands are deadbeat (what one control period can do);
    /// the gait layer saturates them.
    fn straight_walk(
        &mut self,
        to: Point,
        monitor: &dyn Fn(&Self) -> bool,
        what: &str,
    ) -> Result<(), Stop> {
        let s0 = self.b.state();
        let a = s0.pose.xy();
        let len = a.dist(to);
        if len < 0.002 {
            return Ok(());
        }
        let u = [(to[0] - a[0]) / len, (to[1] - a[1]) / len];
        let th_line = u[1].atan2(u[0]);
        let dt = self.b.period();
        let start = s0.time;
        let limit = 30.0 + 4.0 * len / 0.5;
        let mut aligned = false;
        loop {
            let s = self.b.state();
            let p = s.pose;
            let rel = [p.x - a[0], p.y - a[1]];
            let along = rel[0] * u[0] + rel[1] * u[1];
            let ct = u[0] * rel[1] - u[1] * rel[0];
            let remaining = len - along;
            if p.xy().dist(to) < 0.002 || remaining < 1e-4 {
                return Ok(());
            }
            if s.time - start > limit || !self.time_left() {
                return Err(Stop::Replan(format!(
                    "the walk to ({:.2}, {:.2}) made no progress",
                    to[0], to[1]
                )));
            }
            let th_des = th_line - (ct / 0.3).atan();
            let err = normalize_angle(th_des - p.theta);
            if err.abs() < 1e-9 {
                aligned = true;
            }
            let (v, w) = if !aligned || err.abs() > 0.05 {
                aligned = false;
                (0.0, err / dt)
            } else {
                (remaining / dt, err / dt)
            };
            self.b.command(Behaviour::Walk, v, w);
            self.perceive(false);
            self.monitor(monitor, what)?;
        }
    }

    /// Moves a point rigid with the robot (at `offset` in its frame) straight to `to`.
    fn straight_push(
        &mut self,
        offset: Point,
        to: Point,
        monitor: &dyn Fn(&Self) -> bool,
        what: &str,
    ) -> Result<(), Stop> {
        let start = self.b.state().time;
        let c0 = self.b.state().pose.apply(offset);
        let limit = 30.0 + 4.0 * c0.dist(to) / 0.25;
        loop {
            let s = self.b.state();
            let c = s.pose.apply(offset);
            let d = c.dist(to);
            if d < 0.002 {
                return Ok(());
            }
            if s.time - start > limit || !self.time_left() {
                return Err(Stop::Replan("the push made no progress".into()));
            }
            let k = 1.5;
            let u = [k * (to[0] - c[0]), k * (to[1] - c[1])];
            let (v, w) = point_inputs(s.pose.theta, offset, u);
            self.b.command(Behaviour::PushWalk, v, w);
            self.perceive(false);
            self.monitor(monitor, what)?;
        }
    }

    fn timed<T>(&mut self, f: impl FnOnce() -> T) -> T {
        let t0 = Instant::now();
        let out = f();
        let dt = t0.elapsed().as_secs_f64();
        self.steps += 1;
        self.ctl_time += dt;
        self.ctl_max = self.ctl_max.max(dt);
        out
    }

    /// Walks the robot to `target` on its support: reactive (global) or straight (local).
    fn walk(
        &mut self,
        inst: &Instance,
        planned_from: Option<Pose>,
        target: Pose,
        rest: &[(Point, Point, f64)],
    ) -> Result<(), Stop> {
        let s = self.b.state();
        let support = s.support;
        let r = inst.problem.world.robot.radius;
        let to = target.xy();
        let from = s.pose.xy();
        let what = format!(
            "the robot and its target ({:.2}, {:.2}) are no longer connected",
            to[0], to[1]
        );
        if self.opts.mode == Mode::Local {
            // Off the plan's line (after a Dismount's back-off, or a push that turned the robot):
            // go straight from here if the map says it is clear, else back to the plan's start
            // if both legs are clear, else the local contract is broken.
            let off_line = planned_from.is_some_and(|p0| from.dist(p0.xy()) > 0.002);
            if off_line && !self.straight_clear(inst, support, None, r, from, to) {
                let rejoin = planned_from.map(|p| p.xy()).filter(|p0| {
                    self.straight_clear(inst, support, None, r, from, *p0)
                        && self.straight_clear(inst, support, None, r, *p0, to)
                });
                match rejoin {
                    Some(p0) => {
                        self.event("rejoin", "back to the start of the plan's line");
                        self.straight_walk(p0, &|_: &Self| true, "")?;
                    }
                    None => {
                        self.contract_breaks += 1;
                        let msg = "contract broken: the robot is off the plan's line and the straight way is not clear".to_string();
                        self.event("contract-broken", msg.clone());
                        return Err(Stop::Replan(msg));
                    }
                }
            }
            let from = self.b.state().pose.xy();
            let mut segs = vec![(from, to, r)];
            segs.extend_from_slice(rest);
            let check = move |e: &Self| e.local_ok(support, &segs);
            let what = "a waypoint of the plan meets a sensed obstacle";
            self.monitor(&check, what)?;
            // Re-checked as the robot moves: only the segment still ahead matters.
            return self.straight_walk(
                to,
                &|e: &Self| {
                    let here = e.b.state().pose.xy();
                    let mut segs = vec![(here, to, r)];
                    segs.extend_from_slice(rest);
                    e.local_ok(support, &segs)
                },
                what,
            );
        }
        let check = move |e: &Self| {
            let here = e.b.state().pose.xy();
            e.global_ok(inst, support, None, r, here, to)
        };
        self.monitor(&check, &what)?;
        let obstacles = self.map_obstacles(inst, support, None);
        let foot = self.support_footprint(inst, support);
        let mut ctl = match Controller::new(&foot, &obstacles, r, from, &self.opts.reactive) {
            Ok(c) => c,
            Err(e) => {
                self.event(
                    "reactive-unavailable",
                    format!("the reactive layer cannot drive here: {e}"),
                );
                return self.route_fallback(inst, None, r, to, &check, &what);
            }
        };
        self.reactive_drive(inst, &mut ctl, None, to, &check, &what)?;
        self.settle(inst, support, None, r, None, to, &check, &what)
    }

    /// The last few centimetres of a walk (`offset` None) or push (the pair's disk centre):
    /// straight to `to` if the map says the way is clear; else, farther than the tolerance, a
    /// replan from here; else done where it stands.
    #[allow(clippy::too_many_arguments)]
    fn settle(
        &mut self,
        inst: &Instance,
        support: usize,
        except: Option<usize>,
        radius: f64,
        offset: Option<Point>,
        to: Point,
        check: &dyn Fn(&Self) -> bool,
        what: &str,
    ) -> Result<(), Stop> {
        let pose = self.b.state().pose;
        let (here, who) = match offset {
            Some(o) => (pose.apply(o), "the pushed pair"),
            None => (pose.xy(), "the robot"),
        };
        if self.straight_clear(inst, support, except, radius, here, to) {
            match offset {
                Some(o) => self.straight_push(o, to, check, what)?,
                None => self.straight_walk(to, check, what)?,
            }
        } else if here.dist(to) > self.opts.tolerance {
            // Too far to count as arrived: plan again from here.
            return Err(Stop::Replan(format!(
                "{who} stopped {:.2} m short of its target ({:.2}, {:.2})",
                here.dist(to),
                to[0],
                to[1]
            )));
        } else {
            self.event(
                "approach-skipped",
                format!("the straight approach of {who} is not clear; stopping short"),
            );
        }
        Ok(())
    }

    fn straight_clear(
        &self,
        inst: &Instance,
        support: usize,
        except: Option<usize>,
        r: f64,
        a: Point,
        b: Point,
    ) -> bool {
        let mut obs = self.map_obstacles(inst, support, except);
        for c in self.new_sensed(support) {
            obs.push(super::unknown::footprint(&c, self.opts.grow));
        }
        let sw = crate::geometry::SweepWorld::new(&self.support_footprint(inst, support), &obs);
        sw.capsule_free(a, b, r - 1e-6)
    }

    /// Runs the reactive controller until the controlled point is within tolerance of `to`.
    /// `offset`: the pair's disk centre in the robot frame (Push-Walk), or `None` (Walk).
    fn reactive_drive(
        &mut self,
        inst: &Instance,
        ctl: &mut Controller,
        offset: Option<Point>,
        to: Point,
        check: &dyn Fn(&Self) -> bool,
        what: &str,
    ) -> Result<(), Stop> {
        let point = |p: &Pose| match offset {
            Some(o) => p.apply(o),
            None => p.xy(),
        };
        // Start and target where the controller can work.
        let here = point(&self.b.state().pose);
        if !ctl.is_free(here) {
            match ctl.nearest_free(here, 0.2) {
                Some(q) => {
                    self.event(
                        "reactive-start",
                        format!(
                            "stepping {:.3} m to where the reactive layer can start",
                            here.dist(q)
                        ),
                    );
                    match offset {
                        Some(o) => self.straight_push(o, q, check, what)?,
                        None => self.straight_walk(q, check, what)?,
                    }
                }
                None => {
                    self.event(
                        "reactive-start",
                        "the robot is too close to an obstacle for the reactive layer",
                    );
                    return self.route_fallback(inst, offset, ctl.radius(), to, check, what);
                }
            }
        }
        let goal = match ctl.nearest_free(to, 0.3) {
            Some(g) => g,
            None => {
                // Not in the controller's component (its margin closes a passage the contract's
                // freespace leaves open): the contract's own freespace gives the way.
                self.event(
                    "reactive-target",
                    "the target is not in the reactive layer's component",
                );
                return self.route_fallback(inst, offset, ctl.radius(), to, check, what);
            }
        };
        if self.reactive_to(inst, ctl, offset, goal, self.opts.tolerance, check, what)? {
            return Ok(());
        }
        // Stalled: intermediate targets at the corners of a shortest route in the component.
        let s = self.b.state();
        let here = point(&s.pose);
        let except = s.holding;
        let f = self.map_freespace(Some(inst), s.support, except, ctl.radius());
        let route = f.and_then(|f| route_in(&f, here, goal));
        let Some(route) = route else {
            return self.route_fallback(inst, offset, ctl.radius(), to, check, what);
        };
        self.event(
            "reactive-waypoints",
            format!(
                "the reactive layer stalled; {} intermediate target(s) along a shortest route in the component",
                route.len().saturating_sub(2)
            ),
        );
        let n = route.len();
        for (k, wp) in route.into_iter().enumerate().skip(1) {
            let last = k + 1 == n;
            let target = if last {
                goal
            } else {
                match ctl.nearest_free(wp, 0.3) {
                    Some(q) => q,
                    None => continue,
                }
            };
            let tol = if last { self.opts.tolerance } else { 0.15 };
            if !self.reactive_to(inst, ctl, offset, target, tol, check, what)? {
                return self.route_fallback(inst, offset, ctl.radius(), to, check, what);
            }
        }
        Ok(())
    }

    /// The last resort when the reactive layer stalls twice (or cannot start or reach the
    /// target within its margin): follow a shortest route of the map's
    /// freespace component with straight segments, each monitored against newly sensed
    /// obstacles (a blocked segment recomputes the route, at most 3 times). Counted in the
    /// outcome as `route_fallbacks`.
    fn route_fallback(
        &mut self,
        inst: &Instance,
        offset: Option<Point>,
        radius: f64,
        to: Point,
        check: &dyn Fn(&Self) -> bool,
        what: &str,
    ) -> Result<(), Stop> {
        self.fallbacks += 1;
        let point = |p: &Pose| match offset {
            Some(o) => p.apply(o),
            None => p.xy(),
        };
        for _attempt in 0..3 {
            let s = self.b.state();
            let here = point(&s.pose);
            let support = s.support;
            // With 2 cm to spare where there is room, so that tracking errors touch nothing.
            let route = [radius + 0.02, radius + 0.005, radius]
                .iter()
                .find_map(|r| {
                    let f = self.map_freespace(Some(inst), support, s.holding, *r)?;
                    route_in(&f, here, to)
                });
            let Some(route) = route else {
                break;
            };
            self.event(
                "route-fallback",
                format!(
                    "following a shortest route of {} segment(s) straight",
                    route.len().saturating_sub(1)
                ),
            );
            let mut blocked = false;
            for k in 1..route.len() {
                let wp = route[k];
                let later: Vec<(Point, Point, f64)> = route[k..]
                    .windows(2)
                    .map(|w| (w[0], w[1], radius))
                    .collect();
                // The rest of the route stays clear of what is sensed on the way.
                let seg_ok = |e: &Self| {
                    let here = point(&e.b.state().pose);
                    let mut segs = vec![(here, wp, radius)];
                    segs.extend_from_slice(&later);
                    e.local_ok(support, &segs) && check(e)
                };
                let r = match offset {
                    Some(o) => {
                        self.straight_push(o, wp, &seg_ok, "a sensed obstacle blocks the route")
                    }
                    None => self.straight_walk(wp, &seg_ok, "a sensed obstacle blocks the route"),
                };
                match r {
                    Ok(()) => {}
                    Err(Stop::Replan(m)) if m.contains("blocks the route") && check(self) => {
                        // Still connected: a new route around what was sensed.
                        self.contract_breaks -= 1;
                        blocked = true;
                        break;
                    }
                    Err(e) => return Err(e),
                }
            }
            if !blocked {
                return Ok(());
            }
        }
        let _ = what;
        Err(Stop::Replan(format!(
            "the reactive layer made no progress toward ({:.2}, {:.2})",
            to[0], to[1]
        )))
    }

    /// Drives the controlled point to within `tol` of `goal`; `Ok(false)` if it stalls (no
    /// 5 cm of progress in 15 s, progress measured along a shortest route of the map's
    /// component, recomputed every second, so that a detour is progress) or runs out of time.
    #[allow(clippy::too_many_arguments)]
    fn reactive_to(
        &mut self,
        inst: &Instance,
        ctl: &mut Controller,
        offset: Option<Point>,
        goal: Point,
        tol: f64,
        check: &dyn Fn(&Self) -> bool,
        what: &str,
    ) -> Result<bool, Stop> {
        let point = |p: &Pose| match offset {
            Some(o) => p.apply(o),
            None => p.xy(),
        };
        let behaviour = match offset {
            Some(_) => Behaviour::PushWalk,
            None => Behaviour::Walk,
        };
        let s0 = self.b.state();
        let free = self.map_freespace(Some(inst), s0.support, s0.holding, ctl.radius());
        let geodesic = |c: Point| -> f64 {
            let route = free.as_ref().and_then(|f| route_in(f, c, goal));
            match route {
                Some(r) => r.windows(2).map(|w| w[0].dist(w[1])).sum(),
                None => c.dist(goal),
            }
        };
        let mut best = f64::INFINITY;
        let mut best_at = s0.time;
        let mut measured_at = f64::NEG_INFINITY;
        loop {
            let s = self.b.state();
            let c = point(&s.pose);
            let d = c.dist(goal);
            if d < tol.max(0.01) {
                return Ok(true);
            }
            if s.time - measured_at >= 1.0 {
                measured_at = s.time;
                let g = geodesic(c);
                if g < best - 0.05 {
                    best = g;
                    best_at = s.time;
                }
            }
            if s.time - best_at > 15.0 || !self.time_left() {
                return Ok(false);
            }
            let unknown = self.new_sensed_disks(s.support);
            let (mut v, mut w) = match offset {
                None => self.timed(|| ctl.unicycle(c, s.pose.theta, goal, &unknown)),
                Some(o) => {
                    let u = self.timed(|| ctl.holonomic(c, goal, &unknown));
                    point_inputs(s.pose.theta, o, u)
                }
            };
            // Safety filter: never step into what the map says is occupied (the law keeps the
            // robot out in theory; this guards the discretisation and the approximations).
            // The step the gait layer will take: saturated the same way.
            let dt = self.b.period();
            let (vs, ws) = self
                .b
                .limits()
                .saturate(behaviour, v, w, s.holding.is_some());
            let next = super::unicycle_step(&s.pose, vs, ws, dt);
            let np = point(&next);
            let clear = ctl.is_free(np)
                && unknown
                    .iter()
                    .all(|(uc, ur)| np.dist(*uc) >= ur + ctl.radius());
            if !clear {
                self.filtered += 1;
                v = 0.0;
                if w.abs() < 1e-9 {
                    w = 0.5;
                }
            }
            self.b.command(behaviour, v, w);
            self.perceive(false);
            self.monitor(check, what)?;
        }
    }

    /// The map's freespace of a disk of `radius` on `support` (sensed obstacles included).
    fn map_freespace(
        &self,
        inst: Option<&Instance>,
        support: usize,
        except: Option<usize>,
        radius: f64,
    ) -> Option<Freespace> {
        let inst = inst?;
        let mut obs = self.map_obstacles(inst, support, except);
        for c in self.new_sensed(support) {
            obs.push(super::unknown::footprint(&c, self.opts.grow));
        }
        Some(Freespace::compute(
            &self.support_footprint(inst, support),
            radius,
            &obs,
        ))
    }

    fn push(
        &mut self,
        inst: &Instance,
        object: usize,
        target: Pose,
        rest: &[(Point, Point, f64)],
    ) -> Result<(), Stop> {
        let s = self.b.state();
        let support = s.support;
        let w = &inst.problem.world;
        let obj = w.bodies[object]
            .polygon
            .transformed(&self.b.body_pose(object));
        let (local, radius) = pair_disk(w, &s.pose, &obj);
        let to = target.apply(local);
        let what = format!(
            "the pushed pair and its target ({:.2}, {:.2}) are no longer connected",
            to[0], to[1]
        );
        if self.opts.mode == Mode::Local {
            let here = s.pose.apply(local);
            let mut segs = vec![(here, to, radius)];
            segs.extend_from_slice(rest);
            let what = "a waypoint of the plan meets a sensed obstacle";
            self.monitor(&|e: &Self| e.local_ok(support, &segs), what)?;
            return self.straight_push(
                local,
                to,
                &|e: &Self| {
                    let here = e.b.state().pose.apply(local);
                    let mut segs = vec![(here, to, radius)];
                    segs.extend_from_slice(rest);
                    e.local_ok(support, &segs)
                },
                what,
            );
        }
        let check = move |e: &Self| {
            let here = e.b.state().pose.apply(local);
            e.global_ok(inst, support, Some(object), radius, here, to)
        };
        self.monitor(&check, &what)?;
        let obstacles = self.map_obstacles(inst, support, Some(object));
        let foot = self.support_footprint(inst, support);
        let here = s.pose.apply(local);
        match Controller::new(&foot, &obstacles, radius, here, &self.opts.reactive) {
            Ok(mut ctl) => self.reactive_drive(inst, &mut ctl, Some(local), to, &check, &what)?,
            Err(e) => {
                self.event(
                    "reactive-unavailable",
                    format!("the reactive layer cannot push here: {e}"),
                );
                return self.route_fallback(inst, Some(local), radius, to, &check, &what);
            }
        }
        self.settle(
            inst,
            support,
            Some(object),
            radius,
            Some(local),
            to,
            &check,
            &what,
        )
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
        let plan = classify(before, after)
            .map_err(|e| Stop::Fail(format!("the gait layer cannot execute this step: {e}")))?;
        let s = self.b.state();
        match plan {
            Plan::Nothing => Ok(()),
            Plan::Walk { target } => {
                let t = self.reexpress(inst, before, s.support, target);
                let from = self.reexpress(inst, before, s.support, before.robot);
                self.walk(inst, Some(from), t, rest)
            }
            Plan::Grasp { object, contact } => {
                let c = self.reexpress(inst, before, object, contact);
                // A pre-contact pose: backed off from the contact, facing the object (global),
                // or on the plan's straight line (local).
                let here = s.pose.xy();
                let reach = 0.35;
                let pre = if self.opts.mode == Mode::Local {
                    let d = here.dist(c.xy());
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
            Plan::Release { target } => {
                self.b
                    .transition(&Transition::Dismount)
                    .map_err(|e| Stop::Fail(format!("Dismount refused: {e}")))?;
                self.event("behaviour", "dismount");
                let t = self.reexpress(inst, before, s.support, target);
                let from = self.reexpress(inst, before, s.support, before.robot);
                self.walk(inst, Some(from), t, rest)
            }
            Plan::Jump { to, landing } => {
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
            Plan::Push { object, target } => {
                let t = self.reexpress(inst, before, s.support, target);
                self.push(inst, object, t, rest)
            }
        }
    }
}

/// A shortest route from `a` to `b` in the component of `a` (or the nearest one within 0.3 m).
/// An end just outside the component (a robot touching an obstacle) is joined to the closest
/// point of the component; `b` must be in the same component.
fn route_in(f: &Freespace, a: Point, b: Point) -> Option<Vec<Point>> {
    use geo::{Closest, ClosestPoint};
    let i = f
        .component_of(a, 1e-6)
        .or_else(|| nearest_component(f, a, 0.3))?;
    let comp = &f.components()[i];
    let snap = |p: Point, within: f64| -> Option<Point> {
        if f.component_of(p, 1e-6) == Some(i) {
            return Some(p);
        }
        match comp.closest_point(&geo::Point::new(p[0], p[1])) {
            Closest::Intersection(q) | Closest::SinglePoint(q)
                if p.dist([q.x(), q.y()]) <= within =>
            {
                Some([q.x(), q.y()])
            }
            _ => None,
        }
    };
    let (sa, sb) = (snap(a, 0.3)?, snap(b, 0.05)?);
    let mut route = crate::geometry::route::shortest_route(comp, sa, sb)?;
    if sa != a {
        route.insert(0, a);
    }
    if sb != b {
        route.push(b);
    }
    Some(route)
}

fn nearest_component(f: &Freespace, p: Point, within: f64) -> Option<usize> {
    (0..f.len())
        .map(|i| (i, f.distance_to_component(i, p)))
        .filter(|(_, d)| *d <= within)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i)
}

/// The straight segments of the plan's later steps on `support` (for the local monitor).
fn later_segments(
    inst: &Instance,
    configs: &[Config],
    from: usize,
    support: usize,
) -> Vec<(Point, Point, f64)> {
    let w = &inst.problem.world;
    let r = w.robot.radius;
    let mut out = vec![];
    for k in from..configs.len().saturating_sub(1) {
        let (a, b) = (&configs[k], &configs[k + 1]);
        if a.robot_on != support || b.robot_on != support {
            break;
        }
        match (a.holding, b.holding) {
            (Some(m), Some(_)) => {
                let obj = w.bodies[m].polygon.transformed(&a.poses[m]);
                let (local, radius) = pair_disk(w, &a.robot, &obj);
                out.push((a.robot.apply(local), b.robot.apply(local), radius));
            }
            _ => out.push((a.robot.xy(), b.robot.xy(), r)),
        }
    }
    out
}

/// The actual configuration in `inst`'s terms, from the backend.
fn actual_config<B: Backend>(inst: &Instance, b: &B, planned: &Config) -> Config {
    let s = b.state();
    let w = &inst.problem.world;
    let mut cfg = planned.clone();
    cfg.robot = s.pose;
    cfg.robot_on = s.support;
    cfg.holding = s.holding;
    for (i, body) in w.bodies.iter().enumerate() {
        if body.role == Role::Movable && i < cfg.poses.len() {
            cfg.poses[i] = b.body_pose(i);
        }
    }
    cfg
}

/// The state of `inst` standing for `cfg` (world-bound variables set from it, the rest from
/// `base`).
pub fn state_of(inst: &Instance, base: &State, cfg: &Config) -> State {
    let mut s = base.clone();
    let w = &inst.problem.world;
    if let Some(g) = inst.pose_var[0] {
        s.0[g] = Value::Pose(cfg.robot);
    }
    if let Some(g) = inst.support_var[0] {
        s.0[g] = Value::Obj(w.object_of_body(cfg.robot_on));
    }
    if let Some(g) = inst.holding_var {
        s.0[g] = match cfg.holding {
            Some(h) => Value::Obj(w.object_of_body(h)),
            None => Value::None,
        };
    }
    for b in 0..w.bodies.len() {
        let o = w.object_of_body(b);
        if let Some(g) = inst.pose_var.get(o).copied().flatten() {
            s.0[g] = Value::Pose(cfg.poses[b]);
        }
        if let (Some(g), Some(on)) = (inst.support_var.get(o).copied().flatten(), cfg.on[b]) {
            s.0[g] = Value::Obj(w.object_of_body(on));
        }
    }
    s
}

/// Whether the goal of `inst` holds in the backend's actual state.
pub fn goal_reached<B: Backend>(inst: &Instance, b: &B, mode: Mode) -> bool {
    let planned = inst.config(&inst.init);
    let cfg = actual_config(inst, b, &planned);
    let state = state_of(inst, &inst.init, &cfg);
    let opts = Options {
        mode,
        ..Options::default()
    };
    Planner::new(inst, &opts)
        .goal_holds(&state)
        .iter()
        .all(|x| *x)
}

/// Plans `inst`; replan `round` k > 0 uses planner seed `seed + k` (so a replan after a stall
/// does not draw the same samples again; still deterministic).
fn plan_once(inst: &Instance, opts: &RunOptions, round: usize) -> (crate::planning::Outcome, Json) {
    let popts = Options {
        mode: opts.mode,
        seed: opts.seed.wrapping_add(round as u64),
        timeout: Some(opts.plan_timeout),
        max_samples: opts.plan_max_samples,
        ..Options::default()
    };
    let (outcome, validation) = crate::driver::plan(inst, &popts);
    let json = crate::driver::plan_json(&crate::driver::PlanRun {
        inst,
        opts: &popts,
        outcome: &outcome,
        validation: &validation,
    });
    (outcome, json)
}

/// Plans `src` and executes the plan on `backend`, replanning when contracts break.
/// `original` is the compiled original problem (its goal decides success).
pub fn execute<B: Backend>(
    src: &Source,
    original: &Instance,
    original_ast: &AstProblem,
    backend: &mut B,
    unknown_count: usize,
    opts: &RunOptions,
) -> Run {
    let mut ex = Exec {
        b: backend,
        opts,
        events: vec![],
        sensed: vec![],
        in_world: 0,
        fresh: false,
        steps: 0,
        ctl_time: 0.0,
        ctl_max: 0.0,
        contract_breaks: 0,
        filtered: 0,
        fallbacks: 0,
        since_sense: 0,
    };
    let mut plans: Vec<PlanRecord> = vec![];
    let mut replans = 0;
    let mut failure: Option<String> = None;
    let mut steps_executed = 0;
    let mut planning_time = 0.0;

    // The current problem: (instance, AST, text). The first is the original.
    let mut owned: Option<(Instance, AstProblem, String)> = None;
    let mut reason = "initial plan".to_string();
    ex.perceive(true);
    'plans: loop {
        let (inst, _ast, _text): (&Instance, &AstProblem, &str) = match &owned {
            Some((i, a, t)) => (i, a, t.as_str()),
            None => (original, original_ast, src.problem_text.as_str()),
        };
        let (outcome, json) = plan_once(inst, opts, replans);
        planning_time += outcome.stats.planning_time_s;
        plans.push(PlanRecord {
            time: ex.b.state().time,
            reason: reason.clone(),
            planning_time_s: outcome.stats.planning_time_s,
            node_expansions: outcome.stats.node_expansions,
            steps: outcome.steps.len(),
            plan: json,
            problem: owned.as_ref().map(|(_, _, t)| t.clone()),
        });
        if outcome.status != Status::Solved {
            let why = outcome.reason.clone().unwrap_or_else(|| "no plan".into());
            ex.event("plan-failed", why.clone());
            failure = Some(format!(
                "the deliberative layer found no plan ({reason}): {why}"
            ));
            break;
        }
        ex.event(
            "plan",
            format!(
                "{} steps, {} expansions ({reason})",
                outcome.steps.len(),
                outcome.stats.node_expansions,
            ),
        );
        let mut configs = vec![inst.config(&inst.init)];
        configs.extend(outcome.steps.iter().map(|s| inst.config(&s.state)));
        let mut states = vec![inst.init.clone()];
        states.extend(outcome.steps.iter().map(|s| s.state.clone()));
        for k in 0..outcome.steps.len() {
            let ga = &inst.actions[outcome.steps[k].action];
            let label = inst.domain.actions[ga.action].name.clone();
            ex.event(
                "step",
                format!(
                    "{} {}",
                    k + 1,
                    inst.value_text_step(&outcome.steps[k], &label)
                ),
            );
            let rest = later_segments(inst, &configs, k + 1, configs[k + 1].robot_on);
            match ex.run_step(inst, &configs[k], &configs[k + 1], &rest) {
                Ok(()) => steps_executed += 1,
                Err(Stop::Fail(e)) => {
                    ex.event("failed", e.clone());
                    failure = Some(e);
                    break 'plans;
                }
                Err(Stop::Replan(why)) => {
                    if replans >= opts.max_replans {
                        failure = Some(format!(
                            "{why}; the replanning budget ({}) is spent",
                            opts.max_replans
                        ));
                        ex.event("failed", failure.clone().unwrap_or_default());
                        break 'plans;
                    }
                    replans += 1;
                    ex.event("replan", why.clone());
                    // The new problem: the world as it is now, with everything sensed.
                    let (text, ast) = match &owned {
                        Some((_, a, t)) => (t.clone(), a.clone()),
                        None => (src.problem_text.clone(), original_ast.clone()),
                    };
                    let cfg = actual_config(inst, &*ex.b, &configs[k]);
                    let state = state_of(inst, &states[k], &cfg);
                    let new: Vec<Cylinder> = ex.sensed[ex.in_world..]
                        .iter()
                        .map(|(_, c)| c.clone())
                        .collect();
                    let current = replan::Current {
                        text: &text,
                        ast: &ast,
                        inst,
                    };
                    let new_text =
                        replan::problem_text(&current, &state, &cfg, &new, opts.grow, replans);
                    let new_src = Source {
                        domain_name: src.domain_name.clone(),
                        domain_text: src.domain_text.clone(),
                        problem_name: format!("{} (replan {replans})", src.problem_name),
                        problem_text: new_text.clone(),
                    };
                    match replan::compile(&new_src) {
                        Ok((i, a)) => {
                            ex.in_world = ex.sensed.len();
                            owned = Some((i, a, new_text));
                            reason = why;
                            continue 'plans;
                        }
                        Err(e) => {
                            let msg = format!("the replanning problem does not compile: {e}");
                            ex.event("failed", msg.clone());
                            failure = Some(msg);
                            break 'plans;
                        }
                    }
                }
            }
        }
        break;
    }
    let reached = failure.is_none() && goal_reached(original, &*ex.b, opts.mode);
    if failure.is_none() && !reached {
        failure =
            Some("the plan was executed but the goal does not hold in the actual state".into());
    }
    let s = ex.b.state();
    let outcome = RunOutcome {
        reached_goal: reached,
        replans,
        contract_breaks: ex.contract_breaks,
        sim_time_s: s.time,
        steps_executed,
        planning_time_s: planning_time,
        unknown_obstacles: unknown_count,
        sensed_obstacles: ex.sensed.len(),
        control_steps: ex.steps,
        control_step_mean_us: if ex.steps > 0 {
            ex.ctl_time / ex.steps as f64 * 1e6
        } else {
            0.0
        },
        control_step_max_us: ex.ctl_max * 1e6,
        safety_stops: ex.filtered,
        route_fallbacks: ex.fallbacks,
        failure,
        ..RunOutcome::default()
    };
    Run {
        plans,
        events: ex.events,
        sensed: ex.sensed.into_iter().map(|(_, c)| c).collect(),
        outcome,
    }
}

impl Instance {
    /// `(action args...)` of a plan step, for events.
    pub fn value_text_step(&self, st: &crate::planning::Step, name: &str) -> String {
        let args: Vec<String> = st.params.iter().map(|v| self.value_text(v)).collect();
        format!("({name} {})", args.join(" "))
    }
}

/// The trace document `c3c-run/1` (the outcome is filled in by the caller's accounting).
pub fn trace_json(run: &Run, extra: Json) -> Json {
    json!({
        "format": "c3c-run/1",
        "plans": run.plans,
        "events": run.events,
        "sensed": run.sensed.iter().map(|c| json!({"x": c.x, "y": c.y, "radius": c.radius})).collect::<Vec<_>>(),
        "outcome": run.outcome,
        "run": extra,
    })
}
