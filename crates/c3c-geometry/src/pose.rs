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

    /// This pose turned rigidly by `angle` (radians, counter-clockwise) about the point
    /// `about`: its position rotated about `about`, its heading increased by `angle`.
    pub fn turned_about(&self, about: [f64; 2], angle: f64) -> Pose {
        let (s, c) = angle.sin_cos();
        let (dx, dy) = (self.x - about[0], self.y - about[1]);
        Pose::new(
            about[0] + c * dx - s * dy,
            about[1] + s * dx + c * dy,
            self.theta + angle,
        )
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

/// 2 pi in three parts (Cody and Waite): the first two have 30 significant bits, so `k * part`
/// is exact for `|k| < 2^23`, and the sum of the three is 2 pi to about 110 bits.
const TAU_PARTS: [f64; 3] = [
    6.283185310661793,
    -3.4822062768002926e-09,
    -1.401373759235972e-18,
];

/// Angles up to this magnitude (radians) are reduced to within a few units in the last place
/// of the result by [`normalize_angle`]: `2 pi * 2^23`, about 5.3e7.
pub const MAX_EXACT_ANGLE: f64 = 52_707_178.0;

/// Normalises an angle to `(-pi, pi]`. Non-finite input is returned unchanged.
///
/// Reduction subtracts `k` full turns with 2 pi to about 110 bits (exact products, so no
/// rounded 2 pi multiplied by a large `k`) for `|a| <=` [`MAX_EXACT_ANGLE`]; beyond that it
/// falls back to `rem_euclid` with the rounded 2 pi, which is only approximate (inputs are
/// validated to a smaller range: `docs/language.md`, "Limits").
pub fn normalize_angle(a: f64) -> f64 {
    if !a.is_finite() {
        return a;
    }
    if a > -PI && a <= PI {
        return a;
    }
    if a.abs() <= SMALL_ANGLE || a.abs() > MAX_EXACT_ANGLE {
        // A few turns: the rounded 2 pi errs by less than 1e-14 (and this keeps the boundary
        // -pi mapping to pi). Beyond the exact range: approximate.
        let r = a.rem_euclid(2.0 * PI); // in [0, 2pi], 2pi only through rounding
        return if r > PI { r - 2.0 * PI } else { r };
    }
    let k = (a / (2.0 * PI)).round();
    let r = ((a - k * TAU_PARTS[0]) - k * TAU_PARTS[1]) - k * TAU_PARTS[2];
    // `r` is within a rounding of [-pi, pi].
    if r > PI {
        r - 2.0 * PI
    } else if r <= -PI {
        r + 2.0 * PI
    } else {
        r
    }
}

/// Angles up to this magnitude (32 turns) are reduced with the rounded 2 pi.
const SMALL_ANGLE: f64 = 64.0 * PI;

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
        // Exact multiples of the three-part 2 pi: many turns plus a known remainder.
        let turn: f64 = TAU_PARTS.iter().sum();
        assert!((turn - 2.0 * PI).abs() < 1e-15);
        for k in [1.0, 1e3, 1e5, 8e6] {
            let a = k * TAU_PARTS[0] + 0.25;
            // a - k * 2pi = 0.25 - k * (TAU_PARTS[1] + TAU_PARTS[2]), computed exactly enough.
            let want = 0.25 - k * TAU_PARTS[1] - k * TAU_PARTS[2];
            assert!((normalize_angle(a) - want).abs() < 1e-14, "{k}");
        }
        // Reference remainders from a 60-digit computation.
        for (a, want) in [
            (1e6, -0.357_564_167_085_735),
            (1e7, 2.707_543_636_322_236),
            (12_345_678.0, -2.013_629_797_158_435),
        ] {
            assert!((normalize_angle(a) - want).abs() < 1e-13, "{a}");
            assert!((normalize_angle(-a) + want).abs() < 1e-13, "-{a}");
        }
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
