//! Walking and pushing: with local contracts along the plan's straight lines; with global
//! contracts driven by the reactive layer ([`Executor::Reactive`], the default), built from the
//! very freespace component the `motion`/`carry` contract certified, or by the route follower
//! ([`Executor::Route`], selected with `--executor route`). The reactive executor never hands
//! over: if it cannot start, or stalls (no `Profile::stall_progress` along a shortest route in
//! `Profile::stall_s`: 5 cm in 15 s for the Minitaur), that is a *stall* (event `stall`), and
//! the deliberative layer replans.

use super::route::{route_in, Executor};
use super::{dist, Exec, ReplanCause, Stop};
use crate::{Backend, Behaviour};
use c3c_geometry::{Freespace, Point, Polygon, Pose};
use c3c_providers::contracts::{pair_disk, Mode};
use c3c_reactive::controller::START_REACH;
use c3c_reactive::{point_inputs, Controller};
use c3c_task::Instance;
use std::time::Instant;

/// How close the controlled point comes to the inner vertices of a route driven leg by leg
/// ([`Exec::reactive_legs`]), in metres.
pub const LEG_TOLERANCE: f64 = 0.1;

impl<'a, B: Backend> Exec<'a, B> {
    pub(super) fn timed<T>(&mut self, f: impl FnOnce() -> T) -> T {
        let t0 = Instant::now();
        let out = f();
        let dt = t0.elapsed().as_secs_f64();
        self.steps += 1;
        self.ctl_time += dt;
        self.ctl_max = self.ctl_max.max(dt);
        out
    }

    /// Walks the robot to `target` on its support: reactive (global) or straight (local), then
    /// turns it in place to the target's heading ([`Exec::face`]).
    pub(super) fn walk(
        &mut self,
        inst: &Instance,
        planned_from: Option<Pose>,
        target: Pose,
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
            // On the plan's line (within `straight_done` of its start, where the last straight
            // step ended): follow that line, the sweep the contract certified. Off it (after a
            // Dismount's back-off, or a push that turned the robot): go straight from here if
            // the map says it is clear, else back to the plan's start if both legs are clear,
            // else the local contract is broken.
            let done = self.b.profile().straight_done;
            let off_line = planned_from.is_some_and(|p0| dist(from, p0.xy()) > done);
            let mut line = planned_from.map(|p| p.xy());
            if off_line {
                line = Some(from);
                if !self.straight_clear(inst, support, None, r, from, to) {
                    let rejoin = planned_from.map(|p| p.xy()).filter(|p0| {
                        self.straight_clear(inst, support, None, r, from, *p0)
                            && self.straight_clear(inst, support, None, r, *p0, to)
                    });
                    match rejoin {
                        Some(p0) => {
                            self.event("rejoin", "back to the start of the plan's line");
                            self.straight_walk(p0, Some(from), &|_: &Self| true, "")?;
                            line = Some(p0);
                        }
                        None => {
                            self.contract_breaks += 1;
                            let msg = "contract broken: the robot is off the plan's line and the straight way is not clear".to_string();
                            self.event("contract-broken", msg.clone());
                            return Err(Stop::Replan(ReplanCause::ContractBroken, msg));
                        }
                    }
                }
            }
            // The step's monitors, re-checked as the robot moves (only the sweep still ahead
            // matters).
            let check = move |e: &Self| e.contract_ok(inst);
            let what = "a waypoint of the plan meets a sensed obstacle";
            self.monitor(&check, what)?;
            self.straight_walk(to, line.or(Some(from)), &check, what)?;
            return self.face(target.theta, &check, what);
        }
        let check = move |e: &Self| e.contract_ok(inst);
        self.monitor(&check, &what)?;
        if self.opts.executor == Executor::Route {
            self.route_follow(inst, None, r, to, &check, &what)?;
        } else {
            let mut ctl = self.controller(inst, support, None, r, from, to)?;
            self.reactive_drive(inst, &mut ctl, None, to, &check, &what)?;
            self.settle(inst, support, None, r, None, to, &check, &what)?;
        }
        self.face(target.theta, &check, &what)
    }

    /// The reactive controller of a disk of `radius` driving from `start` to `goal` on `support`
    /// (the bodies on it except `except` being its familiar obstacles; its workspace chosen by
    /// conditioning, [`Controller::from_component_toward`]), built from the component of
    /// the contracts' freespace ([`Freespace::compute`], as `motion` and `carry` certify it)
    /// that holds `start` (or the nearest one within 0.3 m). A world the controller cannot be
    /// built for is a stall (a replan): the world is the map as it is now (the bodies where
    /// they stand), not the user's input, so another plan (other targets, another order) may
    /// avoid it; the replanning budget bounds the retries.
    fn controller(
        &mut self,
        inst: &Instance,
        support: usize,
        except: Option<usize>,
        radius: f64,
        start: Point,
        goal: Point,
    ) -> Result<Controller, Stop> {
        let obstacles = self.map_obstacles(inst, support, except);
        let foot: Polygon = self.support_footprint(inst, support);
        let free = Freespace::compute(&foot, radius, &obstacles);
        let i = free
            .component_of(start, 1e-6)
            .or_else(|| super::route::nearest_component(&free, start, 0.3));
        let built = match i {
            Some(i) => Controller::from_component_toward(
                &foot,
                &free.components()[i],
                free.spec(),
                start,
                goal,
                &self.opts.reactive,
            )
            .map(|(c, margin)| {
                if let Some(m) = margin {
                    self.event(
                        "reactive-workspace",
                        format!(
                            "the box around start and target grown by {m} m (better conditioned than the support)"
                        ),
                    );
                }
                c
            }),
            None => Err("the start is in no freespace component".to_string()),
        };
        built.map_err(|e| self.stall(format!("the reactive layer cannot drive here: {e}")))
    }

    /// A stall of the reactive executor: recorded as a `stall` event, and a replan.
    fn stall(&mut self, why: String) -> Stop {
        self.event("stall", why.clone());
        Stop::Replan(ReplanCause::Stall, why)
    }

    pub(super) fn push(
        &mut self,
        inst: &Instance,
        object: usize,
        target: Pose,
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
        let check = move |e: &Self| e.contract_ok(inst);
        if self.opts.mode == Mode::Local {
            let what = "a waypoint of the plan meets a sensed obstacle";
            self.monitor(&check, what)?;
            self.straight_push(inst, local, to, &check, what)?;
            return self.turn_pair(inst, local, target.theta);
        }
        self.monitor(&check, &what)?;
        if self.opts.executor == Executor::Route {
            self.route_follow(inst, Some(local), radius, to, &check, &what)?;
            return self.turn_pair(inst, local, target.theta);
        }
        let here = s.pose.apply(local);
        let mut ctl = self.controller(inst, support, Some(object), radius, here, to)?;
        self.reactive_drive(inst, &mut ctl, Some(local), to, &check, &what)?;
        self.settle(
            inst,
            support,
            Some(object),
            radius,
            Some(local),
            to,
            &check,
            &what,
        )?;
        self.turn_pair(inst, local, target.theta)
    }

    /// Runs the reactive controller until the controlled point is within tolerance of `to`.
    /// `offset`: the pair's disk centre in the robot frame (Push-Walk), or `None` (Walk). A
    /// start or target the controller cannot work from, and a stall, are stalls (a replan).
    pub(super) fn reactive_drive(
        &mut self,
        inst: &Instance,
        ctl: &mut Controller,
        offset: Option<Point>,
        to: Point,
        check: &dyn Fn(&Self) -> bool,
        what: &str,
    ) -> Result<(), Stop> {
        let point = |p: &Pose| super::tracked(p, offset);
        // Start and target where the controller can work.
        let here = point(&self.b.state().pose);
        if !ctl.is_free(here) {
            match ctl.nearest_free(here, 0.2) {
                Some(q) => {
                    self.event(
                        "reactive-start",
                        format!(
                            "stepping {:.3} m to where the reactive layer can start",
                            dist(here, q)
                        ),
                    );
                    match offset {
                        Some(o) => self.straight_push(inst, o, q, check, what)?,
                        None => self.straight_walk(q, None, check, what)?,
                    }
                }
                None => {
                    return Err(self.stall(format!(
                        "the controlled point ({:.2}, {:.2}) is more than 0.2 m from the reactive layer's freespace",
                        here[0], here[1]
                    )));
                }
            }
        }
        let Some(goal) = ctl.nearest_free(to, 0.3) else {
            return Err(self.stall(format!(
                "the target ({:.2}, {:.2}) is more than 0.3 m from the reactive layer's freespace",
                to[0], to[1]
            )));
        };
        if self.reactive_to(inst, ctl, offset, goal, self.opts.tolerance, check, what)? {
            return Ok(());
        }
        if self.reactive_legs(inst, ctl.radius(), offset, to, check, what)? {
            return Ok(());
        }
        let here = point(&self.b.state().pose);
        Err(self.stall(format!(
            "the reactive layer made no progress from ({:.2}, {:.2}) toward ({:.2}, {:.2})",
            here[0], here[1], to[0], to[1]
        )))
    }

    /// After a stall of the whole drive: the drive again, leg by leg along a shortest route of
    /// the map's component from where the controlled point stands to `to`, each leg by the
    /// reactive layer with its own controller ([`Exec::controller`]: the workspace chosen by
    /// measured conditioning, now around the leg's ends). A leg's ends see each other, so the
    /// box around them holds a connected part of the certified component with both, and most
    /// obstacles cross its sides and are merged into them instead of purged through nested pieces
    /// (the cause of the stalls in narrow passages between a movable and a wall, doorways-3-3
    /// seed 0: a 4.5 cm slot between the released object and the doorway's wall). Every leg but
    /// the last ends within [`LEG_TOLERANCE`] of its vertex. `Ok(false)`: a leg stalled too, or
    /// there is no route with more than one leg.
    fn reactive_legs(
        &mut self,
        inst: &Instance,
        radius: f64,
        offset: Option<Point>,
        to: Point,
        check: &dyn Fn(&Self) -> bool,
        what: &str,
    ) -> Result<bool, Stop> {
        let point = |p: &Pose| super::tracked(p, offset);
        let s = self.b.state();
        let here = point(&s.pose);
        let route = self
            .map_freespace(Some(inst), s.support, s.holding, radius)
            .and_then(|f| route_in(&f, here, to));
        let Some(route) = route.filter(|r| r.len() > 2) else {
            return Ok(false);
        };
        self.event(
            "reactive-legs",
            format!(
                "driving the {} legs of a shortest route one by one, each with its own workspace",
                route.len() - 1
            ),
        );
        let legs = route.len() - 1;
        for (k, &g) in route.iter().enumerate().skip(1) {
            let start = point(&self.b.state().pose);
            let mut ctl = self.controller(inst, s.support, s.holding, radius, start, g)?;
            let Some(goal) = ctl.nearest_free(g, START_REACH) else {
                return Ok(false);
            };
            let tol = if k == legs {
                self.opts.tolerance
            } else {
                self.opts.tolerance.max(LEG_TOLERANCE)
            };
            if !self.reactive_to(inst, &mut ctl, offset, goal, tol, check, what)? {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// Drives the controlled point to within `tol` of `goal`; `Ok(false)` if it stalls (no
    /// `stall_progress` of progress in `stall_s` (the backend's profile), progress measured along a shortest route of the map's
    /// component, recomputed every second, so that a detour is progress) or runs out of time.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn reactive_to(
        &mut self,
        inst: &Instance,
        ctl: &mut Controller,
        offset: Option<Point>,
        goal: Point,
        tol: f64,
        check: &dyn Fn(&Self) -> bool,
        what: &str,
    ) -> Result<bool, Stop> {
        let point = |p: &Pose| super::tracked(p, offset);
        let behaviour = match offset {
            Some(_) => Behaviour::PushWalk,
            None => Behaviour::Walk,
        };
        let pf = self.b.profile().clone();
        let s0 = self.b.state();
        let free = self.map_freespace(Some(inst), s0.support, s0.holding, ctl.radius());
        let geodesic = |c: Point| -> f64 {
            let route = free.as_ref().and_then(|f| route_in(f, c, goal));
            match route {
                Some(r) => r.windows(2).map(|w| dist(w[0], w[1])).sum(),
                None => dist(c, goal),
            }
        };
        let guard = offset.and_then(|_| self.held_guard(inst));
        let mut best = f64::INFINITY;
        let mut best_at = s0.time;
        let mut measured_at = f64::NEG_INFINITY;
        loop {
            let s = self.b.state();
            let c = point(&s.pose);
            let d = dist(c, goal);
            if d < tol.max(0.01) {
                return Ok(true);
            }
            if s.time - measured_at >= pf.progress_every_s {
                measured_at = s.time;
                let g = geodesic(c);
                if g < best - pf.stall_progress {
                    best = g;
                    best_at = s.time;
                }
            }
            if s.time - best_at > pf.stall_s || !self.time_left() {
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
            // The turn it substitutes is checked the same way: it moves the controlled point
            // when that is off the robot's centre (the pair's disk centre in Push-Walk, whose
            // disk holds the pushed body), so it is taken only if that step is clear too, else
            // the other way round, else the robot stands still.
            // While pushing, the held body's own footprint is checked too ([`HeldGuard`]).
            let dt = self.b.period();
            let holding = s.holding.is_some();
            let limits = self.b.limits().clone();
            let clear_after = |v: f64, w: f64| {
                let (vs, ws) = limits.saturate(behaviour, v, w, holding);
                let next = crate::unicycle_step(&s.pose, vs, ws, dt);
                let np = point(&next);
                ctl.is_free(np)
                    && unknown
                        .iter()
                        .all(|(uc, ur)| dist(np, *uc) >= ur + ctl.radius())
                    && guard
                        .as_ref()
                        .is_none_or(|g| g.refuses(&next, &unknown).is_none())
            };
            if !clear_after(v, w) {
                self.filtered += 1;
                v = 0.0;
                if w.abs() < 1e-9 {
                    w = pf.safety_turn_rate;
                }
                w = [w, -w]
                    .into_iter()
                    .find(|w| clear_after(0.0, *w))
                    .unwrap_or(0.0);
            }
            self.b.command(behaviour, v, w);
            self.perceive(false);
            self.monitor(check, what)?;
        }
    }
}
