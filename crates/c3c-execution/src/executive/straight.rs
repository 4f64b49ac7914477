//! Straight motions: the local contracts' turn-then-drive walks, straight pushes of the pair's
//! disk centre, and the final approach that settles a reactive motion on its target.

use super::{dist, Exec, ReplanCause, Stop};
use crate::{Backend, Behaviour, Transition};
use c3c_geometry::{normalize_angle, Point};
use c3c_reactive::point_inputs;
use c3c_task::Instance;

/// A straight walk along a plan's line (local contracts) ends this close to its target
/// (metres): 0.1 mm, so that the next step's straight sweep starts where the robot stands.
pub const ON_LINE_DONE: f64 = 1e-4;

/// A walk's final turn in place ([`Exec::face`]) ends this close to the planned heading
/// (radians): 0.1 degree.
pub const FACE_DONE: f64 = 0.1 * std::f64::consts::PI / 180.0;

impl<'a, B: Backend> Exec<'a, B> {
    /// Drives the robot straight to `to`: turns in place onto the line, then follows it (steering
    /// back onto it). Commands are deadbeat (what one control period can do); the gait layer
    /// saturates them.
    ///
    /// `line`: `Some(a)` follows the line from `a` to `to` (a local contract's certified
    /// straight sweep, from the plan's start pose: the robot, which stands within
    /// [`crate::Profile::straight_done`] of `a`, steers onto that line rather than drawing a new
    /// one from where it stands) and ends on the target within [`ON_LINE_DONE`], so that the
    /// next straight step starts at the plan's vertex. `None` draws the line from where the
    /// robot stands and ends within the profile's `straight_done` (2 mm): the short approaches
    /// after the reactive layer and the route follower's legs.
    pub(super) fn straight_walk(
        &mut self,
        to: Point,
        line: Option<Point>,
        monitor: &dyn Fn(&Self) -> bool,
        what: &str,
    ) -> Result<(), Stop> {
        let pf = self.b.profile().clone();
        let walk_v = self.b.limits().walk_v;
        let s0 = self.b.state();
        let done = if line.is_some() {
            ON_LINE_DONE
        } else {
            pf.straight_done
        };
        if dist(s0.pose.xy(), to) < done {
            return Ok(());
        }
        let a = line.unwrap_or(s0.pose.xy());
        let len = dist(a, to);
        if len < ON_LINE_DONE {
            // The line has no direction: `to` is where the plan starts; go there from here.
            return self.straight_walk(to, Some(s0.pose.xy()), monitor, what);
        }
        let u = [(to[0] - a[0]) / len, (to[1] - a[1]) / len];
        let th_line = u[1].atan2(u[0]);
        let dt = self.b.period();
        let start = s0.time;
        let limit = pf.straight_timeout_s + pf.straight_timeout_factor * len / walk_v;
        let mut aligned = false;
        loop {
            let s = self.b.state();
            let p = s.pose;
            let rel = [p.x - a[0], p.y - a[1]];
            let along = rel[0] * u[0] + rel[1] * u[1];
            let ct = u[0] * rel[1] - u[1] * rel[0];
            let remaining = len - along;
            if dist(p.xy(), to) < done || remaining < 1e-4 {
                return Ok(());
            }
            if s.time - start > limit || !self.time_left() {
                return Err(Stop::Replan(
                    ReplanCause::Stall,
                    format!("the walk to ({:.2}, {:.2}) made no progress", to[0], to[1]),
                ));
            }
            let th_des = th_line - (ct / pf.line_gain).atan();
            let err = normalize_angle(th_des - p.theta);
            if err.abs() < 1e-9 {
                aligned = true;
            }
            let (v, w) = if !aligned || err.abs() > pf.align_tolerance {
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

    /// The end of every walk: turns the robot in place (Walk with no forward speed, at most the
    /// yaw limit) to `heading`, within [`FACE_DONE`], so that it stands at the planned pose,
    /// heading included (the next step starts from it: a Mount's approach, a jump's take-off).
    /// The robot's disk does not move, so the running contract still holds; the monitors are
    /// checked as in every motion.
    pub(super) fn face(
        &mut self,
        heading: f64,
        monitor: &dyn Fn(&Self) -> bool,
        what: &str,
    ) -> Result<(), Stop> {
        let pf = self.b.profile().clone();
        let walk_w = self.b.limits().walk_w;
        let dt = self.b.period();
        let start = self.b.state().time;
        let limit = pf.straight_timeout_s + std::f64::consts::PI / walk_w;
        loop {
            let s = self.b.state();
            let err = normalize_angle(heading - s.pose.theta);
            if err.abs() < FACE_DONE {
                return Ok(());
            }
            if s.time - start > limit || !self.time_left() {
                return Err(Stop::Replan(
                    ReplanCause::Stall,
                    format!(
                        "the turn to heading {heading:.3} made no progress ({:.1} deg left)",
                        err.to_degrees()
                    ),
                ));
            }
            self.b.command(Behaviour::Walk, 0.0, err / dt);
            self.perceive(false);
            self.monitor(monitor, what)?;
        }
    }

    /// Moves a point rigid with the robot (at `offset` in its frame) straight to `to`. A
    /// command that would take the held body off its support or into the map
    /// ([`super::guard::HeldGuard`]) is not taken: the push stops, and the deliberative layer
    /// replans from there (`behaviour-refused`).
    pub(super) fn straight_push(
        &mut self,
        inst: &Instance,
        offset: Point,
        to: Point,
        monitor: &dyn Fn(&Self) -> bool,
        what: &str,
    ) -> Result<(), Stop> {
        let pf = self.b.profile().clone();
        let limits = self.b.limits().clone();
        let push_v = limits.push_v;
        let dt = self.b.period();
        let guard = self.held_guard(inst);
        let start = self.b.state().time;
        let c0 = self.b.state().pose.apply(offset);
        let limit = pf.straight_timeout_s + pf.straight_timeout_factor * dist(c0, to) / push_v;
        loop {
            let s = self.b.state();
            let c = s.pose.apply(offset);
            let d = dist(c, to);
            if d < pf.straight_done {
                return Ok(());
            }
            if s.time - start > limit || !self.time_left() {
                return Err(Stop::Replan(
                    ReplanCause::Stall,
                    "the push made no progress".into(),
                ));
            }
            let k = pf.push_gain;
            let u = [k * (to[0] - c[0]), k * (to[1] - c[1])];
            let (v, w) = point_inputs(s.pose.theta, offset, u);
            if let Some(g) = &guard {
                let (vs, ws) = limits.saturate(Behaviour::PushWalk, v, w, s.holding.is_some());
                let next = crate::unicycle_step(&s.pose, vs, ws, dt);
                if let Some(why) = g.refuses(&next, &self.new_sensed_disks(s.support)) {
                    let msg = format!("Push-Walk stopped: {why}");
                    self.event("behaviour-refused", msg.clone());
                    return Err(Stop::Replan(ReplanCause::BehaviourRefused, msg));
                }
            }
            self.b.command(Behaviour::PushWalk, v, w);
            self.perceive(false);
            self.monitor(monitor, what)?;
        }
    }

    /// The last few centimetres of a walk (`offset` None) or push (the pair's disk centre):
    /// straight to `to` if the map says the way is clear; else, farther than the tolerance, a
    /// replan from here; else done where it stands.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn settle(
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
                Some(o) => self.straight_push(inst, o, to, check, what)?,
                None => self.straight_walk(to, None, check, what)?,
            }
        } else if dist(here, to) > self.opts.tolerance {
            // Too far to count as arrived: plan again from here.
            return Err(Stop::Replan(
                ReplanCause::EffectNotReached,
                format!(
                    "{who} stopped {:.2} m short of its target ({:.2}, {:.2})",
                    dist(here, to),
                    to[0],
                    to[1]
                ),
            ));
        } else {
            self.event(
                "approach-skipped",
                format!("the straight approach of {who} is not clear; stopping short"),
            );
        }
        Ok(())
    }

    /// The end of a Push-Walk: turns the pair about its disk centre (at `offset` in the robot
    /// frame, where the straight or reactive push left it) to the planned heading `heading`, so
    /// that the pushed body ends at its planned pose, not only its disk centre. The pair stays
    /// inside its disk, which the running contract certified around the target. The held body's
    /// own footprint is checked along the turn first ([`super::guard::HeldGuard`]): a turn it
    /// fails is not taken (`behaviour-refused`).
    pub(super) fn turn_pair(
        &mut self,
        inst: &Instance,
        offset: Point,
        heading: f64,
    ) -> Result<(), Stop> {
        let s = self.b.state();
        let pose = s.pose;
        let turn = normalize_angle(heading - pose.theta);
        if turn.abs() < 1e-6 {
            return Ok(());
        }
        let about = pose.apply(offset);
        let refused = self
            .held_guard(inst)
            .and_then(|g| g.refuses_turn(&pose, about, heading, &self.new_sensed_disks(s.support)));
        if let Some(why) = refused {
            let msg = format!("the Push-Walk turn was not taken: {why}");
            self.event("behaviour-refused", msg.clone());
            return Err(Stop::Replan(ReplanCause::BehaviourRefused, msg));
        }
        self.b
            .transition(&Transition::PushTurn { about, heading })
            .map_err(|e| {
                Stop::Replan(
                    ReplanCause::BehaviourRefused,
                    format!("the Push-Walk turn was refused: {e}"),
                )
            })?;
        self.event(
            "behaviour",
            format!(
                "push-turn by {:.1} deg about ({:.2}, {:.2})",
                turn.to_degrees(),
                about[0],
                about[1]
            ),
        );
        self.perceive(true);
        Ok(())
    }
}
