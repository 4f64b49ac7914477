//! The built-in simulated Ghost Minitaur: the gait layer's behaviours on a first-order unicycle
//! integrated at a fixed step, the held object moving rigidly with the robot, a planar range
//! sensor, and the accounting of collisions and clearances against every body and unknown
//! obstacle.
//!
//! Walk and Push-Walk take `(v, w)` commands, saturated to the Minitaur's limits by scaling both
//! (so the commanded curvature is kept). Mount, Dismount, Jump-Up and Jump-Across run to their
//! end in one call, with their durations, and refuse (without moving) what the robot cannot do:
//! a contact pose out of reach, a jump higher or longer than the robot's limits (the same limits
//! the problem declares and the domain's `jump` contract reads), a landing spot off the target
//! body or on something.
//!
//! Every behaviour moves the robot as a unicycle within the limits: Mount's approach and
//! Dismount's back-off turn in place at the Walk yaw limit, drive straight at the approach speed
//! (backwards with a negative `v`) and turn in place to the target heading; a jump turns to
//! face the landing spot, flies straight with the heading held, and turns on landing. Each
//! recorded sample carries the `(v, w)` applied in the period that ends at it (a jump's
//! landing sample: the mean flight speed).

use super::sensor::{RangeSensor, Scan, Shape};
use super::unknown::Cylinder;
use super::{
    Backend, Behaviour, Detection, Limits, Profile, RobotState, Transition, TransitionError,
};
use c3c_geometry::{normalize_angle, polygons_overlap, Point, Polygon, Pose};
use c3c_model::world::{Role, World, GRIP_DISTANCE};
use rand::SeedableRng;
use serde::Serialize;

/// Control period of the simulation, seconds (100 Hz).
pub const PERIOD: f64 = 0.01;

/// Penetration up to this depth counts as touching (the planner's tolerance).
pub const PENETRATION_TOL: f64 = 1e-6;

/// Readings that must hit an unknown obstacle before it counts as detected.
pub const MIN_HITS: usize = 3;

/// One recorded moment of a run (as the `c3c-run/1` trace holds it).
pub use c3c_formats::run::Sample;

/// Collision and clearance accounting.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Accounting {
    /// Contacts deeper than [`PENETRATION_TOL`], counted once per contact (not per step).
    pub collisions: usize,
    pub min_clearance: f64,
    pub min_clearance_known: f64,
    pub min_clearance_unknown: f64,
    pub distance: f64,
    /// What the first collision hit, if any.
    pub first_collision: Option<String>,
}

pub struct Minitaur {
    world: World,
    /// Current poses of every body (movable ones change).
    poses: Vec<Pose>,
    on: Vec<Option<usize>>,
    unknown: Vec<Cylinder>,
    state: RobotState,
    /// The held object's pose relative to the robot.
    grip: Option<Pose>,
    behaviour: Behaviour,
    pub limits: Limits,
    pub profile: Profile,
    pub sensor: RangeSensor,
    rng: rand::rngs::ChaCha8Rng,
    pub acct: Accounting,
    in_contact: bool,
    /// Every `record_every`-th control period is recorded, and every transition.
    pub record_every: usize,
    steps: usize,
    pub samples: Vec<Sample>,
    shapes: Vec<Shape>,
    shape_owner: Vec<Option<usize>>,
    scan: Scan,
}

impl Minitaur {
    pub fn new(world: &World, unknown: Vec<Cylinder>, sensor: RangeSensor, seed: u64) -> Minitaur {
        let poses = world.bodies.iter().map(|b| b.pose).collect();
        let on = world.bodies.iter().map(|b| b.on).collect();
        let grip = world
            .robot
            .holding
            .map(|h| world.robot.pose.relative(&world.bodies[h].pose));
        let mut m = Minitaur {
            world: world.clone(),
            poses,
            on,
            unknown,
            state: RobotState {
                time: 0.0,
                pose: world.robot.pose,
                support: world.robot.on,
                holding: world.robot.holding,
            },
            grip,
            behaviour: Behaviour::Stand,
            limits: Limits::default(),
            profile: Profile::default(),
            sensor,
            rng: rand::rngs::ChaCha8Rng::seed_from_u64(seed ^ 0x7365_6e73_6f72_0000),
            acct: Accounting {
                min_clearance: f64::INFINITY,
                min_clearance_known: f64::INFINITY,
                min_clearance_unknown: f64::INFINITY,
                ..Default::default()
            },
            in_contact: false,
            record_every: 5,
            steps: 0,
            samples: vec![],
            shapes: vec![],
            shape_owner: vec![],
            scan: Scan::default(),
        };
        m.record(0.0, 0.0);
        m.account();
        m
    }

    pub fn unknown(&self) -> &[Cylinder] {
        &self.unknown
    }

    fn footprint(&self, b: usize) -> Polygon {
        self.world.bodies[b].polygon.transformed(&self.poses[b])
    }

    fn held_footprint(&self) -> Option<Polygon> {
        let h = self.state.holding?;
        Some(self.footprint(h))
    }

    fn record(&mut self, v: f64, w: f64) {
        let p = self.state.pose;
        self.samples.push(Sample {
            t: self.state.time,
            x: p.x,
            y: p.y,
            theta: p.theta,
            v,
            w,
            behaviour: self.behaviour,
            support: self.world.bodies[self.state.support].name.clone(),
        });
    }

    /// Clearances of the robot (and the held object) now: (known, unknown, what is closest).
    fn clearances(&self) -> (f64, f64, String) {
        self.clearances_ignoring(None)
    }

    /// [`Minitaur::clearances`], with one body left out.
    fn clearances_ignoring(&self, ignore: Option<usize>) -> (f64, f64, String) {
        let s = self.state.support;
        let r = self.world.robot.radius;
        let c = self.state.pose.xy();
        let support = self.footprint(s);
        let mut known = -support.signed_distance(c) - r;
        let mut what = format!("the edge of `{}`", self.world.bodies[s].name);
        let held = self.held_footprint();
        if let Some(h) = &held {
            // The held object must stay on the support too.
            let out = h
                .points
                .iter()
                .map(|p| -support.signed_distance(*p))
                .fold(f64::INFINITY, f64::min);
            if out < known {
                known = out;
            }
        }
        for (b, body) in self.world.bodies.iter().enumerate() {
            if self.on[b] != Some(s)
                || Some(b) == self.state.holding
                || Some(b) == ignore
                || body.role == Role::Surface
            {
                continue;
            }
            let fp = self.footprint(b);
            let d = fp.signed_distance(c) - r;
            if d < known {
                known = d;
                what = format!("`{}`", body.name);
            }
            if let Some(h) = &held {
                let d = poly_clearance(h, &fp);
                if d < known {
                    known = d;
                    what = format!("`{}` (with the held object)", body.name);
                }
            }
        }
        let mut unknown = f64::INFINITY;
        for (i, u) in self.unknown.iter().enumerate() {
            if u.support != s {
                continue;
            }
            let d = ((c[0] - u.x).powi(2) + (c[1] - u.y).powi(2)).sqrt() - u.radius - r;
            let mut best = d;
            if let Some(h) = &held {
                best = best.min(h.signed_distance(u.centre()) - u.radius);
            }
            if best < unknown {
                unknown = best;
                if best < known {
                    what = format!("unknown obstacle {}", i + 1);
                }
            }
        }
        (known, unknown, what)
    }

    fn account(&mut self) {
        let (k, u, what) = self.clearances();
        let a = &mut self.acct;
        a.min_clearance_known = a.min_clearance_known.min(k);
        a.min_clearance_unknown = a.min_clearance_unknown.min(u);
        a.min_clearance = a.min_clearance_known.min(a.min_clearance_unknown);
        let touching = k.min(u) < -PENETRATION_TOL;
        if touching && !self.in_contact {
            a.collisions += 1;
            if a.first_collision.is_none() {
                a.first_collision = Some(format!("{what} at t = {:.2} s", self.state.time));
            }
        }
        self.in_contact = touching;
    }

    fn set_pose(&mut self, p: Pose) {
        let old = self.state.pose;
        self.acct.distance += old.distance_xy(&p);
        self.state.pose = p;
        if let (Some(h), Some(g)) = (self.state.holding, self.grip) {
            self.poses[h] = p.compose(&g);
        }
    }

    /// Drives to `to` as a unicycle within the Minitaur's limits, every period integrated with
    /// the command it records: turns in place (at most `yaw` rad/s) to face the line to `to`
    /// (backwards if `to` lies more than 90 degrees off the heading), drives along it at most
    /// at `speed` (backing up at `-speed`), then turns in place to `to`'s heading. A disk turning
    /// in place sweeps nothing, so the clearances accounted along the way are those of the
    /// straight line. Nothing is held (Mount approaches, Dismount backs off).
    fn drive_to(&mut self, to: Pose, speed: f64, yaw: f64) {
        let from = self.state.pose;
        let d = from.distance_xy(&to);
        if d > 1e-9 {
            let ahead = (to.y - from.y).atan2(to.x - from.x);
            let forward = normalize_angle(ahead - from.theta).abs() <= std::f64::consts::FRAC_PI_2;
            let facing = if forward {
                ahead
            } else {
                normalize_angle(ahead + std::f64::consts::PI)
            };
            self.turn_to(facing, yaw);
            let n = ((d / (speed * PERIOD)).ceil() as usize).max(1);
            let v = d / (n as f64 * PERIOD);
            let v = if forward { v } else { -v };
            for i in 1..=n {
                let next = if i == n {
                    Pose::new(to.x, to.y, self.state.pose.theta)
                } else {
                    super::unicycle_step(&self.state.pose, v, 0.0, PERIOD)
                };
                self.set_pose(next);
                self.state.time += PERIOD;
                self.after_step(v, 0.0);
            }
        }
        self.turn_to(to.theta, yaw);
        let mut end = self.state.pose;
        end.theta = to.theta;
        self.set_pose(end);
    }

    /// Turns in place to heading `theta` (the shorter way), at most `yaw` rad/s, one recorded
    /// command a period.
    fn turn_to(&mut self, theta: f64, yaw: f64) {
        let start = self.state.pose;
        let delta = normalize_angle(theta - start.theta);
        if delta.abs() <= 1e-12 {
            return;
        }
        let n = ((delta.abs() / (yaw * PERIOD)).ceil() as usize).max(1);
        let w = delta / (n as f64 * PERIOD);
        for i in 1..=n {
            let next = if i == n {
                Pose::new(start.x, start.y, start.theta + delta)
            } else {
                super::unicycle_step(&self.state.pose, 0.0, w, PERIOD)
            };
            self.set_pose(next);
            self.state.time += PERIOD;
            self.after_step(0.0, w);
        }
    }

    fn after_step(&mut self, v: f64, w: f64) {
        self.steps += 1;
        self.account();
        if self.steps.is_multiple_of(self.record_every.max(1)) {
            self.record(v, w);
        }
    }

    fn wait(&mut self, seconds: f64) {
        let n = (seconds / PERIOD).round() as usize;
        for _ in 0..n {
            self.state.time += PERIOD;
            self.after_step(0.0, 0.0);
        }
    }

    fn landing_ok(&self, to: usize, landing: &Pose) -> Result<(), TransitionError> {
        let r = self.world.robot.radius;
        let foot = self.footprint(to);
        let p = landing.xy();
        if !c3c_geometry::disk_inside_polygon(p, r, &foot) {
            return Err(TransitionError::LandingOff {
                x: p[0],
                y: p[1],
                support: self.world.bodies[to].name.clone(),
            });
        }
        for (b, body) in self.world.bodies.iter().enumerate() {
            if self.on[b] == Some(to) && b != to {
                let fp = self.footprint(b);
                if !c3c_geometry::disk_clear_of_polygon(p, r, &fp) {
                    return Err(TransitionError::LandingOnBody {
                        body: body.name.clone(),
                    });
                }
            }
        }
        for (i, u) in self.unknown.iter().enumerate() {
            if u.support == to
                && ((p[0] - u.x).powi(2) + (p[1] - u.y).powi(2)).sqrt() < u.radius + r
            {
                return Err(TransitionError::LandingOnUnknown { number: i + 1 });
            }
        }
        Ok(())
    }
}

/// Clearance between two polygons: their distance, or minus the deepest vertex penetration if
/// they overlap.
fn poly_clearance(a: &Polygon, b: &Polygon) -> f64 {
    let d = c3c_geometry::polygon_distance(a, b);
    if d > 0.0 {
        return d;
    }
    let mut deepest = 0.0f64;
    for p in &a.points {
        deepest = deepest.min(b.signed_distance(*p));
    }
    for p in &b.points {
        deepest = deepest.min(a.signed_distance(*p));
    }
    if deepest == 0.0 && polygons_overlap(a, b) {
        -2.0 * PENETRATION_TOL
    } else {
        deepest
    }
}

impl Backend for Minitaur {
    fn state(&self) -> RobotState {
        self.state.clone()
    }

    fn body_pose(&self, body: usize) -> Pose {
        self.poses.get(body).copied().unwrap_or_default()
    }

    fn period(&self) -> f64 {
        PERIOD
    }

    fn behaviour(&self) -> Behaviour {
        self.behaviour
    }

    fn command(&mut self, behaviour: Behaviour, v: f64, w: f64) -> (f64, f64) {
        let (v, w) = self
            .limits
            .saturate(behaviour, v, w, self.state.holding.is_some());
        if self.behaviour != behaviour {
            self.behaviour = behaviour;
            self.record(v, w);
        }
        let next = super::unicycle_step(&self.state.pose, v, w, PERIOD);
        self.set_pose(next);
        self.state.time += PERIOD;
        self.after_step(v, w);
        (v, w)
    }

    fn limits(&self) -> &Limits {
        &self.limits
    }

    fn profile(&self) -> &Profile {
        &self.profile
    }

    fn transition(&mut self, t: &Transition) -> Result<Behaviour, TransitionError> {
        let l = self.limits.clone();
        match t {
            Transition::Mount { object, contact } => {
                let Some(body) = self.world.bodies.get(*object) else {
                    return Err(TransitionError::NoSuchObject);
                };
                if self.state.holding.is_some() {
                    return Err(TransitionError::AlreadyHolding);
                }
                if body.role != Role::Movable || self.on[*object] != Some(self.state.support) {
                    return Err(TransitionError::NotGraspable {
                        body: body.name.clone(),
                    });
                }
                let d = self.state.pose.distance_xy(contact);
                if d > l.mount_reach + 1e-9 {
                    return Err(TransitionError::OutOfReach {
                        distance: d,
                        reach: l.mount_reach,
                    });
                }
                let gap = self.footprint(*object).distance_to_point(contact.xy())
                    - self.world.robot.radius;
                if gap > GRIP_DISTANCE {
                    return Err(TransitionError::ContactGap {
                        gap,
                        body: body.name.clone(),
                    });
                }
                self.behaviour = Behaviour::Mount;
                self.record(0.0, 0.0);
                self.drive_to(*contact, l.approach_v, l.walk_w);
                self.wait(l.mount_s);
                self.state.holding = Some(*object);
                self.grip = Some(self.state.pose.relative(&self.poses[*object]));
                self.record(0.0, 0.0);
                Ok(Behaviour::Mount)
            }
            Transition::Dismount => {
                if self.state.holding.is_none() {
                    return Err(TransitionError::NotHolding);
                }
                self.behaviour = Behaviour::Dismount;
                self.record(0.0, 0.0);
                self.wait(l.dismount_s);
                let released = self.state.holding;
                self.state.holding = None;
                self.grip = None;
                // Back off straight (away from the released body), as far as everything else
                // stays 2 cm clear (at most `back_off`).
                let p = self.state.pose;
                let mut best = 0.0;
                let steps = (l.back_off / 0.01).round() as usize;
                let saved = self.state.clone();
                for k in 1..=steps {
                    let d = 0.01 * k as f64;
                    self.state.pose =
                        Pose::new(p.x - d * p.theta.cos(), p.y - d * p.theta.sin(), p.theta);
                    let (kn, un, _) = self.clearances_ignoring(released);
                    if kn.min(un) < 0.02 {
                        break;
                    }
                    best = d;
                }
                self.state = saved;
                if best > 0.0 {
                    let to = Pose::new(
                        p.x - best * p.theta.cos(),
                        p.y - best * p.theta.sin(),
                        p.theta,
                    );
                    self.drive_to(to, l.approach_v, l.walk_w);
                }
                self.record(0.0, 0.0);
                Ok(Behaviour::Dismount)
            }
            Transition::PushTurn { about, heading } => {
                if self.state.holding.is_none() {
                    return Err(TransitionError::NotHolding);
                }
                // Rigid rotation about `about` at the Push-Walk limits: |w| <= push_w, and the
                // robot's centre (at distance `arm` from `about`) no faster than push_v.
                let p0 = self.state.pose;
                let turn = c3c_geometry::normalize_angle(heading - p0.theta);
                let arm = p0.distance_xy(&Pose::new(about[0], about[1], 0.0));
                let rate = l.push_w.min(l.push_v / arm.max(1e-9));
                let n = ((turn.abs() / (rate * PERIOD)).ceil() as usize).max(1);
                let w = turn / (n as f64 * PERIOD);
                // The centre in the robot frame: the forward speed of a turn about it.
                let local = p0.inverse().apply(*about);
                self.behaviour = Behaviour::PushTurn;
                self.record(w * local[1], w);
                for i in 1..=n {
                    let p = p0.turned_about(*about, turn * i as f64 / n as f64);
                    self.set_pose(p);
                    self.state.time += PERIOD;
                    self.after_step(w * local[1], w);
                }
                self.record(0.0, 0.0);
                Ok(Behaviour::PushTurn)
            }
            Transition::Jump { to, landing } => {
                let r = &self.world.robot;
                let Some(target) = self.world.bodies.get(*to) else {
                    return Err(TransitionError::NoSuchBody);
                };
                if self.state.holding.is_some() {
                    return Err(TransitionError::JumpHolding);
                }
                let from = self.state.support;
                let dz = target.z - self.world.bodies[from].z;
                if dz.abs() > r.max_jump_height + 1e-9 {
                    return Err(TransitionError::TooHigh {
                        height: dz,
                        max: r.max_jump_height,
                    });
                }
                let dist = self.state.pose.distance_xy(landing);
                if dist > r.max_jump_distance + 1e-9 {
                    return Err(TransitionError::TooLong {
                        distance: dist,
                        max: r.max_jump_distance,
                    });
                }
                self.landing_ok(*to, landing)?;
                let b = if dz > l.jump_up_above {
                    Behaviour::JumpUp
                } else {
                    Behaviour::JumpAcross
                };
                self.behaviour = b;
                self.record(0.0, 0.0);
                let secs = if b == Behaviour::JumpUp {
                    l.jump_up_s
                } else {
                    l.jump_across_s
                };
                // Face the landing spot (turning in place at the yaw limit), fly straight to it
                // in `secs` with the heading held, then turn in place to the landing heading.
                // Airborne: no contact with anything below, so no accounting until landing.
                let p = self.state.pose;
                if dist > 1e-9 {
                    self.turn_to((landing.y - p.y).atan2(landing.x - p.x), l.walk_w);
                }
                self.record(0.0, 0.0);
                let n = ((secs / PERIOD).round() as usize).max(1);
                let flight = n as f64 * PERIOD;
                self.state.time += flight;
                self.acct.distance += dist;
                self.state.pose = Pose::new(landing.x, landing.y, self.state.pose.theta);
                self.state.support = *to;
                self.in_contact = false;
                self.account();
                self.record(dist / flight, 0.0);
                self.turn_to(landing.theta, l.walk_w);
                self.state.pose = *landing;
                self.record(0.0, 0.0);
                Ok(b)
            }
        }
    }

    fn sense(&mut self) -> Vec<Detection> {
        let s = self.state.support;
        self.shapes.clear();
        self.shape_owner.clear();
        for b in 0..self.world.bodies.len() {
            if self.on[b] == Some(s) && Some(b) != self.state.holding {
                self.shapes.push(Shape::Polygon(self.footprint(b).points));
                self.shape_owner.push(None);
            }
        }
        for (i, u) in self.unknown.iter().enumerate() {
            if u.support == s {
                self.shapes.push(Shape::Disk(u.centre(), u.radius));
                self.shape_owner.push(Some(i));
            }
        }
        let origin = self.state.pose.xy();
        self.sensor
            .scan(origin, &self.shapes, &mut self.rng, &mut self.scan);
        // Localise each unknown obstacle from its hits: the hit points pushed back by the radius
        // along their rays, averaged.
        let n = self.scan.ranges.len().max(1);
        let mut acc: Vec<(Point, usize)> = vec![([0.0, 0.0], 0); self.unknown.len()];
        for (k, (range, hit)) in self.scan.ranges.iter().zip(&self.scan.hits).enumerate() {
            let Some(shape) = hit else { continue };
            let Some(Some(i)) = self.shape_owner.get(*shape) else {
                continue;
            };
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            let rad = self.unknown[*i].radius;
            let q = [
                origin[0] + (range + rad) * a.cos(),
                origin[1] + (range + rad) * a.sin(),
            ];
            acc[*i].0[0] += q[0];
            acc[*i].0[1] += q[1];
            acc[*i].1 += 1;
        }
        acc.iter()
            .enumerate()
            .filter(|(_, (_, k))| *k >= MIN_HITS)
            .map(|(i, (sum, k))| Detection {
                id: i,
                centre: [sum[0] / *k as f64, sum[1] / *k as f64],
                radius: self.unknown[i].radius,
                support: s,
                hits: *k,
            })
            .collect()
    }
}

impl Minitaur {
    /// The support polygon the robot stands on now (world frame).
    pub fn support_footprint(&self) -> Polygon {
        self.footprint(self.state.support)
    }

    /// Current footprints of the bodies standing on `support`, except `except`.
    pub fn obstacles_on(&self, support: usize, except: Option<usize>) -> Vec<Polygon> {
        (0..self.world.bodies.len())
            .filter(|b| self.on[*b] == Some(support) && Some(*b) != except && *b != support)
            .map(|b| self.footprint(b))
            .collect()
    }

    pub fn world(&self) -> &World {
        &self.world
    }

    /// Sets a movable body's support after the robot released it (bodies keep their support).
    pub fn body_support(&self, b: usize) -> Option<usize> {
        self.on.get(b).copied().flatten()
    }

    pub fn final_record(&mut self) {
        self.record(0.0, 0.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::replan::{compile, Source};

    fn toy() -> Minitaur {
        let src = Source {
            domain_name: "d".into(),
            domain_text: include_str!("../../../domains/minitaur.c3").into(),
            problem_name: "toy".into(),
            problem_text: include_str!("../../../problems/toy.c3").into(),
        };
        let (inst, _) = compile(&src).expect("toy compiles");
        Minitaur::new(&inst.problem.world, vec![], RangeSensor::default(), 0)
    }

    #[test]
    fn commands_are_saturated_to_the_behaviour_limits() {
        let mut m = toy();
        let (v, w) = m.command(Behaviour::Walk, 3.0, 0.3);
        assert!(
            (v - 0.5).abs() < 1e-12 && (w - 0.05).abs() < 1e-12,
            "{v} {w}"
        );
        // Walk never reverses; Push-Walk without a held object does nothing.
        assert_eq!(m.command(Behaviour::Walk, -1.0, 0.0), (0.0, 0.0));
        assert_eq!(m.command(Behaviour::PushWalk, 0.2, 0.0), (0.0, 0.0));
        let (v, w) = m.command(Behaviour::Walk, 0.1, 30.0);
        assert!(
            (w - 1.5).abs() < 1e-12 && (v - 0.005).abs() < 1e-12,
            "{v} {w}"
        );
    }

    #[test]
    fn jumps_beyond_the_robots_limits_are_refused_without_moving() {
        let mut m = toy();
        let w = m.world().clone();
        let goal = w.body_index("goal").expect("goal");
        let cart = w.body_index("cart").expect("cart");
        let before = m.state();
        // The goal platform is 2 m up: the robot jumps at most 1 m.
        let e = m
            .transition(&Transition::Jump {
                to: goal,
                landing: Pose::new(8.5, 3.0, 0.0),
            })
            .expect_err("too high")
            .to_string();
        assert!(e.contains("beyond the robot's 1 m"), "{e}");
        // The cart is 1 m up but its centre is 2 m away: at most 1.5 m across.
        let e = m
            .transition(&Transition::Jump {
                to: cart,
                landing: Pose::new(3.0, 1.5, 0.0),
            })
            .expect_err("too long")
            .to_string();
        assert!(e.contains("longer than the robot's 1.5 m"), "{e}");
        assert_eq!(m.state(), before);
        // A landing spot off the body is refused too.
        m.set_pose(Pose::new(2.0, 2.7, 0.0));
        let e = m
            .transition(&Transition::Jump {
                to: cart,
                landing: Pose::new(2.5, 2.3, 0.0),
            })
            .expect_err("off the cart")
            .to_string();
        assert!(e.contains("is not on `cart`"), "{e}");
        // Within the limits: Jump-Up, with its duration.
        let t0 = m.state().time;
        let b = m
            .transition(&Transition::Jump {
                to: cart,
                landing: Pose::new(3.0, 1.6, 0.0),
            })
            .expect("a jump within the limits");
        assert_eq!(b, Behaviour::JumpUp);
        assert_eq!(m.state().support, cart);
        // Its duration, and the turns in place at the yaw limit to face the landing spot from
        // heading 0 and back to the landing heading 0.
        let face = (1.6f64 - 2.7).atan2(3.0 - 2.0).abs();
        let turn = (face / (m.limits.walk_w * PERIOD)).ceil() * PERIOD;
        let took = m.state().time - t0;
        assert!(
            (took - m.limits.jump_up_s - 2.0 * turn).abs() < 1e-9,
            "{took}"
        );
        assert_eq!(m.state().pose, Pose::new(3.0, 1.6, 0.0));
    }

    #[test]
    fn mount_needs_the_contact_within_reach_and_touching() {
        let mut m = toy();
        let cart = m.world().body_index("cart").expect("cart");
        // The robot starts at (1, 3), 1.5 m from the cart's edge.
        let e = m
            .transition(&Transition::Mount {
                object: cart,
                contact: Pose::new(2.0, 1.5, 0.0),
            })
            .expect_err("out of reach")
            .to_string();
        assert!(e.contains("beyond the Mount reach"), "{e}");
        m.set_pose(Pose::new(2.0, 2.5, 0.0));
        let e = m
            .transition(&Transition::Mount {
                object: cart,
                contact: Pose::new(2.0, 2.6, 0.0),
            })
            .expect_err("not touching")
            .to_string();
        assert!(e.contains("from `cart`"), "{e}");
        // Touching the cart's west edge (x = 2.4) with the standoff.
        m.set_pose(Pose::new(1.8, 1.5, 0.0));
        m.transition(&Transition::Mount {
            object: cart,
            contact: Pose::new(2.14, 1.5, 0.0),
        })
        .expect("mount");
        assert_eq!(m.state().holding, Some(cart));
        // Pushing moves the cart rigidly.
        let before = m.body_pose(cart);
        for _ in 0..100 {
            m.command(Behaviour::PushWalk, 0.2, 0.0);
        }
        let after = m.body_pose(cart);
        assert!(
            (after.x - before.x - 0.2).abs() < 1e-9,
            "{before:?} {after:?}"
        );
        assert_eq!(m.acct.collisions, 0);
    }

    #[test]
    fn collisions_are_counted_once_per_contact() {
        let mut m = toy();
        // Walk east along y = 3.8 into the west face (x = 3.75) of the box `obstacle`.
        m.set_pose(Pose::new(3.0, 3.8, 0.0));
        for _ in 0..400 {
            m.command(Behaviour::Walk, 0.5, 0.0);
        }
        assert_eq!(m.acct.collisions, 1);
        assert!(m.acct.min_clearance < -0.1);
        assert!(m
            .acct
            .first_collision
            .as_deref()
            .is_some_and(|c| c.contains("`obstacle`")));
    }
}
