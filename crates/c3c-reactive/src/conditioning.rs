//! How well conditioned a diffeomorphism is: the spectral norm `|Dh|` and the condition number
//! `σmax / σmin` of its Jacobian, sampled on a square grid over the freespace
//! ([`Diffeo::is_free`]). `c3c bench conditioning` reports these per scenario.

use super::diffeo::Diffeo;
use c3c_geometry::vector::bounding_box;
use c3c_geometry::Point;
use nalgebra::Matrix2;

/// Singular values `(σmax, σmin)` of a 2 × 2 matrix, in closed form.
pub fn singular_values(j: &Matrix2<f64>) -> (f64, f64) {
    let (a, b, c, d) = (j[(0, 0)], j[(0, 1)], j[(1, 0)], j[(1, 1)]);
    // σ² are the eigenvalues of JᵀJ: s1 ± s2 with s1 = |J|²_F / 2, s2² = s1² - det².
    let s1 = 0.5 * (a * a + b * b + c * c + d * d);
    let det = a * d - b * c;
    let s2 = (s1 * s1 - det * det).max(0.0).sqrt();
    let hi = (s1 + s2).sqrt();
    // σmin = |det| / σmax avoids the cancellation of s1 - s2.
    let lo = if hi > 0.0 { det.abs() / hi } else { 0.0 };
    (hi, lo)
}

/// Summary of `|Dh|` and `cond(Dh)` over the free points of a grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Conditioning {
    /// Free grid points sampled.
    pub samples: usize,
    /// Grid spacing, in metres.
    pub step: f64,
    /// Free points where `det Dh <= 0` or `Dh` is not finite (0 for a diffeomorphism).
    pub singular: usize,
    /// Percentiles (50, 95, 99) and maximum of `|Dh|` (the largest singular value).
    pub norm: [f64; 4],
    /// Percentiles (50, 95, 99) and maximum of `σmax / σmin`.
    pub cond: [f64; 4],
    /// Where the largest condition number was found.
    pub worst_at: Point,
}

fn percentiles(v: &mut [f64]) -> [f64; 4] {
    if v.is_empty() {
        return [f64::NAN; 4];
    }
    v.sort_by(|a, b| a.total_cmp(b));
    let q = |f: f64| v[((v.len() - 1) as f64 * f).round() as usize];
    [q(0.5), q(0.95), q(0.99), v[v.len() - 1]]
}

/// One free grid point: where, `|Dh|` and `cond(Dh)` (both infinite where `Dh` is singular
/// or not finite).
pub type Sample = (Point, f64, f64);

/// `|Dh|` and `cond(Dh)` at the free points of the grid of spacing `step` (offset by half a
/// step from the workspace's bounding box). A non-positive or non-finite `step` samples nothing.
pub fn samples(d: &Diffeo, step: f64) -> Vec<Sample> {
    let (lo, hi) = bounding_box(&d.model().boundary);
    let mut out = vec![];
    if !(step.is_finite() && step > 0.0) {
        return out;
    }
    let nx = ((hi[0] - lo[0]) / step).floor() as usize;
    let ny = ((hi[1] - lo[1]) / step).floor() as usize;
    for iy in 0..ny {
        for ix in 0..nx {
            let x = [
                lo[0] + (ix as f64 + 0.5) * step,
                lo[1] + (iy as f64 + 0.5) * step,
            ];
            if !d.is_free(x) {
                continue;
            }
            let (_, j) = d.map_jacobian(x);
            let (s_hi, s_lo) = singular_values(&j);
            if s_hi.is_finite() && j.determinant() > 0.0 && s_lo > 0.0 {
                out.push((x, s_hi, s_hi / s_lo));
            } else {
                out.push((x, f64::INFINITY, f64::INFINITY));
            }
        }
    }
    out
}

impl Conditioning {
    /// The summary of `samples` taken with grid spacing `step`.
    pub fn of(samples: &[Sample], step: f64) -> Conditioning {
        let ok: Vec<&Sample> = samples.iter().filter(|s| s.2.is_finite()).collect();
        let mut norms: Vec<f64> = ok.iter().map(|s| s.1).collect();
        let mut conds: Vec<f64> = ok.iter().map(|s| s.2).collect();
        let worst_at = ok
            .iter()
            .max_by(|a, b| a.2.total_cmp(&b.2))
            .map_or([f64::NAN; 2], |s| s.0);
        Conditioning {
            samples: samples.len(),
            step,
            singular: samples.len() - ok.len(),
            norm: percentiles(&mut norms),
            cond: percentiles(&mut conds),
            worst_at,
        }
    }
}

/// [`samples`] of `d`, summarised.
pub fn conditioning(d: &Diffeo, step: f64) -> Conditioning {
    Conditioning::of(&samples(d, step), step)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diffeo::DiffeoParams;

    #[test]
    fn singular_values_of_known_matrices() {
        let (a, b) = singular_values(&Matrix2::new(3.0, 0.0, 0.0, -2.0));
        assert!((a - 3.0).abs() < 1e-12 && (b - 2.0).abs() < 1e-12);
        // a shear: σ = (1 ± √5) / 2 in magnitude
        let (a, b) = singular_values(&Matrix2::new(1.0, 1.0, 0.0, 1.0));
        let g = (1.0 + 5f64.sqrt()) / 2.0;
        assert!((a - g).abs() < 1e-12 && (b - 1.0 / g).abs() < 1e-12);
    }

    #[test]
    fn no_obstacle_is_the_identity() {
        let w = vec![[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [0.0, 3.0]];
        let d = Diffeo::new(&w, &[], &DiffeoParams::default()).unwrap();
        let c = conditioning(&d, 0.5);
        assert_eq!(c.samples, 48);
        assert_eq!(c.singular, 0);
        assert!(c
            .norm
            .iter()
            .chain(&c.cond)
            .all(|v| (v - 1.0).abs() < 1e-12));
    }
}
