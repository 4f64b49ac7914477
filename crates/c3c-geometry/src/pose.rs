//! Planar rigid poses (SE(2)): a translation `(x, y)` and a heading `theta` in radians.

use std::f64::consts::PI;

/// A planar rigid transform: rotate by `theta` (radians, counter-clockwise), then translate by
/// `(x, y)`.
///
/// Angles are kept normalised to `(-pi, pi]` by [`Pose::new`], [`Pose::compose`] and
/// [`Pose::inverse`]; a pose built with a struct literal is used as given.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Pose {
    /// Translation along x.
    pub x: f64,
    /// Translation along y.
    pub y: f64,
    /// Heading in radians, counter-clockwise from the x axis.
    pub theta: f64,
}

impl Pose {
    /// A pose at `(x, y)` with heading `theta` (normalised to `(-pi, pi]`).
    pub fn new(x: f64, y: f64, theta: f64) -> Pose {
        Pose {
            x,
            y,
            theta: normalize_angle(theta),
        }
    }

    /// The identity transform.
    pub fn identity() -> Pose {
        Pose {
            x: 0.0,
            y: 0.0,
            theta: 0.0,
        }
    }

    /// `self ∘ other`: the pose `other`, given in `self`'s frame, expressed in the outer frame.
    pub fn compose(&self, other: &Pose) -> Pose {
        let [x, y] = self.apply([other.x, other.y]);
        Pose::new(x, y, self.theta + other.theta)
    }

    /// The inverse transform: `p.compose(&p.inverse())` is the identity (up to rounding).
    pub fn inverse(&self) -> Pose {
        let (s, c) = self.theta.sin_cos();
        Pose::new(
            -(c * self.x + s * self.y),
            -(-s * self.x + c * self.y),
            -self.theta,
        )
    }

    /// `self⁻¹ ∘ other`: `other` expressed in `self`'s frame.
    pub fn relative(&self, other: &Pose) -> Pose {
        self.inverse().compose(other)
    }

    /// Maps a point from this pose's local frame to the outer frame (rotate, then translate).
    pub fn apply(&self, p: [f64; 2]) -> [f64; 2] {
        let (s, c) = self.theta.sin_cos();
        [self.x + c * p[0] - s * p[1], self.y + s * p[0] + c * p[1]]
    }

    /// The translation part `[x, y]`.
    pub fn xy(&self) -> [f64; 2] {
        [self.x, self.y]
    }

    /// Euclidean distance between the translations of two poses (headings ignored).
    pub fn distance_xy(&self, other: &Pose) -> f64 {
        (self.x - other.x).hypot(self.y - other.y)
    }
}

impl Default for Pose {
    fn default() -> Self {
        Pose::identity()
    }
}

/// Normalises an angle to `(-pi, pi]`. Non-finite input is returned unchanged.
pub fn normalize_angle(a: f64) -> f64 {
    if !a.is_finite() {
        return a;
    }
    if a > -PI && a <= PI {
        return a;
    }
    let r = a.rem_euclid(2.0 * PI); // in [0, 2pi], 2pi only through rounding
    if r > PI {
        r - 2.0 * PI
    } else {
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: &Pose, b: &Pose) -> bool {
        (a.x - b.x).abs() < 1e-12
            && (a.y - b.y).abs() < 1e-12
            && normalize_angle(a.theta - b.theta).abs() < 1e-12
    }

    #[test]
    fn normalize_range() {
        assert_eq!(normalize_angle(0.0), 0.0);
        assert_eq!(normalize_angle(PI), PI);
        assert!((normalize_angle(-PI) - PI).abs() < 1e-15);
        assert!((normalize_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((normalize_angle(2.5 * PI) - 0.5 * PI).abs() < 1e-12);
        assert!((normalize_angle(-2.5 * PI) + 0.5 * PI).abs() < 1e-12);
        assert!((normalize_angle(100.0) - (100.0 - 32.0 * PI)).abs() < 1e-9);
        assert!(normalize_angle(f64::NAN).is_nan());
        for k in -50..50 {
            let a = normalize_angle(k as f64 * 0.37);
            assert!(a > -PI && a <= PI, "{a}");
        }
    }

    #[test]
    fn compose_inverse_round_trips() {
        let poses = [
            Pose::new(1.0, 2.0, 0.3),
            Pose::new(-3.5, 0.25, -2.9),
            Pose::new(0.0, 0.0, PI),
            Pose::new(10.0, -7.0, 1.0e-3),
        ];
        for p in &poses {
            assert!(close(&p.compose(&p.inverse()), &Pose::identity()));
            assert!(close(&p.inverse().compose(p), &Pose::identity()));
            assert!(close(&p.inverse().inverse(), p));
            for q in &poses {
                // relative: p ∘ (p⁻¹ ∘ q) == q
                assert!(close(&p.compose(&p.relative(q)), q));
                // (p ∘ q)⁻¹ == q⁻¹ ∘ p⁻¹
                assert!(close(
                    &p.compose(q).inverse(),
                    &q.inverse().compose(&p.inverse())
                ));
            }
        }
    }

    #[test]
    fn apply_and_compose_agree() {
        let p = Pose::new(1.0, 2.0, 0.5 * PI);
        let q = Pose::new(3.0, 0.0, 0.0);
        let a = p.apply([1.0, 0.0]);
        assert!((a[0] - 1.0).abs() < 1e-12 && (a[1] - 3.0).abs() < 1e-12);
        let pq = p.compose(&q);
        assert!((pq.x - 1.0).abs() < 1e-12 && (pq.y - 5.0).abs() < 1e-12);
        let pt = [0.7, -1.3];
        let lhs = pq.apply(pt);
        let rhs = p.apply(q.apply(pt));
        assert!((lhs[0] - rhs[0]).abs() < 1e-12 && (lhs[1] - rhs[1]).abs() < 1e-12);
        assert_eq!(p.xy(), [1.0, 2.0]);
        assert!((p.distance_xy(&Pose::new(4.0, 6.0, 1.0)) - 5.0).abs() < 1e-12);
    }
}
