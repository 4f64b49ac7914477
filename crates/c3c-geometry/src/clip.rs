//! The half-plane clip of a convex ring (Sutherland–Hodgman against one line), used by the
//! freespace, the diffeomorphism and the control law (allocation-free through
//! [`clip_convex_into`]).

use super::vector::{Point, Vec2};

/// Clips a convex ring to `{p : side(p) >= 0}`, for an affine `side`, into `dst` (cleared
/// first). The output starts at the first kept vertex of `src` (or the first crossing).
pub fn clip_convex_into(src: &[Point], side: impl Fn(Point) -> f64, dst: &mut Vec<Point>) {
    dst.clear();
    for i in 0..src.len() {
        let p = src[i];
        let q = src[(i + 1) % src.len()];
        let (sp, sq) = (side(p), side(q));
        if sp >= 0.0 {
            dst.push(p);
        }
        if (sp >= 0.0) != (sq >= 0.0) {
            let t = sp / (sp - sq);
            dst.push([p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]);
        }
    }
}

/// Clips a convex ring to `{p : side(p) >= 0}`, for an affine `side`.
pub fn clip_convex_by(poly: &[Point], side: impl Fn(Point) -> f64) -> Vec<Point> {
    let mut out = Vec::with_capacity(poly.len() + 1);
    clip_convex_into(poly, side, &mut out);
    out
}

/// Clips a convex CCW ring to the half-plane left of the directed line `a -> b`, shifted
/// inwards (to the left) by `shift`. A degenerate line (`a == b`) keeps the ring.
pub fn clip_half_plane(poly: &[Point], a: Point, b: Point, shift: f64) -> Vec<Point> {
    let d = b.sub(a);
    let len = d.dot(d).sqrt();
    if poly.is_empty() || len == 0.0 {
        return poly.to_vec();
    }
    clip_convex_by(poly, |p| d.cross(p.sub(a)) / len - shift)
}

/// A convex CCW ring shrunk by `r`: the intersection of its edge half-planes moved in by `r`.
/// Empty when nothing (or less than a triangle) is left.
pub fn shrink_convex(poly: &[Point], r: f64) -> Vec<Point> {
    let mut out = poly.to_vec();
    let n = poly.len();
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        out = clip_half_plane(&out, a, b, r);
        if out.len() < 3 {
            return vec![];
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::predicates::signed_area;

    #[test]
    fn clip_keeps_the_left_side() {
        let sq = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]];
        // keep x <= 1
        let half = clip_half_plane(&sq, [1.0, 0.0], [1.0, 2.0], 0.0);
        assert!((signed_area(&half) - 2.0).abs() < 1e-12);
        assert!(half.iter().all(|p| p[0] <= 1.0 + 1e-12));
        // shifted in by 0.5: x <= 0.5
        let quarter = clip_half_plane(&sq, [1.0, 0.0], [1.0, 2.0], 0.5);
        assert!((signed_area(&quarter) - 1.0).abs() < 1e-12);
        // everything, nothing
        assert_eq!(clip_convex_by(&sq, |_| 1.0), sq.to_vec());
        assert!(clip_convex_by(&sq, |_| -1.0).is_empty());
        // a diagonal cut through two vertices keeps a triangle
        let tri = clip_convex_by(&sq, |p| p[0] - p[1]);
        assert!((signed_area(&tri) - 2.0).abs() < 1e-12);
        assert!(clip_half_plane(&sq, [1.0, 1.0], [1.0, 1.0], 0.0) == sq.to_vec());
    }

    #[test]
    fn shrink_is_the_inner_offset() {
        let sq = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]];
        let s = shrink_convex(&sq, 0.5);
        assert!((signed_area(&s) - 1.0).abs() < 1e-12);
        assert!(shrink_convex(&sq, 1.5).is_empty());
    }
}
