//! The execution backend: the two layers below the planner, in simulation.
//!
//! * [`Backend`]: the plan-executing interface of a robot: steady-state behaviours driven by
//!   `(v, w)` commands, transitional behaviours, and perception. [`sim::Minitaur`] is the
//!   built-in simulated Ghost Minitaur; a ROS or Gazebo bridge would implement the same trait.
//! * [`sim`]: the simulator: first-order unicycle at a fixed step, the gait layer's behaviours
//!   with the Minitaur's limits, collision and clearance accounting, and the range sensor.
//! * [`sensor`]: the simulated planar range sensor.
//! * [`unknown`]: unknown obstacles (files, random draws, the hallway cases of the paper's
//!   Fig. 6).
//! * [`executive`]: runs a plan step by step on a backend: maps each step to behaviours, drives
//!   the reactive layer (global contracts) or straight lines (local contracts), monitors the
//!   contract of the running step against what has been sensed, and replans when it breaks.
//! * [`replan`]: the problem text of a replan (the world brought up to date).
//! * [`deliberation`]: the executive's one door to the planning pipeline (plan, goal test).
//! * [`session`]: `c3c run` as a library call: compile, draw unknown obstacles, execute on the
//!   simulator, and the `c3c-run/1` trace.
//!
//! Layering: this layer uses the task layer (`compile`, with the step classifier), contracts,
//! geometry, the reactive layer and the planning pipeline (through [`deliberation`]); never
//! `render`, `scenarios` or `bench` (the tools above it). The `c3c bench unknown|reactive`
//! drivers live in `c3c_tools::bench_exec`, the run overlay in `c3c_tools::render::overlay`.

pub mod deliberation;
pub mod executive;
pub mod replan;
pub mod sensor;
pub mod session;
pub mod sim;
pub mod unknown;

use c3c_geometry::{Point, Pose};
use serde::Serialize;
use std::collections::BTreeMap;

/// The gait layer's behaviours (the paper's section 6, after Topping et al. 2019), as the
/// `c3c-run/1` trace names them.
pub use c3c_formats::run::Behaviour;

/// The Minitaur's limits, as the gait layer enforces them.
#[derive(Clone, Debug, Serialize)]
pub struct Limits {
    /// Walk: forward speed in [0, walk_v] m/s, yaw rate |w| <= walk_w rad/s.
    pub walk_v: f64,
    pub walk_w: f64,
    /// Push-Walk: |v| <= push_v m/s (it may back up while holding), |w| <= push_w rad/s.
    pub push_v: f64,
    pub push_w: f64,
    /// Mount: the last straight approach to a contact pose, at `approach_v` m/s, at most
    /// `mount_reach` metres, then `mount_s` seconds to take hold.
    pub approach_v: f64,
    pub mount_reach: f64,
    pub mount_s: f64,
    /// Dismount: `dismount_s` seconds to let go, then back off up to `back_off` metres.
    pub dismount_s: f64,
    pub back_off: f64,
    /// Jumps: durations; a jump whose height gain is above `jump_up_above` is a Jump-Up.
    pub jump_up_s: f64,
    pub jump_across_s: f64,
    pub jump_up_above: f64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            walk_v: 0.5,
            walk_w: 1.5,
            push_v: 0.25,
            push_w: 0.75,
            approach_v: 0.2,
            mount_reach: 0.6,
            mount_s: 1.0,
            dismount_s: 1.0,
            back_off: 0.3,
            jump_up_s: 1.5,
            jump_across_s: 1.0,
            jump_up_above: 0.1,
        }
    }
}

impl Limits {
    /// `(v, w)` saturated to a steady-state behaviour's limits by scaling both (the commanded
    /// curvature is kept); Walk never reverses; anything else stands still.
    pub fn saturate(&self, behaviour: Behaviour, v: f64, w: f64, holding: bool) -> (f64, f64) {
        let (vmin, vmax, wmax, v) = match behaviour {
            Behaviour::Walk => (0.0, self.walk_v, self.walk_w, v.max(0.0)),
            Behaviour::PushWalk if holding => (-self.push_v, self.push_v, self.push_w, v),
            _ => return (0.0, 0.0),
        };
        let v = if v.is_finite() { v } else { 0.0 };
        let w = if w.is_finite() { w } else { 0.0 };
        let mut s: f64 = 1.0;
        if v > vmax {
            s = s.min(vmax / v);
        }
        if v < vmin {
            s = s.min(vmin / v);
        }
        if w.abs() > wmax {
            s = s.min(wmax / w.abs());
        }
        (v * s, w * s)
    }
}

impl Limits {
    /// The limits by field name (as the `c3c-run/1` trace records them).
    pub fn named(&self) -> BTreeMap<String, f64> {
        [
            ("walk_v", self.walk_v),
            ("walk_w", self.walk_w),
            ("push_v", self.push_v),
            ("push_w", self.push_w),
            ("approach_v", self.approach_v),
            ("mount_reach", self.mount_reach),
            ("mount_s", self.mount_s),
            ("dismount_s", self.dismount_s),
            ("back_off", self.back_off),
            ("jump_up_s", self.jump_up_s),
            ("jump_across_s", self.jump_across_s),
            ("jump_up_above", self.jump_up_above),
        ]
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect()
    }
}

/// How the executive drives a robot: the constants of its motions, monitors and fallbacks that
/// depend on the robot (its speed, size and tracking), supplied by the backend
/// ([`Backend::profile`]). The defaults are the simulated Minitaur's.
#[derive(Clone, Debug, Serialize)]
pub struct Profile {
    /// Before a Mount, the robot walks to a pre-contact pose this far back from the contact
    /// (metres), so that the Mount's straight approach is within its reach.
    pub pre_contact: f64,
    /// A straight motion of length `l` at speed `v` (the behaviour's limit) times out after
    /// `straight_timeout_s + straight_timeout_factor * l / v` seconds.
    pub straight_timeout_s: f64,
    pub straight_timeout_factor: f64,
    /// A straight motion is done within this distance of its end (metres).
    pub straight_done: f64,
    /// Straight walks steer back onto their line with heading `atan(cross-track / line_gain)`,
    /// and turn in place while the heading error is above `align_tolerance` (radians).
    pub line_gain: f64,
    pub align_tolerance: f64,
    /// Straight pushes command the pair's disk centre with this proportional gain (1/s).
    pub push_gain: f64,
    /// The reactive layer has stalled when progress along a shortest route (measured every
    /// `progress_every_s`) is below `stall_progress` metres in `stall_s` seconds.
    pub stall_s: f64,
    pub stall_progress: f64,
    pub progress_every_s: f64,
    /// The tolerance of an intermediate target of a stalled reactive motion (metres).
    pub waypoint_tolerance: f64,
    /// The route fallback keeps this much more than the radius from obstacles where there is
    /// room, else `route_margin_narrow`, else none (metres).
    pub route_margin_wide: f64,
    pub route_margin_narrow: f64,
    /// When the safety filter stops forward motion, the robot turns at this rate (rad/s).
    pub safety_turn_rate: f64,
}

impl Default for Profile {
    fn default() -> Self {
        Profile {
            pre_contact: 0.35,
            straight_timeout_s: 30.0,
            straight_timeout_factor: 4.0,
            straight_done: 0.002,
            line_gain: 0.3,
            align_tolerance: 0.05,
            push_gain: 1.5,
            stall_s: 15.0,
            stall_progress: 0.05,
            progress_every_s: 1.0,
            waypoint_tolerance: 0.15,
            route_margin_wide: 0.02,
            route_margin_narrow: 0.005,
            safety_turn_rate: 0.5,
        }
    }
}

impl Profile {
    /// The profile by field name (as the `c3c-run/1` trace records it).
    pub fn named(&self) -> BTreeMap<String, f64> {
        [
            ("pre_contact", self.pre_contact),
            ("straight_timeout_s", self.straight_timeout_s),
            ("straight_timeout_factor", self.straight_timeout_factor),
            ("straight_done", self.straight_done),
            ("line_gain", self.line_gain),
            ("align_tolerance", self.align_tolerance),
            ("push_gain", self.push_gain),
            ("stall_s", self.stall_s),
            ("stall_progress", self.stall_progress),
            ("progress_every_s", self.progress_every_s),
            ("waypoint_tolerance", self.waypoint_tolerance),
            ("route_margin_wide", self.route_margin_wide),
            ("route_margin_narrow", self.route_margin_narrow),
            ("safety_turn_rate", self.safety_turn_rate),
        ]
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect()
    }
}

/// Why a backend refused a transitional behaviour (it did not move).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TransitionError {
    #[error("no such object")]
    NoSuchObject,
    #[error("no such body")]
    NoSuchBody,
    #[error("already holding an object")]
    AlreadyHolding,
    #[error("not holding anything")]
    NotHolding,
    #[error("`{body}` is not a movable body on the robot's support")]
    NotGraspable { body: String },
    #[error("the contact pose is {distance:.2} m away, beyond the Mount reach of {reach} m")]
    OutOfReach { distance: f64, reach: f64 },
    #[error("at the contact pose the robot would be {gap:.3} m from `{body}`")]
    ContactGap { gap: f64, body: String },
    #[error("cannot jump while holding an object")]
    JumpHolding,
    #[error("a jump of {height:.2} m in height is beyond the robot's {max} m")]
    TooHigh { height: f64, max: f64 },
    #[error("a jump of {distance:.3} m is longer than the robot's {max} m")]
    TooLong { distance: f64, max: f64 },
    #[error("the landing spot ({x:.3}, {y:.3}) is not on `{support}`")]
    LandingOff { x: f64, y: f64, support: String },
    #[error("the landing spot is on `{body}`")]
    LandingOnBody { body: String },
    #[error("the landing spot is on unknown obstacle {number}")]
    LandingOnUnknown { number: usize },
}

/// The exact motion of a first-order unicycle with `(v, w)` for `dt`.
pub fn unicycle_step(p: &Pose, v: f64, w: f64, dt: f64) -> Pose {
    let th = p.theta;
    let (x, y) = if w.abs() > 1e-9 {
        (
            p.x + v / w * ((th + w * dt).sin() - th.sin()),
            p.y - v / w * ((th + w * dt).cos() - th.cos()),
        )
    } else {
        (p.x + v * dt * th.cos(), p.y + v * dt * th.sin())
    };
    Pose::new(x, y, th + w * dt)
}

/// What the robot knows of itself.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotState {
    pub time: f64,
    pub pose: Pose,
    /// Index of the body it stands on.
    pub support: usize,
    pub holding: Option<usize>,
}

/// A sensed obstacle: localised from the range readings that hit it.
#[derive(Clone, Debug, PartialEq)]
pub struct Detection {
    /// The backend's identifier of the obstacle (stable over a run).
    pub id: usize,
    pub centre: Point,
    pub radius: f64,
    pub support: usize,
    /// Readings that hit it in this scan.
    pub hits: usize,
}

/// A transitional behaviour's request.
#[derive(Clone, Debug, PartialEq)]
pub enum Transition {
    /// Walk straight to `contact` (within reach), face it and take hold of `object`.
    Mount { object: usize, contact: Pose },
    /// Let go and back off.
    Dismount,
    /// Jump onto `to`, landing at `landing` (Jump-Up or Jump-Across by the height gain).
    Jump { to: usize, landing: Pose },
    /// The end of a Push-Walk: turn the robot and the held object together about the point
    /// `about` (the centre of the pair's enclosing disk, which then stays where it is, so the
    /// pair never leaves that disk) until the robot's heading is `heading`. Needs a held object.
    PushTurn { about: Point, heading: f64 },
}

/// The plan-executing interface of a robot (the simulator, or a bridge to a real one).
pub trait Backend {
    /// The robot's current state.
    fn state(&self) -> RobotState;
    /// The current pose of a movable body (bodies the robot has pushed move).
    fn body_pose(&self, body: usize) -> Pose;
    /// Runs a steady-state behaviour (Walk or Push-Walk) with `(v, w)` for one control period;
    /// the backend saturates the command to the behaviour's limits and returns what it used.
    fn command(&mut self, behaviour: Behaviour, v: f64, w: f64) -> (f64, f64);
    /// The control period, seconds.
    fn period(&self) -> f64;
    /// The behaviours' limits.
    fn limits(&self) -> &Limits;
    /// How the executive drives this robot (its constants, not the gait layer's limits).
    fn profile(&self) -> &Profile;
    /// Runs a transitional behaviour to its end, or refuses it (the reason) without moving.
    fn transition(&mut self, t: &Transition) -> Result<Behaviour, TransitionError>;
    /// Perceives: the unknown obstacles the range sensor sees now.
    fn sense(&mut self) -> Vec<Detection>;
    /// The behaviour running now.
    fn behaviour(&self) -> Behaviour;
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The trace's names cover every field (serde's view of the structs).
    #[test]
    fn named_limits_and_profile_list_every_field() {
        let fields = |v: serde_json::Value| -> Vec<String> {
            let mut k: Vec<String> = v
                .as_object()
                .map(|m| m.keys().cloned().collect())
                .unwrap_or_default();
            k.sort();
            k
        };
        let l = Limits::default();
        let named: Vec<String> = l.named().into_keys().collect();
        assert_eq!(named, fields(serde_json::to_value(&l).expect("limits")));
        let p = Profile::default();
        let named: Vec<String> = p.named().into_keys().collect();
        assert_eq!(named, fields(serde_json::to_value(&p).expect("profile")));
    }
}
