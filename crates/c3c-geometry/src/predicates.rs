//! Exact predicates and the small measures built on them: orientation (Shewchuk's adaptive
//! `orient2d`, through geo's `RobustKernel`), segment intersection, point location in a ring,
//! point-segment and segment-segment distances, signed area.
//!
//! **Boundary rule of point location**: rings are closed sets. [`locate_in_ring`] tells
//! `Inside`, `Boundary` and `Outside` apart exactly (the boundary test is an exact collinearity
//! test plus a box test, the inside test a winding number whose crossings are decided by
//! `orient2d`); [`point_in_ring`] counts the boundary as inside. For a simple ring the winding
//! number and the even-odd rule agree; for a self-overlapping ring the winding number (non-zero
//! rule) is used.

use super::vector::{Point, Vec2};
use geo::kernels::{Kernel, RobustKernel};

pub use geo::kernels::Orientation;

fn coord(p: Point) -> geo::Coord<f64> {
    geo::Coord { x: p[0], y: p[1] }
}

/// Exact orientation of the triangle `(p, q, r)`.
pub fn orient(p: Point, q: Point, r: Point) -> Orientation {
    RobustKernel::orient2d(coord(p), coord(q), coord(r))
}

/// `p` lies on the closed segment `a..b` (exact for collinearity).
pub fn on_segment(p: Point, a: Point, b: Point) -> bool {
    orient(a, b, p) == Orientation::Collinear
        && p[0] >= a[0].min(b[0])
        && p[0] <= a[0].max(b[0])
        && p[1] >= a[1].min(b[1])
        && p[1] <= a[1].max(b[1])
}

/// The closed segments `a..b` and `c..d` share at least one point (exact predicate).
pub fn segments_intersect(a: Point, b: Point, c: Point, d: Point) -> bool {
    let o1 = orient(a, b, c);
    let o2 = orient(a, b, d);
    let o3 = orient(c, d, a);
    let o4 = orient(c, d, b);
    let proper = o1 != o2
        && o3 != o4
        && o1 != Orientation::Collinear
        && o2 != Orientation::Collinear
        && o3 != Orientation::Collinear
        && o4 != Orientation::Collinear;
    proper
        || on_segment(c, a, b)
        || on_segment(d, a, b)
        || on_segment(a, c, d)
        || on_segment(b, c, d)
}

/// Distance from `p` to the closed segment `a..b`.
pub fn point_segment_distance(p: Point, a: Point, b: Point) -> f64 {
    let ab = b.sub(a);
    let len2 = ab.dot(ab);
    let t = if len2 > 0.0 {
        (p.sub(a).dot(ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    p.dist([a[0] + t * ab[0], a[1] + t * ab[1]])
}

/// Distance between the closed segments `a..b` and `c..d` (0 if they intersect).
pub fn segment_segment_distance(a: Point, b: Point, c: Point, d: Point) -> f64 {
    if segments_intersect(a, b, c, d) {
        return 0.0;
    }
    point_segment_distance(a, c, d)
        .min(point_segment_distance(b, c, d))
        .min(point_segment_distance(c, a, b))
        .min(point_segment_distance(d, a, b))
}

/// Signed (shoelace) area of a ring: positive for counter-clockwise.
pub fn signed_area(points: &[Point]) -> f64 {
    let n = points.len();
    if n < 3 {
        return 0.0;
    }
    // Relative to the first vertex, to limit cancellation far from the origin.
    let o = points[0];
    let mut s = 0.0;
    for i in 1..n - 1 {
        s += points[i].sub(o).cross(points[i + 1].sub(o));
    }
    0.5 * s
}

/// Edges of a ring as `(start, end)` pairs, cyclically.
pub fn ring_edges(points: &[Point]) -> impl Iterator<Item = (Point, Point)> + '_ {
    let n = points.len();
    (0..n).map(move |i| (points[i], points[(i + 1) % n]))
}

/// Where a point lies relative to a closed ring.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Location {
    /// In the interior (non-zero winding number, not on the boundary).
    Inside,
    /// On an edge or a vertex.
    Boundary,
    /// Neither (also for a non-finite point or a ring of fewer than 3 vertices).
    Outside,
}

/// Exact location of `p` relative to the ring `ring` (open or closed, either orientation); see
/// the module's boundary rule.
pub fn locate_in_ring(p: Point, ring: &[Point]) -> Location {
    if !p.is_finite() || ring.len() < 3 {
        return Location::Outside;
    }
    let mut winding = 0i64;
    for (a, b) in ring_edges(ring) {
        if on_segment(p, a, b) {
            return Location::Boundary;
        }
        if a[1] <= p[1] {
            if b[1] > p[1] && orient(a, b, p) == Orientation::CounterClockwise {
                winding += 1;
            }
        } else if b[1] <= p[1] && orient(a, b, p) == Orientation::Clockwise {
            winding -= 1;
        }
    }
    if winding != 0 {
        Location::Inside
    } else {
        Location::Outside
    }
}

/// `p` lies in the closed ring (boundary included), exactly.
pub fn point_in_ring(p: Point, ring: &[Point]) -> bool {
    locate_in_ring(p, ring) != Location::Outside
}

/// `p` lies in the closed geo polygon: in its exterior ring and in no hole's interior (a point
/// on a hole's boundary is in the polygon).
pub fn point_in_geo_polygon(p: Point, poly: &geo::Polygon<f64>) -> bool {
    let ring =
        |ls: &geo::LineString<f64>| -> Vec<Point> { ls.coords().map(|c| [c.x, c.y]).collect() };
    point_in_ring(p, &ring(poly.exterior()))
        && poly
            .interiors()
            .iter()
            .all(|h| locate_in_ring(p, &ring(h)) != Location::Inside)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    /// Even-odd crossing count with rational-free brute force: a point is inside iff a
    /// horizontal ray to the right crosses the boundary an odd number of times, evaluated on
    /// points that are well away from the boundary (so rounding cannot matter).
    fn brute_inside(p: Point, ring: &[Point]) -> bool {
        let mut odd = false;
        for (a, b) in ring_edges(ring) {
            if (a[1] > p[1]) != (b[1] > p[1]) {
                let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
                if x > p[0] {
                    odd = !odd;
                }
            }
        }
        odd
    }

    fn star(n: usize, seed: u64) -> Vec<Point> {
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / n as f64;
                let r = 1.0 + 4.0 * rng.random::<f64>();
                [r * a.cos(), r * a.sin()]
            })
            .collect()
    }

    #[test]
    fn point_location_matches_brute_force() {
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(7);
        for seed in 0..20 {
            let ring = star(5 + seed as usize, seed);
            for _ in 0..400 {
                let p = [
                    10.0 * rng.random::<f64>() - 5.0,
                    10.0 * rng.random::<f64>() - 5.0,
                ];
                let d = ring_edges(&ring)
                    .map(|(a, b)| point_segment_distance(p, a, b))
                    .fold(f64::INFINITY, f64::min);
                if d < 1e-9 {
                    continue;
                }
                let want = brute_inside(p, &ring);
                assert_eq!(locate_in_ring(p, &ring) == Location::Inside, want, "{p:?}");
                let mut cw = ring.clone();
                cw.reverse();
                assert_eq!(point_in_ring(p, &cw), want);
            }
        }
    }

    #[test]
    fn boundary_points_are_located_exactly() {
        let sq = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        assert_eq!(locate_in_ring([0.5, 0.0], &sq), Location::Boundary);
        assert_eq!(locate_in_ring([1.0, 1.0], &sq), Location::Boundary);
        assert_eq!(locate_in_ring([0.0, 0.3], &sq), Location::Boundary);
        assert_eq!(locate_in_ring([0.5, 0.5], &sq), Location::Inside);
        assert_eq!(locate_in_ring([1.0 + 1e-15, 0.5], &sq), Location::Outside);
        assert_eq!(locate_in_ring([f64::NAN, 0.5], &sq), Location::Outside);
        // A point on a skew edge that rounding puts off the line is not on the boundary; one
        // exactly on it is.
        let tri = [[0.0, 0.0], [3.0, 1.0], [0.0, 1.0]];
        assert_eq!(locate_in_ring([1.5, 0.5], &tri), Location::Boundary);
        let hole = geo::Polygon::new(
            geo::LineString::from(vec![(0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (0.0, 4.0)]),
            vec![geo::LineString::from(vec![
                (1.0, 1.0),
                (2.0, 1.0),
                (2.0, 2.0),
                (1.0, 2.0),
            ])],
        );
        assert!(point_in_geo_polygon([0.5, 0.5], &hole));
        assert!(!point_in_geo_polygon([1.5, 1.5], &hole));
        assert!(point_in_geo_polygon([1.5, 1.0], &hole));
    }
}
