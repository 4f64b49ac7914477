//! The robot's map (the instance's bodies where the backend says they are, plus what was
//! sensed), perception, and the contract monitors. The monitors are the contracts' own
//! ([`c3c_task::monitors::step_monitors`]: a [`Monitor`] per requirement of the step); the mode
//! decides how one is checked: global (its disk and its target in one freespace component of
//! the map) or local (its straight sweep, and the later steps', clear of what was sensed). A
//! new contract provider that returns a monitor is monitored with no change here.

use super::route::nearest_component;
use super::{seg_point_distance, Exec, ReplanCause, Stop};
use crate::unknown::{self, Cylinder};
use crate::{Backend, Detection};
use c3c_geometry::{Freespace, Point, Polygon, Pose};
use c3c_model::world::Role;
use c3c_providers::contracts::Mode;
use c3c_task::provider::Monitor;
use c3c_task::Instance;

impl<'a, B: Backend> Exec<'a, B> {
    /// Scans when due; adds new detections to the map. Returns whether something new was seen.
    pub(super) fn perceive(&mut self, force: bool) {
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
    pub(super) fn new_sensed(&self, support: usize) -> Vec<Cylinder> {
        self.sensed[self.in_world..]
            .iter()
            .map(|(_, c)| c.clone())
            .filter(|c| c.support == support)
            .collect()
    }

    pub(super) fn new_sensed_disks(&self, support: usize) -> Vec<(Point, f64)> {
        self.new_sensed(support)
            .iter()
            .map(|c| (c.centre(), c.radius + self.opts.grow))
            .collect()
    }

    /// The map's footprints of the bodies on `support`, except `except`, at their current poses.
    pub(super) fn map_obstacles(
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

    pub(super) fn pose_of(&self, inst: &Instance, b: usize) -> Pose {
        let w = &inst.problem.world;
        if w.bodies[b].role == Role::Movable {
            self.b.body_pose(b)
        } else {
            w.bodies[b].pose
        }
    }

    pub(super) fn support_footprint(&self, inst: &Instance, s: usize) -> Polygon {
        inst.problem.world.bodies[s]
            .polygon
            .transformed(&self.pose_of(inst, s))
    }

    /// The running step's contract, on the map, from its monitors ([`super::Watch`]): every
    /// running monitor from where its disk is now to its target, and with local contracts the
    /// later steps' monitors as planned. How a [`Monitor`] is checked is the mode's: global, its
    /// two ends in one component of the map's freespace for its disk (sensed obstacles
    /// included); local, its straight sweep clear of the sensed obstacles.
    pub(super) fn contract_ok(&self, inst: &Instance) -> bool {
        let w = &self.watch;
        let pose = self.b.state().pose;
        let ride = pose.compose(&w.planned_from.inverse());
        let aim = w.actual_to.compose(&w.planned_to.inverse());
        let running = w.running.iter().all(|m| match m {
            Monitor::Disk {
                support,
                radius,
                from,
                to,
                except,
            } => {
                let (a, b) = (ride.apply(*from), aim.apply(*to));
                match self.opts.mode {
                    Mode::Global => self.disk_connected(inst, *support, except, *radius, a, b),
                    Mode::Local => self.local_ok(*support, &[(a, b, *radius)]),
                }
            }
        });
        running
            && (self.opts.mode == Mode::Global
                || w.later.iter().all(|m| match m {
                    Monitor::Disk {
                        support,
                        radius,
                        from,
                        to,
                        ..
                    } => self.local_ok(*support, &[(*from, *to, *radius)]),
                }))
    }

    /// `from` and `to` in one component of the map's freespace of a disk of `radius` on
    /// `support` (the bodies in `except` are not obstacles; sensed obstacles are).
    fn disk_connected(
        &self,
        inst: &Instance,
        support: usize,
        except: &[usize],
        radius: f64,
        from: Point,
        to: Point,
    ) -> bool {
        let w = &inst.problem.world;
        let mut obs: Vec<Polygon> = (0..w.bodies.len())
            .filter(|b| *b != support && !except.contains(b) && w.bodies[*b].on == Some(support))
            .map(|b| w.bodies[b].polygon.transformed(&self.pose_of(inst, b)))
            .collect();
        for c in self.new_sensed(support) {
            obs.push(unknown::footprint(&c, self.opts.grow));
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
    pub(super) fn local_ok(&self, support: usize, segments: &[(Point, Point, f64)]) -> bool {
        let disks = self.new_sensed_disks(support);
        segments.iter().all(|(a, b, r)| {
            disks
                .iter()
                .all(|(c, rc)| seg_point_distance(*c, *a, *b) >= rc + r)
        })
    }

    /// Checks the running contract when something new was sensed.
    pub(super) fn monitor(
        &mut self,
        check: &dyn Fn(&Self) -> bool,
        what: &str,
    ) -> Result<(), Stop> {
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
        Err(Stop::Replan(ReplanCause::ContractBroken, msg))
    }

    pub(super) fn straight_clear(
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
            obs.push(unknown::footprint(&c, self.opts.grow));
        }
        let sw = c3c_geometry::SweepWorld::new(&self.support_footprint(inst, support), &obs);
        sw.capsule_free(a, b, r - 1e-6)
    }

    /// The map's freespace of a disk of `radius` on `support` (sensed obstacles included).
    pub(super) fn map_freespace(
        &self,
        inst: Option<&Instance>,
        support: usize,
        except: Option<usize>,
        radius: f64,
    ) -> Option<Freespace> {
        let inst = inst?;
        let mut obs = self.map_obstacles(inst, support, except);
        for c in self.new_sensed(support) {
            obs.push(unknown::footprint(&c, self.opts.grow));
        }
        Some(Freespace::compute(
            &self.support_footprint(inst, support),
            radius,
            &obs,
        ))
    }
}
