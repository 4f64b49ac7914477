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

pub mod bench;
pub mod executive;
pub mod replan;
pub mod sensor;
pub mod session;
pub mod sim;
pub mod unknown;

use crate::geometry::{Point, Pose};
use serde::Serialize;

/// The gait layer's behaviours (the paper's section 6, after Topping et al. 2019).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Behaviour {
    Stand,
    Walk,
    PushWalk,
    Mount,
    Dismount,
    JumpUp,
    JumpAcross,
}

impl Behaviour {
    pub fn name(self) -> &'static str {
        match self {
            Behaviour::Stand => "stand",
            Behaviour::Walk => "walk",
            Behaviour::PushWalk => "push-walk",
            Behaviour::Mount => "mount",
            Behaviour::Dismount => "dismount",
            Behaviour::JumpUp => "jump-up",
            Behaviour::JumpAcross => "jump-across",
        }
    }
}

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
    /// Runs a transitional behaviour to its end, or refuses it (the reason) without moving.
    fn transition(&mut self, t: &Transition) -> Result<Behaviour, String>;
    /// Perceives: the unknown obstacles the range sensor sees now.
    fn sense(&mut self) -> Vec<Detection>;
    /// The behaviour running now.
    fn behaviour(&self) -> Behaviour;
}
