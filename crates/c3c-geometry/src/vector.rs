//! The one vector type of c3c: a point or displacement in the plane, `[x, y]`.
//!
//! `Point` is a plain array, so it serialises as `[x, y]` in every JSON format and costs
//! nothing to copy. The operations are methods of the [`Vec2`] trait (import it with
//! `use crate::Vec2;`). nalgebra's `Vector2` is used only where matrices are (the
//! Jacobians of the reactive layer); convert with [`Vec2::to_na`] and [`from_na`].

/// A point in the plane, `[x, y]`.
pub type Point = [f64; 2];

/// Vector operations on [`Point`].
pub trait Vec2: Copy {
    /// `self + o`.
    fn add(self, o: Self) -> Self;
    /// `self - o`.
    fn sub(self, o: Self) -> Self;
    /// `s * self`.
    fn scale(self, s: f64) -> Self;
    /// Dot product.
    fn dot(self, o: Self) -> f64;
    /// The z component of the cross product (positive when `o` is counter-clockwise of `self`).
    fn cross(self, o: Self) -> f64;
    /// Squared Euclidean length.
    fn norm2(self) -> f64;
    /// Euclidean length (`hypot`, like [`Vec2::dist`]).
    fn norm(self) -> f64;
    /// Euclidean distance to `o`.
    fn dist(self, o: Self) -> f64;
    /// `self` scaled to length 1; the zero vector stays zero.
    fn unit(self) -> Self;
    /// `self` turned a quarter counter-clockwise.
    fn perp(self) -> Self;
    /// `self + t (o - self)`.
    fn lerp(self, o: Self, t: f64) -> Self;
    /// Both coordinates are finite.
    fn is_finite(self) -> bool;
    /// As a nalgebra vector.
    fn to_na(self) -> nalgebra::Vector2<f64>;
}

impl Vec2 for Point {
    #[inline]
    fn add(self, o: Point) -> Point {
        [self[0] + o[0], self[1] + o[1]]
    }
    #[inline]
    fn sub(self, o: Point) -> Point {
        [self[0] - o[0], self[1] - o[1]]
    }
    #[inline]
    fn scale(self, s: f64) -> Point {
        [self[0] * s, self[1] * s]
    }
    #[inline]
    fn dot(self, o: Point) -> f64 {
        self[0] * o[0] + self[1] * o[1]
    }
    #[inline]
    fn cross(self, o: Point) -> f64 {
        self[0] * o[1] - self[1] * o[0]
    }
    #[inline]
    fn norm2(self) -> f64 {
        self.dot(self)
    }
    #[inline]
    fn norm(self) -> f64 {
        self[0].hypot(self[1])
    }
    #[inline]
    fn dist(self, o: Point) -> f64 {
        (self[0] - o[0]).hypot(self[1] - o[1])
    }
    #[inline]
    fn unit(self) -> Point {
        let n = self.norm();
        if n > 0.0 {
            [self[0] / n, self[1] / n]
        } else {
            [0.0, 0.0]
        }
    }
    #[inline]
    fn perp(self) -> Point {
        [-self[1], self[0]]
    }
    #[inline]
    fn lerp(self, o: Point, t: f64) -> Point {
        [
            self[0] + t * (o[0] - self[0]),
            self[1] + t * (o[1] - self[1]),
        ]
    }
    #[inline]
    fn is_finite(self) -> bool {
        self[0].is_finite() && self[1].is_finite()
    }
    #[inline]
    fn to_na(self) -> nalgebra::Vector2<f64> {
        nalgebra::Vector2::new(self[0], self[1])
    }
}

/// A nalgebra vector as a [`Point`].
#[inline]
pub fn from_na(v: nalgebra::Vector2<f64>) -> Point {
    [v[0], v[1]]
}

/// Axis-aligned bounding box `(min, max)`, skipping NaN coordinates; `([0, 0], [0, 0])` for no
/// points (and an inverted, infinite box if every coordinate is NaN).
pub fn bounding_box(points: &[Point]) -> (Point, Point) {
    if points.is_empty() {
        return ([0.0, 0.0], [0.0, 0.0]);
    }
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for p in points {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (lo, hi)
}
