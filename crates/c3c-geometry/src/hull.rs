//! The convex hull (Andrew's monotone chain) and the removal of straight vertices.

use super::polygon::MAX_COORD;
use super::vector::{Point, Vec2};

/// Convex hull (counter-clockwise, no collinear vertices) of the given points that are finite
/// and within [`MAX_COORD`]; the others are ignored. It has 0, 1 or 2 points when the input has
/// that few distinct points or is collinear. The first vertex is the lowest-leftmost point.
pub fn convex_hull(points: &[Point]) -> Vec<Point> {
    let mut pts: Vec<Point> = points
        .iter()
        .copied()
        .filter(|p| p.is_finite() && p[0].abs() <= MAX_COORD && p[1].abs() <= MAX_COORD)
        .collect();
    pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let mut hull: Vec<Point> = Vec::with_capacity(2 * pts.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &Point>> = if pass == 0 {
            Box::new(pts.iter())
        } else {
            Box::new(pts.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2 {
                let (a, b) = (hull[hull.len() - 2], hull[hull.len() - 1]);
                if b.sub(a).cross(p.sub(a)) <= 0.0 {
                    hull.pop();
                } else {
                    break;
                }
            }
            hull.push(p);
        }
        hull.pop(); // the last point starts the other chain
    }
    hull
}

/// Drops vertices where the ring goes straight on (within a relative 1e-12); the ring itself
/// if fewer than 3 vertices would remain.
pub fn drop_collinear(points: &[Point]) -> Vec<Point> {
    let n = points.len();
    let out: Vec<Point> = (0..n)
        .filter(|&i| {
            let (p, v, q) = (points[(i + n - 1) % n], points[i], points[(i + 1) % n]);
            let (e1, e2) = (v.sub(p), q.sub(v));
            let scale = e1.dot(e1).sqrt() * e2.dot(e2).sqrt();
            e1.cross(e2).abs() > 1e-12 * scale || e1.dot(e2) < 0.0
        })
        .map(|i| points[i])
        .collect();
    if out.len() >= 3 {
        out
    } else {
        points.to_vec()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    #[test]
    fn hull() {
        let h = convex_hull(&[
            [0.0, 0.0],
            [1.0, 0.0],
            [0.5, 0.5],
            [1.0, 1.0],
            [0.0, 1.0],
            [0.5, 0.0],
            [f64::NAN, 3.0],
        ]);
        assert_eq!(h, vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]);
        assert_eq!(convex_hull(&[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]).len(), 2);
        assert_eq!(convex_hull(&[[1.0, 1.0], [1.0, 1.0]]).len(), 1);
        assert!(convex_hull(&[]).is_empty());
    }

    #[test]
    fn hull_contains_every_point_and_turns_left() {
        let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(3);
        for _ in 0..50 {
            let pts: Vec<Point> = (0..40)
                .map(|_| [rng.random::<f64>(), rng.random::<f64>()])
                .collect();
            let h = convex_hull(&pts);
            let n = h.len();
            for i in 0..n {
                let (a, b, c) = (h[i], h[(i + 1) % n], h[(i + 2) % n]);
                assert!(b.sub(a).cross(c.sub(b)) > 0.0);
                for p in &pts {
                    assert!(b.sub(a).cross(p.sub(a)) >= -1e-15);
                }
            }
        }
    }
}
