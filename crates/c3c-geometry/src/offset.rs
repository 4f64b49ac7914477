//! Minkowski offsets of convex rings by a disk, with the arc step as a parameter.
//!
//! * [`grow_convex`] is **conservative**: the round corners are approximated by segments
//!   tangent to the arc (circumscribed), so the result contains `piece ⊕ disk(r)` and every
//!   boundary point is at distance `>= r` from the piece, at most `r / cos(step / 2)`.
//! * [`grow_convex_inscribed`] is the inner approximation: corner vertices lie on the arc, so
//!   the result lies within `r` of the piece (used for the diffeomorphism's collars, which must
//!   stay inside a known region).

use super::vector::{Point, Vec2};
use super::Polygon;

/// Arc step of the freespace (the `motion` and `carry` contracts): corners overshoot by at most
/// `r (1 / cos(π/32) - 1)`, 0.5% of `r`.
pub const FREESPACE_ARC_STEP: f64 = std::f64::consts::PI / 16.0;

/// A convex counter-clockwise polygon containing `piece ⊕ disk(r)` (the Minkowski sum), tight
/// along the offset edges and circumscribing the round corners in steps of at most `arc_step`
/// radians. `piece` is a convex CCW polygon, a segment (2 points: the result is a stadium) or a
/// point (1 point: a circumscribing polygon of the disk). A negative `r` is taken as 0; a
/// non-positive or non-finite `arc_step` as [`FREESPACE_ARC_STEP`].
pub fn grow_convex(piece: &[Point], r: f64, arc_step: f64) -> Vec<Point> {
    let n = piece.len();
    let r = r.max(0.0);
    let arc_step = if arc_step.is_finite() && arc_step > 0.0 {
        arc_step
    } else {
        FREESPACE_ARC_STEP
    };
    if n == 0 {
        return vec![];
    }
    if n == 1 {
        let k = (2.0 * std::f64::consts::PI / arc_step).ceil() as usize;
        return Polygon::circumscribing_disk(piece[0], r, k).points;
    }
    // Outward unit normal of edge i (piece[i] -> piece[i+1]).
    let normals: Vec<Point> = (0..n)
        .map(|i| {
            let e = piece[(i + 1) % n].sub(piece[i]);
            let len = e.dot(e).sqrt();
            if len > 0.0 {
                [e[1] / len, -e[0] / len]
            } else {
                [0.0, 0.0]
            }
        })
        .collect();
    let mut out: Vec<Point> = Vec::with_capacity(n * 12);
    let mut push = |p: Point| {
        if out.last().is_none_or(|q| q.dist(p) > 1e-12) {
            out.push(p);
        }
    };
    for i in 0..n {
        let v = piece[i];
        let (np, nn) = (normals[(i + n - 1) % n], normals[i]);
        let turn = if n == 2 {
            std::f64::consts::PI
        } else {
            np.cross(nn).atan2(np.dot(nn)).max(0.0)
        };
        push([v[0] + r * np[0], v[1] + r * np[1]]);
        if turn > 1e-12 {
            let k = (turn / arc_step).ceil().max(1.0);
            let step = turn / k;
            let big = r / (0.5 * step).cos();
            let a0 = np[1].atan2(np[0]);
            for j in 0..k as usize {
                let (s, c) = (a0 + (j as f64 + 0.5) * step).sin_cos();
                push([v[0] + big * c, v[1] + big * s]);
            }
            push([v[0] + r * nn[0], v[1] + r * nn[1]]);
        }
    }
    if out.len() >= 2 && out[0].dist(out[out.len() - 1]) <= 1e-12 {
        out.pop();
    }
    out
}

/// `conv(piece)` grown by `r` with the corner arcs inscribed (vertices on the arc, at most
/// `arc_step` radians apart), so the result is convex and within `r` of `piece`. Repeated
/// vertices of `piece` are ignored.
pub fn grow_convex_inscribed(piece: &[Point], r: f64, arc_step: f64) -> Vec<Point> {
    let arc_step = if arc_step.is_finite() && arc_step > 0.0 {
        arc_step
    } else {
        std::f64::consts::FRAC_PI_4
    };
    let mut poly = piece.to_vec();
    poly.dedup_by(|a, b| a.dist(*b) == 0.0);
    while poly.len() >= 2 && poly[0].dist(poly[poly.len() - 1]) == 0.0 {
        poly.pop();
    }
    let n = poly.len();
    let normals: Vec<Point> = (0..n)
        .map(|i| {
            let d = poly[(i + 1) % n].sub(poly[i]).unit();
            [d[1], -d[0]]
        })
        .collect();
    let mut out: Vec<Point> = Vec::with_capacity(4 * n);
    for i in 0..n {
        let v = poly[i];
        let (np, nn) = (normals[(i + n - 1) % n], normals[i]);
        let theta = np.cross(nn).atan2(np.dot(nn)).max(0.0);
        let k = (theta / arc_step).ceil().max(1.0) as usize;
        let a0 = np[1].atan2(np[0]);
        for j in 0..=k {
            let (s, c) = (a0 + theta * j as f64 / k as f64).sin_cos();
            out.push([v[0] + r * c, v[1] + r * s]);
        }
    }
    dedup_ring(out, 1e-12 * r)
}

/// Drops consecutive vertices within `eps` of each other (cyclically).
pub fn dedup_ring(mut ring: Vec<Point>, eps: f64) -> Vec<Point> {
    ring.dedup_by(|a, b| a.dist(*b) <= eps);
    while ring.len() >= 2 && ring[0].dist(ring[ring.len() - 1]) <= eps {
        ring.pop();
    }
    ring
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::polygon::disk_inside_polygon;
    use crate::predicates::{point_segment_distance, signed_area};

    fn check_offset(piece: &[Point], r: f64, step: f64) {
        let g = Polygon {
            points: grow_convex(piece, r, step),
        };
        assert!(g.is_convex() && signed_area(&g.points) > 0.0);
        let p = Polygon {
            points: piece.to_vec(),
        };
        let max_ratio = 1.0 / (0.5 * step).cos() + 1e-9;
        for (i, a) in g.points.iter().enumerate() {
            // every vertex (and every boundary point) at distance >= r, at most r / cos(step/2)
            let b = g.points[(i + 1) % g.points.len()];
            for k in 0..=20 {
                let x = a.lerp(b, k as f64 / 20.0);
                let d = if piece.len() >= 3 {
                    p.distance_to_point(x)
                } else if piece.len() == 2 {
                    point_segment_distance(x, piece[0], piece[1])
                } else {
                    x.dist(piece[0])
                };
                assert!(d >= r - 1e-12, "{d} < {r}");
                assert!(d <= r * max_ratio, "{d}");
            }
        }
    }

    #[test]
    fn offset_is_conservative_and_tight() {
        let tri = vec![[0.0, 0.0], [2.0, 0.0], [0.5, 1.0]];
        for step in [FREESPACE_ARC_STEP, std::f64::consts::PI / 6.0, 1.0] {
            for r in [0.05, 0.3, 2.0] {
                check_offset(&tri, r, step);
                check_offset(&[[0.0, 0.0], [1.0, 0.0]], r, step);
                check_offset(&[[2.0, 2.0]], r, step);
                check_offset(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]], r, step);
            }
        }
        // stadium around a segment
        let st = Polygon {
            points: grow_convex(&[[0.0, 0.0], [1.0, 0.0]], 0.5, FREESPACE_ARC_STEP),
        };
        for k in 0..100 {
            let x = [-1.0 + 3.0 * k as f64 / 100.0, 0.0];
            assert_eq!(
                st.contains_point(x),
                point_segment_distance(x, [0.0, 0.0], [1.0, 0.0]) <= 0.5,
                "{x:?}"
            );
        }
        assert!(disk_inside_polygon([1.0, 0.0], 0.5, &st));
        assert!(grow_convex(&[], 1.0, 0.1).is_empty());
    }

    #[test]
    fn inscribed_offset_stays_within_r() {
        let tri = vec![[0.0, 0.0], [2.0, 0.0], [0.5, 1.0]];
        let g = grow_convex_inscribed(&tri, 0.3, std::f64::consts::FRAC_PI_4);
        let p = Polygon { points: tri };
        for v in &g {
            let d = p.distance_to_point(*v);
            assert!((d - 0.3).abs() < 1e-9, "{d}");
        }
    }
}
