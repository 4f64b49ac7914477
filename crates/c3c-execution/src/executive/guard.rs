//! The held body's guard: while the robot pushes, the body it holds must stay on its support
//! and clear of the map (the other bodies where they stand, and what was sensed). The reactive
//! layer drives the pair's disk, and a straight push steers the disk's centre; neither sees
//! the held body's own footprint, which a turn of the robot swings about it. So every Push-Walk
//! command, and every pose of the final turn about the pair's disk centre, is checked against
//! the footprint first, and one that fails the check is not taken.

use super::Exec;
use crate::Backend;
use c3c_geometry::{polygon_inside_polygon, polygons_overlap, Point, Polygon, Pose};
use c3c_task::Instance;

/// Poses of a turn are checked at most this far apart (radians: 1 degree; a 1.2 m cart's
/// corner moves about 1 cm between two checks).
const TURN_CHECK_STEP: f64 = std::f64::consts::PI / 180.0;

/// The held body, rigid with the robot, and the map it must stay clear of.
pub(super) struct HeldGuard {
    name: String,
    /// The held body's pose in the robot's frame.
    grip: Pose,
    /// Its polygon, in its own frame.
    shape: Polygon,
    support_name: String,
    support: Polygon,
    /// The bodies on the support except the held one, where the map has them.
    obstacles: Vec<(String, Polygon)>,
}

impl<'a, B: Backend> Exec<'a, B> {
    /// The guard of the body the robot holds now; `None` when it holds nothing.
    pub(super) fn held_guard(&self, inst: &Instance) -> Option<HeldGuard> {
        let s = self.b.state();
        let h = s.holding?;
        let w = &inst.problem.world;
        let obstacles = (0..w.bodies.len())
            .filter(|b| *b != s.support && *b != h && w.bodies[*b].on == Some(s.support))
            .map(|b| {
                (
                    w.bodies[b].name.clone(),
                    w.bodies[b].polygon.transformed(&self.pose_of(inst, b)),
                )
            })
            .collect();
        Some(HeldGuard {
            name: w.bodies[h].name.clone(),
            grip: s.pose.relative(&self.b.body_pose(h)),
            shape: w.bodies[h].polygon.clone(),
            support_name: w.bodies[s.support].name.clone(),
            support: self.support_footprint(inst, s.support),
            obstacles,
        })
    }
}

impl HeldGuard {
    /// With the robot at `robot`: `None` if the held body lies on its support, clear of the
    /// map's bodies and of the sensed disks `sensed` (centre, radius grown by the localisation
    /// margin); else why not.
    pub(super) fn refuses(&self, robot: &Pose, sensed: &[(Point, f64)]) -> Option<String> {
        let fp = self.shape.transformed(&robot.compose(&self.grip));
        if !polygon_inside_polygon(&fp, &self.support) {
            return Some(format!(
                "`{}` would leave `{}`",
                self.name, self.support_name
            ));
        }
        if let Some((other, _)) = self
            .obstacles
            .iter()
            .find(|(_, o)| polygons_overlap(&fp, o))
        {
            return Some(format!("`{}` would run into `{other}`", self.name));
        }
        if let Some((c, _)) = sensed
            .iter()
            .find(|(c, r)| fp.contains_point(*c) || fp.distance_to_point(*c) < *r)
        {
            return Some(format!(
                "`{}` would run into the sensed obstacle at ({:.2}, {:.2})",
                self.name, c[0], c[1]
            ));
        }
        None
    }

    /// The turn of the robot from `from` to `heading` about the point `about` (rigid, the short
    /// way round), checked at most [`TURN_CHECK_STEP`] apart, the end included: `None` if every
    /// pose passes [`HeldGuard::refuses`].
    pub(super) fn refuses_turn(
        &self,
        from: &Pose,
        about: Point,
        heading: f64,
        sensed: &[(Point, f64)],
    ) -> Option<String> {
        let turn = c3c_geometry::normalize_angle(heading - from.theta);
        let n = ((turn.abs() / TURN_CHECK_STEP).ceil() as usize).max(1);
        (1..=n).find_map(|i| {
            let p = from.turned_about(about, turn * i as f64 / n as f64);
            self.refuses(&p, sensed)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn guard() -> HeldGuard {
        // A 1 x 0.5 cart held 0.5 m ahead of the robot, on a 4 x 4 ground with a box at (3, 2).
        let square = |x0: f64, y0: f64, x1: f64, y1: f64| {
            Polygon::new(vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]]).expect("a rectangle")
        };
        HeldGuard {
            name: "cart".into(),
            grip: Pose::new(0.5, 0.0, 0.0),
            shape: Polygon::rectangle(0.5, 1.0),
            support_name: "ground".into(),
            support: square(0.0, 0.0, 4.0, 4.0),
            obstacles: vec![("box".into(), square(2.8, 1.5, 3.4, 2.5))],
        }
    }

    #[test]
    fn the_held_body_must_stay_on_its_support_and_clear_of_the_map() {
        let g = guard();
        assert_eq!(g.refuses(&Pose::new(1.0, 2.0, 0.0), &[]), None);
        let off = g.refuses(&Pose::new(1.0, 0.3, 0.0), &[]);
        assert_eq!(off.as_deref(), Some("`cart` would leave `ground`"));
        let into = g.refuses(&Pose::new(2.4, 2.0, 0.0), &[]);
        assert_eq!(into.as_deref(), Some("`cart` would run into `box`"));
        let sensed = g.refuses(&Pose::new(1.0, 2.0, 0.0), &[([1.9, 2.0], 0.2)]);
        assert!(sensed.is_some_and(|s| s.contains("sensed obstacle at (1.90, 2.00)")));
    }

    /// A half turn about the robot's centre swings the cart through the box although it ends
    /// clear of it; the same turn far from the box is clear.
    #[test]
    fn a_turn_is_checked_along_its_arc() {
        let g = guard();
        let half = std::f64::consts::PI;
        let near = Pose::new(2.9, 0.9, 0.0);
        assert!(g.refuses(&near, &[]).is_none());
        let end = near.turned_about(near.xy(), half);
        assert!(
            g.refuses(&end, &[]).is_none(),
            "the turn ends clear of the box"
        );
        assert!(g.refuses_turn(&near, near.xy(), half, &[]).is_some());
        let far = Pose::new(1.0, 2.0, 0.0);
        assert!(g.refuses_turn(&far, far.xy(), half, &[]).is_none());
    }
}
