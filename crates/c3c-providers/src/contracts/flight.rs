//! `flight`: nothing too tall under the flight path of a jump.
//!
//! The robot flies from its take-off pose to its landing pose in a straight line (seen from
//! above), so the ground it passes over is the capsule its disk sweeps between the two. The
//! height of the flight is not modelled; the domain declares how far above the higher of the two
//! surfaces the jump's apex is guaranteed to clear (`max-obstacle-height`), and the contract
//! holds iff no body under the flight path has a top above that.

use super::{footprint, static_body, static_real, ContractContext};
use c3c_geometry::hull::convex_hull;
use c3c_geometry::predicates::{point_segment_distance, ring_edges, segment_segment_distance};
use c3c_geometry::{Point, Polygon, TOUCH_TOL};
use c3c_model::signature::{ContractSig, Cost, BODY, POSE, REAL, ROBOT};
use c3c_model::world::{Role, World};
use c3c_model::ObjectId;
use c3c_task::provider::{Contract, GapFn};
use c3c_task::{Config, Statics, Value};
use geo::{BooleanOps, Intersects};

pub static SIG: ContractSig = ContractSig {
    name: "flight",
    params: &[
        ("robot", ROBOT),
        ("from", BODY),
        ("to", BODY),
        ("takeoff", POSE),
        ("landing", POSE),
        ("max-obstacle-height", REAL),
    ],
    cost: Cost::Cheap,
    mode_dependent: false,
    goal_test: false,
    doc: "No body (other than a held one) whose top is higher than `max(z(from), z(to)) + max-obstacle-height` overlaps the robot's disk swept in a straight line from `takeoff` to `landing` (penetration up to 1e-6 m counts as clear). Unknown obstacles and the flight's height profile are not modelled.",
};

pub struct Flight;

/// Distance from the closed segment `a..b` to the closed polygon `poly` (0 if they meet).
fn segment_polygon_distance(a: Point, b: Point, poly: &Polygon) -> f64 {
    if poly.contains_point(a) || poly.contains_point(b) {
        return 0.0;
    }
    ring_edges(&poly.points)
        .map(|(c, d)| segment_segment_distance(a, b, c, d))
        .fold(f64::INFINITY, f64::min)
}

/// The bodies whose top is higher than `ceiling` and whose footprint in `cfg` the disk of
/// `radius` swept from `a` to `b` penetrates by more than [`TOUCH_TOL`]. The held body travels
/// with the robot and is left out.
pub fn tall_bodies_under(
    world: &World,
    cfg: &Config,
    a: Point,
    b: Point,
    radius: f64,
    ceiling: f64,
) -> Vec<usize> {
    (0..world.bodies.len())
        .filter(|&o| world.bodies[o].z > ceiling + 1e-9 && cfg.holding != Some(o))
        .filter(|&o| segment_polygon_distance(a, b, &footprint(world, cfg, o)) < radius - TOUCH_TOL)
        .collect()
}

/// The height a body under the flight may reach: `max(z(from), z(to)) + max_obstacle_height`.
fn ceiling(world: &World, from: usize, to: usize, max_obstacle_height: f64) -> f64 {
    world.bodies[from].z.max(world.bodies[to].z) + max_obstacle_height
}

impl Contract for Flight {
    fn signature(&self) -> &'static ContractSig {
        &SIG
    }

    fn decide(&self, cx: &ContractContext, args: &[Value], cfg: &Config) -> Option<bool> {
        let w = cx.world;
        let (from, to) = (cx.body(args.get(1)?)?, cx.body(args.get(2)?)?);
        let (t, l) = (args.get(3)?.as_pose()?, args.get(4)?.as_pose()?);
        let h = args.get(5)?.as_real()?;
        if !h.is_finite() {
            return Some(false);
        }
        let top = ceiling(w, from, to, h);
        Some(tall_bodies_under(w, cfg, t.xy(), l.xy(), w.robot.radius, top).is_empty())
    }

    /// From static facts, with the convention `jump`'s pruning uses too (the take-off lies on
    /// `from` and the landing on `to`, as the domain's `(= (on ?r) ?from)` and `fits-on ?r ?to`
    /// requirements keep them): when `from` and `to` never move and the static bodies taller
    /// than the ceiling cut the convex hull of the two footprints so that no piece of what is
    /// left meets both, every straight flight from one to the other passes over one of them
    /// (a segment from `from` to `to` lies in the hull and would join such a piece).
    ///
    /// The tall bodies are looked up in the R-tree of `statics` by the hull's box.
    fn impossible(
        &self,
        args: &[Option<Value>],
        world: &World,
        statics: &Statics,
    ) -> Option<String> {
        let (from, to) = (static_body(world, args, 1)?, static_body(world, args, 2)?);
        let h = static_real(args, 5)?;
        let (fb, tb) = (&world.bodies[from], &world.bodies[to]);
        if fb.role == Role::Movable || tb.role == Role::Movable || from == to {
            return None;
        }
        let top = ceiling(world, from, to, h);
        let (a, b) = (statics.footprint(from), statics.footprint(to));
        let mut pts = a.points.clone();
        pts.extend_from_slice(&b.points);
        let hull = Polygon {
            points: convex_hull(&pts),
        };
        if hull.points.len() < 3 {
            return None;
        }
        // A witness first: a point inside both footprints, or a segment from inside one to
        // inside the other, that passes over no tall body (more than 1e-6 away from each). It
        // lies in the hull, so the piece of the hull minus the tall bodies that holds it meets
        // both footprints, and the exact test below would find that piece.
        let inside = |poly: &Polygon, p: Point| {
            poly.contains_point(p)
                && ring_edges(&poly.points).all(|(c, d)| point_segment_distance(p, c, d) > 1e-6)
        };
        let clear = |p: Point, q: Point| {
            let lo = [p[0].min(q[0]), p[1].min(q[1])];
            let hi = [p[0].max(q[0]), p[1].max(q[1])];
            statics
                .fixed_near(lo, hi, 1e-6)
                .into_iter()
                .filter(|&o| world.bodies[o].z > top + 1e-9)
                .all(|o| segment_polygon_distance(p, q, statics.footprint(o)) > 1e-6)
        };
        let (ca, cb) = (a.centroid(), b.centroid());
        let witness = if inside(a, cb) && inside(b, cb) {
            clear(cb, cb)
        } else if inside(a, ca) && inside(b, ca) {
            clear(ca, ca)
        } else {
            inside(a, ca) && inside(b, cb) && clear(ca, cb)
        };
        if witness {
            return None;
        }
        let (lo, hi) = hull.bounding_box();
        let near: Vec<usize> = statics
            .fixed_near(lo, hi, 0.0)
            .into_iter()
            .filter(|&o| world.bodies[o].z > top + 1e-9)
            .collect();
        if near.is_empty() {
            return None;
        }
        let hull_geo = hull.to_geo();
        let tall: Vec<(usize, geo::Polygon<f64>)> = near
            .into_iter()
            .map(|o| (o, statics.footprint(o).to_geo()))
            .filter(|(_, g)| g.intersects(&hull_geo))
            .collect();
        if tall.is_empty() {
            return None;
        }
        let cut = geo::unary_union(tall.iter().map(|(_, g)| g));
        let left = hull_geo.difference(&cut);
        let (a_geo, b_geo) = (a.to_geo(), b.to_geo());
        if left
            .0
            .iter()
            .any(|piece| piece.intersects(&a_geo) && piece.intersects(&b_geo))
        {
            return None;
        }
        let names: Vec<String> = tall
            .iter()
            .map(|(o, _)| format!("`{}` (z = {})", world.bodies[*o].name, world.bodies[*o].z))
            .collect();
        Some(format!(
            "every straight flight from `{}` to `{}` passes over {}, taller than {top:.3} (the higher surface, z = {}, plus max-obstacle-height {h})",
            fb.name,
            tb.name,
            names.join(", "),
            fb.z.max(tb.z)
        ))
    }

    fn has_blockers(&self) -> bool {
        true
    }

    /// Only when both ends of the flight are known: the contract fails with everything where
    /// it is iff a tall body lies under the path, and then the robot (whose pose is the
    /// take-off) or the tall movable bodies under the path must move. Static bodies under the
    /// path cannot move; the robot moving still may clear them.
    fn blockers(
        &self,
        args: &[Option<Value>],
        world: &World,
        cfg: &Config,
        _gap: GapFn,
    ) -> Option<Vec<ObjectId>> {
        let pose = |i: usize| args.get(i)?.as_ref()?.as_pose();
        let body = |i: usize| match world.object_kind(args.get(i)?.as_ref()?.as_obj()?)? {
            c3c_model::world::ObjectKind::Body(b) => Some(b),
            _ => None,
        };
        let (from, to) = (body(1)?, body(2)?);
        let (t, l) = (pose(3)?, pose(4)?);
        let h = args.get(5)?.as_ref()?.as_real()?;
        let under = tall_bodies_under(
            world,
            cfg,
            t.xy(),
            l.xy(),
            world.robot.radius,
            ceiling(world, from, to, h),
        );
        if under.is_empty() {
            return None;
        }
        let mut movers = vec![0];
        movers.extend(
            under
                .into_iter()
                .filter(|&b| world.bodies[b].role == Role::Movable)
                .map(|b| world.object_of_body(b)),
        );
        Some(movers)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use c3c_geometry::Pose;

    fn square(cx: f64, cy: f64, half: f64) -> Polygon {
        Polygon::rectangle(2.0 * half, 2.0 * half).transformed(&Pose::new(cx, cy, 0.0))
    }

    #[test]
    fn segment_polygon_distance_is_zero_when_crossing_and_the_gap_otherwise() {
        let p = square(0.0, 0.0, 0.5);
        assert_eq!(segment_polygon_distance([-2.0, 0.0], [2.0, 0.0], &p), 0.0);
        assert_eq!(segment_polygon_distance([0.0, 0.0], [0.1, 0.0], &p), 0.0);
        let d = segment_polygon_distance([-2.0, 1.0], [2.0, 1.0], &p);
        assert!((d - 0.5).abs() < 1e-12, "{d}");
        let d = segment_polygon_distance([1.5, 0.0], [3.0, 0.0], &p);
        assert!((d - 1.0).abs() < 1e-12, "{d}");
    }
}
