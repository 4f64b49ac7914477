//! R-functions: the smooth R-conjunction of half-planes and the exponent of the switch.

use super::*;

/// The exponent `p` of the R-functions, with an integer fast path.
#[derive(Clone, Copy, Debug)]
pub(super) struct Exponent {
    pub(super) p: f64,
    pub(super) inv_p: f64,
    pub(super) int_m1: Option<i32>,
}

impl Exponent {
    pub(super) fn new(p: f64) -> Exponent {
        let int_m1 = (p.fract() == 0.0 && p <= 64.0).then(|| p as i32 - 1);
        Exponent {
            p,
            inv_p: 1.0 / p,
            int_m1,
        }
    }

    #[inline]
    pub(super) fn pow_m1(&self, x: f64) -> f64 {
        match self.int_m1 {
            Some(k) => x.powi(k),
            None => x.powf(self.p - 1.0),
        }
    }
}

#[derive(Clone, Copy, Debug)]
pub(super) struct Prm {
    pub(super) eps: f64,
    pub(super) mu1: f64,
    pub(super) mu2: f64,
    pub(super) ex: Exponent,
    pub(super) inside_tol: f64,
    pub(super) tiny: f64,
}

/// R-conjunction `a ∧ b = a + b - (|a|^p + |b|^p)^(1/p)` with its gradient (from those of `a`
/// and `b`), computed scaled by `max(|a|, |b|)` so that it never overflows.
#[inline]
pub(super) fn rconj(a: f64, ga: Point, b: f64, gb: Point, ex: &Exponent) -> (f64, Point) {
    let m = a.abs().max(b.abs());
    if m.is_nan() || m <= 0.0 {
        return (0.0, [0.0, 0.0]);
    }
    let (an, bn) = (a / m, b / m);
    let (qa, qb) = (ex.pow_m1(an.abs()), ex.pow_m1(bn.abs()));
    let s = qa * an.abs() + qb * bn.abs();
    let root = s.powf(ex.inv_p);
    let value = a + b - m * root;
    let k = root / s;
    let wa = 1.0 - an.signum() * qa * k;
    let wb = 1.0 - bn.signum() * qb * k;
    (value, [wa * ga[0] + wb * gb[0], wa * ga[1] + wb * gb[1]])
}

/// The R-conjunction of all half-planes at `x` (positive exactly inside their intersection)
/// and its gradient.
#[inline]
pub(super) fn rfun(planes: &[HalfPlane], x: Point, ex: &Exponent) -> (f64, Point) {
    let Some((first, rest)) = planes.split_first() else {
        return (f64::INFINITY, [0.0, 0.0]);
    };
    let mut acc = (first.value(x), first.n);
    for h in rest {
        acc = rconj(h.value(x), h.n, acc.0, acc.1, ex);
    }
    acc
}
