//! The local contract: is a straight move of a disk-shaped robot collision-free? A disk swept
//! along a segment is exactly a capsule; the checks use parry2d-f64.

use super::decompose::convex_pieces;
use super::polygon::{disk_inside_polygon, Point, Polygon, TOUCH_TOL};
use super::vector::Vec2;
use parry2d_f64::math::{Pose as ParryPose, Vector};
use parry2d_f64::query::intersection_test;
use parry2d_f64::shape::{Ball, Capsule, ConvexPolygon, Polyline, Segment};

fn vec2(p: Point) -> Vector {
    Vector::new(p[0], p[1])
}

/// One convex obstacle piece as a parry shape.
#[derive(Clone, Debug)]
enum PieceShape {
    Convex(ConvexPolygon),
    Segment(Segment),
    Point(Ball),
}

#[derive(Clone, Debug)]
struct Piece {
    lo: Point,
    hi: Point,
    shape: PieceShape,
    /// Translation for `Point` pieces (a ball is centred at its pose's origin).
    offset: Point,
}

impl Piece {
    fn new(points: &[Point]) -> Option<Piece> {
        let (lo, hi) = Polygon {
            points: points.to_vec(),
        }
        .bounding_box();
        let pts: Vec<Vector> = points.iter().map(|p| vec2(*p)).collect();
        let shape = match points.len() {
            0 => return None,
            1 => PieceShape::Point(Ball::new(0.0)),
            2 => PieceShape::Segment(Segment::new(pts[0], pts[1])),
            _ => match ConvexPolygon::from_convex_polyline(pts.clone())
                .or_else(|| ConvexPolygon::from_convex_hull(&pts))
            {
                Some(c) => PieceShape::Convex(c),
                // Degenerate (collinear) piece: its extreme points as a segment.
                None => PieceShape::Segment(Segment::new(vec2(lo), vec2(hi))),
            },
        };
        Some(Piece {
            lo,
            hi,
            shape,
            offset: points[0],
        })
    }

    fn hit_by(&self, capsule: &Capsule) -> bool {
        let id = ParryPose::identity();
        let res = match &self.shape {
            PieceShape::Convex(c) => intersection_test(&id, capsule, &id, c),
            PieceShape::Segment(s) => intersection_test(&id, capsule, &id, s),
            PieceShape::Point(b) => {
                let at = ParryPose::from_translation(vec2(self.offset));
                intersection_test(&id, capsule, &at, b)
            }
        };
        // An unsupported query is treated as a hit (conservative).
        res.map(|r| r.intersecting).unwrap_or(true)
    }
}

#[derive(Clone, Debug)]
struct Support {
    polygon: Polygon,
    boundary: Polyline,
}

/// Obstacles (and a support) prepared once for many capsule queries. Non-convex obstacles are
/// split into convex pieces (a parry `Polyline` would only test the boundary and miss a robot
/// entirely inside an obstacle); the support is kept as a polygon plus its boundary polyline.
#[derive(Clone, Debug)]
pub struct SweepWorld {
    /// `None` if the support failed validation: then nothing is free.
    support: Option<Support>,
    pieces: Vec<Piece>,
}

impl SweepWorld {
    /// Prepares `support` (validated with [`Polygon::new`]; an invalid one makes every query
    /// false) and `obstacles` (an invalid obstacle is replaced by its convex hull).
    pub fn new(support: &Polygon, obstacles: &[Polygon]) -> SweepWorld {
        let support = Polygon::new(support.points.clone()).ok().map(|polygon| {
            let n = polygon.points.len() as u32;
            let vertices = polygon.points.iter().map(|p| vec2(*p)).collect();
            let indices = (0..n).map(|i| [i, (i + 1) % n]).collect();
            Support {
                boundary: Polyline::new(vertices, Some(indices)),
                polygon,
            }
        });
        let pieces = obstacles
            .iter()
            .flat_map(convex_pieces)
            .filter_map(|p| Piece::new(&p))
            .collect();
        SweepWorld { support, pieces }
    }

    /// True iff the disk of `radius` swept straight from `a` to `b` stays inside the support
    /// and its interior misses every obstacle (touching allowed: penetration and protrusion up
    /// to [`TOUCH_TOL`]).
    ///
    /// Implemented as: `a`'s disk is inside the support, and the capsule of radius
    /// `radius - TOUCH_TOL` meets neither the support's boundary nor any obstacle piece. For
    /// `radius <= TOUCH_TOL` (a point robot) this degenerates to the segment, and touching a
    /// boundary then counts as contact (conservative). Non-finite input or a negative radius
    /// gives `false`.
    pub fn capsule_free(&self, a: Point, b: Point, radius: f64) -> bool {
        if !(a.is_finite() && b.is_finite() && radius.is_finite() && radius >= 0.0) {
            return false;
        }
        let Some(support) = &self.support else {
            return false;
        };
        if !support.polygon.contains_point(a) || !disk_inside_polygon(a, radius, &support.polygon) {
            return false;
        }
        let r = (radius - TOUCH_TOL).max(0.0);
        let capsule = Capsule::new(vec2(a), vec2(b), r);
        let id = ParryPose::identity();
        // `a` is inside, so the (connected) capsule is inside iff it misses the boundary.
        match intersection_test(&id, &capsule, &id, &support.boundary) {
            Ok(hit) if !hit.intersecting => {}
            _ => return false,
        }
        let lo = [a[0].min(b[0]) - r, a[1].min(b[1]) - r];
        let hi = [a[0].max(b[0]) + r, a[1].max(b[1]) + r];
        !self
            .pieces
            .iter()
            .any(|p| (0..2).all(|k| p.lo[k] <= hi[k] && lo[k] <= p.hi[k]) && p.hit_by(&capsule))
    }

    /// True iff the disk of `radius` standing at `p` is free (`capsule_free(p, p, radius)`).
    pub fn disk_free(&self, p: Point, radius: f64) -> bool {
        self.capsule_free(p, p, radius)
    }

    /// Number of convex obstacle pieces (for diagnostics).
    pub fn piece_count(&self) -> usize {
        self.pieces.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::predicates::{ring_edges, segment_segment_distance};

    fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Polygon {
        Polygon::new(vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]]).unwrap()
    }

    /// Exact distance between the segment `a..b` and the closed polygon.
    fn seg_poly_distance(a: Point, b: Point, poly: &Polygon) -> f64 {
        if poly.contains_point(a) {
            return 0.0;
        }
        ring_edges(&poly.points)
            .map(|(p, q)| segment_segment_distance(a, b, p, q))
            .fold(f64::INFINITY, f64::min)
    }

    fn world() -> (Polygon, Vec<Polygon>) {
        (rect(0.0, 0.0, 10.0, 10.0), vec![rect(4.0, 4.0, 6.0, 6.0)])
    }

    #[test]
    fn clear_and_blocked_segments() {
        let (s, o) = world();
        let w = SweepWorld::new(&s, &o);
        let r = 0.3;
        assert!(w.capsule_free([1.0, 1.0], [9.0, 1.0], r));
        assert!(w.capsule_free([1.0, 1.0], [1.0, 1.0], r)); // standing still
        assert!(w.disk_free([1.0, 1.0], r) && !w.disk_free([3.8, 5.0], r));
        assert!(!w.capsule_free([1.0, 5.0], [9.0, 5.0], r)); // through the obstacle
        assert!(!w.capsule_free([5.0, 5.0], [5.0, 5.0], r)); // inside the obstacle
        assert!(!w.capsule_free([4.5, 4.5], [5.5, 5.5], 0.1)); // entirely inside it
        assert!(!w.capsule_free([1.0, 3.8], [9.0, 3.8], r)); // clips its side
                                                             // grazing: the capsule boundary exactly touches the obstacle's bottom edge
        assert!(w.capsule_free([1.0, 4.0 - r], [9.0, 4.0 - r], r));
        assert!(w.capsule_free([1.0, 6.0 + r], [9.0, 6.0 + r], r));
        assert!(!w.capsule_free([1.0, 4.0 - r + 1e-5], [9.0, 4.0 - r + 1e-5], r));
        // grazing a corner at exactly r, diagonally
        let d = r / 2f64.sqrt();
        let c = 6.0 + d; // the line x + y = 2c passes exactly r from the corner (6, 6)
        assert!(w.capsule_free([c - 2.0, c + 2.0], [c + 2.0, c - 2.0], r));
        assert!(!w.capsule_free([c - 2.0 - 1e-5, c + 2.0], [c + 2.0 - 1e-5, c - 2.0], r));
        assert!(w.capsule_free([6.0 + d, 6.0 + d], [8.0, 8.0], r));
        assert!(!w.capsule_free([6.0 + d - 1e-4, 6.0 + d - 1e-4], [8.0, 8.0], r));
    }

    #[test]
    fn obstacle_inside_the_capsule() {
        let s = rect(0.0, 0.0, 10.0, 10.0);
        // a tiny obstacle near the middle of the swept region, touching neither the segment
        // nor the capsule's end disks
        let tiny = rect(5.0, 5.15, 5.05, 5.2);
        let w = SweepWorld::new(&s, std::slice::from_ref(&tiny));
        assert!(!w.capsule_free([2.0, 5.0], [8.0, 5.0], 0.3));
        assert!(w.capsule_free([2.0, 4.8], [8.0, 4.8], 0.3)); // 0.35 away
    }

    #[test]
    fn capsule_must_stay_in_support() {
        let (s, o) = world();
        let w = SweepWorld::new(&s, &o);
        let r = 0.3;
        assert!(!w.capsule_free([1.0, 1.0], [9.0, 0.2], r)); // end disk leaves
        assert!(!w.capsule_free([1.0, 0.2], [9.0, 1.0], r)); // start disk leaves
        assert!(!w.capsule_free([1.0, 1.0], [12.0, 1.0], r)); // ends outside
        assert!(!w.capsule_free([-2.0, 1.0], [-1.0, 1.0], r)); // entirely outside
        assert!(!w.capsule_free([-2.0, -2.0], [12.0, 12.0], r)); // starts outside, crosses
        assert!(w.capsule_free([r, r], [10.0 - r, r], r)); // hugging the edge exactly
        assert!(!w.capsule_free([r, r], [10.0 - r + 1e-5, r], r));
        // non-convex support: cutting the reflex corner of an L leaves it
        let l = Polygon::new(vec![
            [0.0, 0.0],
            [6.0, 0.0],
            [6.0, 2.0],
            [2.0, 2.0],
            [2.0, 6.0],
            [0.0, 6.0],
        ])
        .unwrap();
        let w = SweepWorld::new(&l, &[]);
        assert!(!w.capsule_free([5.0, 1.0], [1.0, 5.0], 0.3));
        assert!(w.capsule_free([5.0, 1.0], [1.0, 1.0], 0.3));
        assert!(w.capsule_free([1.0, 1.0], [1.0, 5.0], 0.3));
    }

    #[test]
    fn non_convex_obstacle() {
        let s = rect(0.0, 0.0, 10.0, 10.0);
        let u = Polygon::new(vec![
            [2.0, 2.0],
            [8.0, 2.0],
            [8.0, 8.0],
            [6.0, 8.0],
            [6.0, 4.0],
            [4.0, 4.0],
            [4.0, 8.0],
            [2.0, 8.0],
        ])
        .unwrap();
        let w = SweepWorld::new(&s, std::slice::from_ref(&u));
        assert!(w.piece_count() >= 3);
        assert!(w.capsule_free([5.0, 9.5], [5.0, 5.0], 0.5)); // into the pocket
        assert!(!w.capsule_free([5.0, 9.5], [5.0, 3.0], 0.5)); // through its floor
        assert!(!w.capsule_free([3.0, 3.0], [3.0, 7.0], 0.1)); // inside an arm
        assert!(!w.capsule_free([5.0, 9.5], [5.0, 5.0], 1.05)); // pocket too narrow
    }

    #[test]
    fn degenerate_inputs() {
        let (s, o) = world();
        let w = SweepWorld::new(&s, &o);
        assert!(!w.capsule_free([f64::NAN, 1.0], [2.0, 2.0], 0.1));
        assert!(!w.capsule_free([1.0, 1.0], [2.0, f64::INFINITY], 0.1));
        assert!(!w.capsule_free([1.0, 1.0], [2.0, 2.0], -0.1));
        assert!(!w.capsule_free([1.0, 1.0], [2.0, 2.0], f64::NAN));
        // zero radius
        assert!(w.capsule_free([1.0, 1.0], [9.0, 1.0], 0.0));
        assert!(!w.capsule_free([1.0, 5.0], [9.0, 5.0], 0.0));
        // invalid support: nothing is free; no obstacles: fine
        let bad = SweepWorld::new(
            &Polygon {
                points: vec![[0.0, 0.0]],
            },
            &[],
        );
        assert!(!bad.capsule_free([0.0, 0.0], [0.0, 0.0], 0.0));
        let empty = SweepWorld::new(&s, &[]);
        assert!(empty.capsule_free([5.0, 5.0], [6.0, 6.0], 1.0));
        // invalid obstacles: a bow-tie (its hull blocks), a point, a segment
        let w = SweepWorld::new(
            &s,
            &[
                Polygon {
                    points: vec![[4.0, 4.0], [6.0, 6.0], [6.0, 4.0], [4.0, 6.0]],
                },
                Polygon {
                    points: vec![[2.0, 8.0]],
                },
                Polygon {
                    points: vec![[8.0, 1.0], [8.0, 3.0]],
                },
            ],
        );
        assert!(!w.capsule_free([5.0, 3.0], [5.0, 4.5], 0.1));
        assert!(!w.capsule_free([1.0, 8.0], [3.0, 8.0], 0.1));
        assert!(!w.capsule_free([7.0, 2.0], [9.0, 2.0], 0.1));
        assert!(w.capsule_free([1.0, 8.0 - 0.1], [3.0, 8.0 - 0.1], 0.1));
    }

    #[test]
    fn agrees_with_exact_distances() {
        let support = rect(0.0, 0.0, 10.0, 10.0);
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut obstacles = Vec::new();
        for _ in 0..15 {
            let (x, y) = (next() * 9.0, next() * 9.0);
            let (w, h) = (0.2 + next() * 0.8, 0.2 + next() * 0.8);
            obstacles.push(rect(x, y, x + w, y + h));
        }
        let world = SweepWorld::new(&support, &obstacles);
        let (mut free, mut blocked) = (0, 0);
        for _ in 0..3000 {
            let a = [next() * 11.0 - 0.5, next() * 11.0 - 0.5];
            let b = [next() * 11.0 - 0.5, next() * 11.0 - 0.5];
            let r = next() * 0.5;
            let to_support = ring_edges(&support.points)
                .map(|(p, q)| segment_segment_distance(a, b, p, q))
                .fold(f64::INFINITY, f64::min);
            let to_obstacles = obstacles
                .iter()
                .map(|o| seg_poly_distance(a, b, o))
                .fold(f64::INFINITY, f64::min);
            let slack = (r - TOUCH_TOL).max(0.0);
            let margin = to_support.min(to_obstacles) - slack;
            if margin.abs() < 1e-7 {
                continue; // too close to the threshold to call
            }
            let expected = support.contains_point(a) && margin > 0.0;
            assert_eq!(world.capsule_free(a, b, r), expected, "{a:?} {b:?} {r}");
            if expected {
                free += 1;
            } else {
                blocked += 1;
            }
        }
        assert!(free > 100 && blocked > 100, "{free} {blocked}");
    }
}
