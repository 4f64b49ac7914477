//! Walking and pushing: with local contracts along the plan's straight lines, with global
//! contracts driven by the reactive layer, with stall detection (no `Profile::stall_progress` along a
//! shortest route in `Profile::stall_s`: 5 cm in 15 s for the Minitaur) handing over to intermediate targets and then to the route fallback.

use super::route::route_in;
use super::{dist, Exec, ReplanCause, Stop};
use crate::{Backend, Behaviour};
use c3c_geometry::{Point, Pose};
use c3c_providers::contracts::{pair_disk, Mode};
use c3c_reactive::{point_inputs, Controller};
use c3c_task::Instance;
use std::time::Instant;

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

    /// Walks the robot to `target` on its support: reactive (global) or straight (local).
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
            // Off the plan's line (after a Dismount's back-off, or a push that turned the robot):
            // go straight from here if the map says it is clear, else back to the plan's start
            // if both legs are clear, else the local contract is broken.
            let done = self.b.profile().straight_done;
            let off_line = planned_from.is_some_and(|p0| dist(from, p0.xy()) > done);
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
                        return Err(Stop::Replan(ReplanCause::ContractBroken, msg));
                    }
                }
            }
            // The step's monitors, re-checked as the robot moves (only the sweep still ahead
            // matters).
            let check = move |e: &Self| e.contract_ok(inst);
            let what = "a waypoint of the plan meets a sensed obstacle";
            self.monitor(&check, what)?;
            return self.straight_walk(to, &check, what);
        }
        let check = move |e: &Self| e.contract_ok(inst);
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
            self.straight_push(local, to, &check, what)?;
            return self.turn_pair(local, target.theta);
        }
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
                self.route_fallback(inst, Some(local), radius, to, &check, &what)?;
                return self.turn_pair(local, target.theta);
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
        )?;
        self.turn_pair(local, target.theta)
    }

    /// Runs the reactive controller until the controlled point is within tolerance of `to`.
    /// `offset`: the pair's disk centre in the robot frame (Push-Walk), or `None` (Walk).
    pub(super) fn reactive_drive(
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
                            dist(here, q)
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
            let tol = if last {
                self.opts.tolerance
            } else {
                self.b.profile().waypoint_tolerance
            };
            if !self.reactive_to(inst, ctl, offset, target, tol, check, what)? {
                return self.route_fallback(inst, offset, ctl.radius(), to, check, what);
            }
        }
        Ok(())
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
        let point = |p: &Pose| match offset {
            Some(o) => p.apply(o),
            None => p.xy(),
        };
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
            let dt = self.b.period();
            let (vs, ws) = self
                .b
                .limits()
                .saturate(behaviour, v, w, s.holding.is_some());
            let next = crate::unicycle_step(&s.pose, vs, ws, dt);
            let np = point(&next);
            let clear = ctl.is_free(np)
                && unknown
                    .iter()
                    .all(|(uc, ur)| dist(np, *uc) >= ur + ctl.radius());
            if !clear {
                self.filtered += 1;
                v = 0.0;
                if w.abs() < 1e-9 {
                    w = pf.safety_turn_rate;
                }
            }
            self.b.command(behaviour, v, w);
            self.perceive(false);
            self.monitor(check, what)?;
        }
    }
}
