//! Half-planes `{x : n·x >= o}` with a unit normal: the sides of a convex workspace, the cuts
//! of the decompositions, the diffeomorphism's separating lines.

use super::vector::{Point, Vec2};

/// `n·x - o >= 0` inside; `n` is a unit vector.
#[derive(Clone, Copy, Debug)]
pub struct HalfPlane {
    pub n: Point,
    pub o: f64,
}

impl HalfPlane {
    #[inline]
    pub fn value(&self, x: Point) -> f64 {
        self.n[0] * x[0] + self.n[1] * x[1] - self.o
    }

    /// The half-plane left of the directed line `a -> b`.
    pub fn left_of(a: Point, b: Point) -> Option<HalfPlane> {
        let d = b.sub(a);
        let len = d.norm();
        if len.is_nan() || len <= 0.0 || len.is_infinite() {
            return None;
        }
        let n = [-d[1] / len, d[0] / len];
        Some(HalfPlane { n, o: n.dot(a) })
    }
}
