//! Obstacle preparation for the diffeomorphism (general polygon operations): merging
//! obstacles into simple rings clipped to a convex workspace ([`merge_obstacles`]),
//! simplification that never shrinks a ring ([`simplify_outward`]), snapping vertices onto the
//! workspace's sides ([`snap_to_walls`]) and dropping the spikes that leaves
//! ([`drop_spikes`]).

use super::halfplane::HalfPlane;
use super::offset::dedup_ring;
use super::polygon::{Polygon, PolygonError};
use super::predicates::{segments_intersect, signed_area};
use super::vector::{Point, Vec2};
use geo::BooleanOps;

fn to_geo(points: &[Point]) -> geo::Polygon<f64> {
    Polygon {
        points: points.to_vec(),
    }
    .to_geo()
}

/// Splits a ring at repeated vertices (a ring pinched at a point) into simple rings.
pub fn split_pinches(ring: Vec<Point>, eps: f64, out: &mut Vec<Vec<Point>>) {
    let mut ring = ring;
    ring.dedup_by(|a, b| (*a).dist(*b) <= eps);
    while ring.len() >= 2 && ring[0].dist(ring[ring.len() - 1]) <= eps {
        ring.pop();
    }
    let n = ring.len();
    for i in 0..n {
        for j in i + 2..n {
            if ring[i].dist(ring[j]) <= eps {
                let a = ring[i..j].to_vec();
                let b = ring[j..].iter().chain(ring[..i].iter()).copied().collect();
                split_pinches(a, eps, out);
                split_pinches(b, eps, out);
                return;
            }
        }
    }
    out.push(ring);
}

/// Union, clip to `W`, fill holes, split pinches, simplify outwards; repeated until stable.
/// An error names a ring of the union that is not simple.
pub fn merge_obstacles(
    w: &[Point],
    obstacles: &[Polygon],
    simplify: f64,
) -> Result<Vec<Vec<Point>>, String> {
    let wgeo = to_geo(w);
    let mut current: Vec<geo::Polygon<f64>> = obstacles.iter().map(|p| p.to_geo()).collect();
    let mut rings: Vec<Vec<Point>> = Vec::new();
    for round in 0..6 {
        if current.is_empty() {
            return Ok(Vec::new());
        }
        let clipped = geo::unary_union(current.iter()).intersection(&wgeo);
        let mut changed = false;
        let mut raw = Vec::new();
        for poly in clipped.0 {
            changed |= !poly.interiors().is_empty();
            let ext: Vec<Point> = poly.exterior().0.iter().map(|c| [c.x, c.y]).collect();
            split_pinches(ext, 1e-10, &mut raw);
        }
        rings.clear();
        for ring in raw {
            match Polygon::new(ring) {
                Ok(p) => {
                    if round == 0 && simplify > 0.0 {
                        let s = simplify_outward(&p.points, simplify);
                        changed |= s.len() != p.points.len();
                        rings.push(s);
                    } else {
                        rings.push(p.points);
                    }
                }
                // slivers left by the clipping
                Err(PolygonError::ZeroArea { .. }) | Err(PolygonError::TooFewVertices { .. }) => {}
                Err(e) => {
                    return Err(format!(
                        "the union of the obstacles has a ring that is not simple: {e}"
                    ))
                }
            }
        }
        if !changed {
            break;
        }
        current = rings.iter().map(|r| to_geo(r)).collect();
    }
    Ok(rings)
}

pub enum Step {
    Remove(usize),
    Collapse(usize, Point),
}

/// Simplifies a counter-clockwise simple ring without shrinking it: cuts off concave (or
/// straight) vertices and replaces short edges between two convex vertices by the meeting point
/// of the neighbouring edges' lines, while every new vertex (and cut) stays within `tol` of the
/// original ring and the ring stays simple. Smallest added area first.
pub fn simplify_outward(ring: &[Point], tol: f64) -> Vec<Point> {
    let original = Polygon {
        points: ring.to_vec(),
    };
    let mut pts = ring.to_vec();
    if pts.len() > 2000 {
        return pts;
    }
    let mut blocked: Vec<(Point, Point)> = Vec::new();
    loop {
        let n = pts.len();
        if n <= 3 {
            break;
        }
        let mut best: Option<(f64, Step, (Point, Point))> = None;
        for i in 0..n {
            let (a, v, b, c) = (
                pts[(i + n - 1) % n],
                pts[i],
                pts[(i + 1) % n],
                pts[(i + 2) % n],
            );
            let turn_v = v.sub(a).cross(b.sub(v));
            let (step, area, key) = if turn_v <= 0.0 {
                let ab = b.sub(a);
                let len = ab.norm();
                if len <= 0.0 || ab.cross(v.sub(a)).abs() / len > tol {
                    continue;
                }
                let far = [0.25, 0.5, 0.75].iter().any(|&t| {
                    let q = [a[0] + t * ab[0], a[1] + t * ab[1]];
                    original.distance_to_point(q) > tol
                });
                if far {
                    continue;
                }
                (Step::Remove(i), -0.5 * turn_v, (v, v))
            } else {
                if b.sub(v).cross(c.sub(b)) <= 0.0 {
                    continue;
                }
                let (d1, d2) = (v.sub(a), b.sub(c));
                let den = d1.cross(d2);
                if den.abs() < 1e-300 {
                    continue;
                }
                let r = b.sub(v);
                let s = r.cross(d2) / den;
                let t = -d1.cross(r) / den;
                if s.is_nan() || t.is_nan() || s < 0.0 || t < 0.0 {
                    continue;
                }
                let x = [v[0] + s * d1[0], v[1] + s * d1[1]];
                let len = r.norm();
                let height = r.cross(x.sub(v)).abs() / len;
                if height.is_nan() || height > tol || original.distance_to_point(x) > tol {
                    continue;
                }
                (Step::Collapse(i, x), 0.5 * len * height, (v, b))
            };
            if blocked.contains(&key) {
                continue;
            }
            if best.as_ref().is_none_or(|b| area < b.0) {
                best = Some((area, step, key));
            }
        }
        let Some((_, step, key)) = best else {
            break;
        };
        let candidate: Vec<Point> = match step {
            Step::Remove(i) => (0..n).filter(|&k| k != i).map(|k| pts[k]).collect(),
            Step::Collapse(i, x) => {
                let j = (i + 1) % n;
                let mut out = Vec::with_capacity(n - 1);
                for (k, p) in pts.iter().enumerate() {
                    if k == i {
                        out.push(x);
                    } else if k != j {
                        out.push(*p);
                    }
                }
                out
            }
        };
        if ring_is_simple(&candidate) {
            pts = candidate;
            blocked.clear();
        } else {
            blocked.push(key);
        }
    }
    match Polygon::new(pts) {
        Ok(p) if p.area() >= original.area() - 1e-12 => p.points,
        _ => ring.to_vec(),
    }
}

/// True if no two non-adjacent edges of the ring meet (exact predicates) and it turns
/// counter-clockwise.
pub fn ring_is_simple(pts: &[Point]) -> bool {
    let n = pts.len();
    if n < 3 || signed_area(pts) <= 0.0 {
        return false;
    }
    for i in 0..n {
        let (a, b) = (pts[i], pts[(i + 1) % n]);
        if a.dist(b) == 0.0 {
            return false;
        }
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue;
            }
            if segments_intersect(a, b, pts[j], pts[(j + 1) % n]) {
                return false;
            }
        }
    }
    // adjacent edges folding back onto each other
    (0..n).all(|i| {
        let (a, v, b) = (pts[(i + n - 1) % n], pts[i], pts[(i + 1) % n]);
        v.sub(a).cross(b.sub(v)) != 0.0 || v.sub(a).dot(b.sub(v)) > 0.0
    })
}

/// Projects vertices within `tol` of a side line of `W` onto it (onto the corner if two).
pub fn snap_to_walls(ring: &[Point], wplanes: &[HalfPlane], tol: f64) -> Vec<Point> {
    ring.iter()
        .map(|&v| {
            let near: Vec<&HalfPlane> =
                wplanes.iter().filter(|h| h.value(v).abs() <= tol).collect();
            match near.as_slice() {
                [] => v,
                [h] => {
                    let s = h.value(v);
                    [v[0] - s * h.n[0], v[1] - s * h.n[1]]
                }
                [h, g, ..] => {
                    let det = h.n.cross(g.n);
                    if det.abs() < 1e-12 {
                        v
                    } else {
                        [
                            (h.o * g.n[1] - g.o * h.n[1]) / det,
                            (h.n[0] * g.o - g.n[0] * h.o) / det,
                        ]
                    }
                }
            }
        })
        .collect()
}

/// Removes what snapping can leave in a ring: repeated vertices (within `eps`) and spikes, where
/// the ring runs along a line and comes back on it (a sliver along `∂W` left by the boolean
/// operations, snapped flat).
pub fn drop_spikes(ring: Vec<Point>, eps: f64) -> Vec<Point> {
    let mut ring = dedup_ring(ring, eps);
    loop {
        let n = ring.len();
        if n < 3 {
            return ring;
        }
        let spike = (0..n).find(|&i| {
            let (a, v, b) = (ring[(i + n - 1) % n], ring[i], ring[(i + 1) % n]);
            let (e1, e2) = (v.sub(a), b.sub(v));
            e1.cross(e2).abs() <= 1e-12 * e1.norm() * e2.norm() && e1.dot(e2) < 0.0
        });
        match spike {
            Some(i) => {
                ring.remove(i);
                ring = dedup_ring(ring, eps);
            }
            None => return ring,
        }
    }
}

/// The side of `W` the segment `a b` lies on, if any.
pub fn wall_side(a: Point, b: Point, wplanes: &[HalfPlane], tol: f64) -> Option<usize> {
    wplanes
        .iter()
        .position(|h| h.value(a).abs() <= tol && h.value(b).abs() <= tol)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::offset::{grow_convex, FREESPACE_ARC_STEP};

    #[test]
    fn simplification_never_shrinks() {
        // a grown box (arcs at the corners) and a shallow notch
        let grown = grow_convex(
            &[[5.0, 5.0], [7.0, 5.0], [7.0, 6.0], [5.0, 6.0]],
            0.3,
            FREESPACE_ARC_STEP,
        );
        let p = Polygon::new(grown).unwrap();
        let s = simplify_outward(&p.points, 0.02);
        assert!(
            s.len() < p.points.len(),
            "{} -> {}",
            p.points.len(),
            s.len()
        );
        let sp = Polygon { points: s };
        for v in &p.points {
            // (the cut vertices lie on the new edges, up to rounding)
            assert!(sp.distance_to_point(*v) <= 1e-12, "{v:?}");
        }
        assert!(sp.area() > p.area());
        for v in &sp.points {
            assert!(p.distance_to_point(*v) <= 0.02 + 1e-12);
        }
        let notch = vec![[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [1.0, 0.99], [0.0, 1.0]];
        assert_eq!(simplify_outward(&notch, 0.02).len(), 4);
        assert_eq!(simplify_outward(&notch, 0.001).len(), 5);
    }

    #[test]
    fn spikes_along_a_line_are_dropped() {
        // a ring running down a side of W and back (as a sliver snapped flat leaves it)
        let ring = vec![
            [10.0, 4.0],
            [15.0, 4.7],
            [15.0, 0.0],
            [15.0, 0.0],
            [15.0, 15.0],
            [10.0, 15.0],
        ];
        let clean = drop_spikes(ring, 1e-9);
        assert_eq!(
            clean,
            vec![[10.0, 4.0], [15.0, 4.7], [15.0, 15.0], [10.0, 15.0]]
        );
        assert!(Polygon::new(clean).is_ok());
    }
}
