//! A simulated planar range sensor (a 2D LIDAR).
//!
//! The sensor sits at `origin` and casts `rays` rays at world-frame angles `2πk/rays`
//! (`k = 0..rays`). Each ray reports the distance to the first shape it meets, at most
//! `range`; the index of that shape is reported in [`Scan::hits`]. Shapes are solid disks and
//! solid simple polygons (CCW, possibly non-convex). An origin inside (or on) a shape reads 0 on
//! every ray, labelled with that shape.
//!
//! Algorithm, per call: each shape is validated (non-finite data, polygons with fewer than three
//! vertices and negative radii are ignored) and bounded by a disk (a polygon's bounding-box
//! centre and its farthest vertex); shapes whose bounding disk lies beyond `range` are skipped.
//! For the others, each ray first tests the bounding disk (a miss, or an entry farther than the
//! best hit so far, skips the shape), then the shape itself: the quadratic of a disk, or every
//! edge of a polygon (ray-segment intersection by cross products). Ties keep the shape listed
//! first. Ray directions advance by a rotation, re-synchronised with `sin_cos` every 32 rays.
//!
//! [`RangeSensor::scan`] adds Gaussian noise (Box–Muller over `random::<f64>()`, standard
//! deviation `noise_sd`) to every reading that hits something, clamped to `[0, range]`; a ray
//! that hits nothing reads exactly `range` (as a real LIDAR reports "no return").
//! [`RangeSensor::scan_exact`] is the noise-free version.

use c3c_geometry::predicates::point_in_ring;
use c3c_geometry::{Point, Vec2};
use rand::RngExt;
use std::f64::consts::TAU;

/// An obstacle the sensor can see.
#[derive(Clone, Debug)]
pub enum Shape {
    /// A solid simple polygon, CCW (CW works too), possibly non-convex.
    Polygon(Vec<Point>),
    /// A solid disk: centre and radius.
    Disk(Point, f64),
}

/// The sensor's parameters.
#[derive(Clone, Debug)]
pub struct RangeSensor {
    /// Number of rays, evenly spread over the full circle from angle 0.
    pub rays: usize,
    /// Maximum range (m); a ray that hits nothing reads `range`.
    pub range: f64,
    /// Standard deviation of the Gaussian range noise (m).
    pub noise_sd: f64,
}

impl Default for RangeSensor {
    fn default() -> Self {
        RangeSensor {
            rays: 360,
            range: 3.0,
            noise_sd: 0.01,
        }
    }
}

/// One scan: a reading per ray and the shape (index into the `shapes` slice) it hit first.
#[derive(Clone, Debug, Default)]
pub struct Scan {
    pub ranges: Vec<f64>,
    pub hits: Vec<Option<usize>>,
}

/// First intersection of the ray `origin + t dir` (`t >= 0`) with the solid disk of centre `c`
/// and radius `r`: the parameter `t` (the distance when `dir` is a unit vector), `Some(0.0)` when
/// `origin` is inside or on the disk, `None` when the ray misses it or the input is not valid
/// (non-finite values, negative radius, zero direction).
pub fn ray_disk(origin: Point, dir: Point, c: Point, r: f64) -> Option<f64> {
    if !(origin.is_finite() && dir.is_finite() && c.is_finite() && r.is_finite() && r >= 0.0) {
        return None;
    }
    let w = c.sub(origin);
    let c0 = w.dot(w) - r * r;
    if c0 <= 0.0 {
        return Some(0.0);
    }
    let a = dir.dot(dir);
    let b = dir.dot(w);
    if a.is_nan() || a <= 0.0 || b <= 0.0 {
        return None;
    }
    let disc = b * b - a * c0;
    if disc < 0.0 {
        return None;
    }
    // The smaller root of a t² - 2 b t + c0 = 0, in its cancellation-free form.
    let t = c0 / (b + disc.sqrt());
    t.is_finite().then_some(t)
}

/// Nearest intersection parameter of the ray with the polygon's edges (origin outside).
fn ray_edges(origin: Point, dir: Point, poly: &[Point]) -> Option<f64> {
    let m = poly.len();
    let mut best: Option<f64> = None;
    for i in 0..m {
        let (a, b) = (poly[i], poly[(i + 1) % m]);
        let e = b.sub(a);
        let den = dir.cross(e);
        if den == 0.0 {
            continue; // parallel: a collinear edge is met at its neighbours' endpoints
        }
        let ao = a.sub(origin);
        let t = ao.cross(e) / den;
        let s = ao.cross(dir) / den;
        if t >= 0.0 && (0.0..=1.0).contains(&s) && best.is_none_or(|bt| t < bt) {
            best = Some(t);
        }
    }
    best
}

/// First intersection of the ray `origin + t dir` (`t >= 0`) with the solid simple polygon
/// `poly` (either orientation, possibly non-convex): the parameter `t` (the distance when `dir`
/// is a unit vector), `Some(0.0)` when `origin` is inside or on the polygon, `None` when the
/// ray misses it or the input is not valid (fewer than three vertices, non-finite values,
/// zero direction).
pub fn ray_polygon(origin: Point, dir: Point, poly: &[Point]) -> Option<f64> {
    if poly.len() < 3
        || !(origin.is_finite() && dir.is_finite())
        || !poly.iter().all(|&v| v.is_finite())
    {
        return None;
    }
    if point_in_ring(origin, poly) {
        return Some(0.0);
    }
    if dir.dot(dir) <= 0.0 {
        return None;
    }
    ray_edges(origin, dir, poly)
}

/// A shape's bounding disk, or `None` if the shape is not valid.
fn bounding_disk(shape: &Shape) -> Option<(Point, f64)> {
    match shape {
        Shape::Disk(c, r) => ((*c).is_finite() && r.is_finite() && *r >= 0.0).then_some((*c, *r)),
        Shape::Polygon(poly) => {
            if poly.len() < 3 || !poly.iter().all(|&v| v.is_finite()) {
                return None;
            }
            let (mut lo, mut hi) = (poly[0], poly[0]);
            for v in poly {
                lo = [lo[0].min(v[0]), lo[1].min(v[1])];
                hi = [hi[0].max(v[0]), hi[1].max(v[1])];
            }
            let c = [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])];
            let r2 = poly
                .iter()
                .map(|&v| v.sub(c).dot(v.sub(c)))
                .fold(0.0, f64::max);
            // A hair larger, so that rounding never lets a vertex poke out.
            Some((c, r2.sqrt() * (1.0 + 1e-12) + 1e-12))
        }
    }
}

/// A standard normal deviate (Box–Muller; one of the pair is kept for the next call).
fn gaussian(rng: &mut impl rand::Rng, spare: &mut Option<f64>) -> f64 {
    if let Some(z) = spare.take() {
        return z;
    }
    let u1 = 1.0 - rng.random::<f64>(); // (0, 1]: ln is finite
    let u2 = rng.random::<f64>();
    let rho = (-2.0 * u1.ln()).sqrt();
    let (s, c) = (TAU * u2).sin_cos();
    *spare = Some(rho * s);
    rho * c
}

impl RangeSensor {
    /// Rays at world-frame angles `2πk/rays` from `origin`; per ray, the nearest hit among
    /// `shapes` plus Gaussian noise of standard deviation `noise_sd`, clamped to `[0, range]`.
    /// A ray that hits nothing reads exactly `range` with `hits = None`. The noise is drawn in
    /// ray order from `rng` (two rays per Box–Muller pair), so a seeded generator gives a
    /// deterministic scan. Invalid shapes are ignored; nothing panics.
    pub fn scan(&self, origin: Point, shapes: &[Shape], rng: &mut impl rand::Rng, out: &mut Scan) {
        self.scan_exact(origin, shapes, out);
        let sd = self.noise_sd;
        if !(sd > 0.0 && sd.is_finite()) {
            return;
        }
        let range = self.max_range();
        let mut spare = None;
        for (r, hit) in out.ranges.iter_mut().zip(&out.hits) {
            if hit.is_some() {
                let noisy = *r + sd * gaussian(rng, &mut spare);
                *r = noisy.max(0.0).min(range);
            }
        }
    }

    /// The noise-free scan (for tests and for the controller's own model casts).
    pub fn scan_exact(&self, origin: Point, shapes: &[Shape], out: &mut Scan) {
        let n = self.rays;
        let range = self.max_range();
        out.ranges.clear();
        out.ranges.resize(n, range);
        out.hits.clear();
        out.hits.resize(n, None);
        if n == 0 || !origin.is_finite() {
            return;
        }
        let step = TAU / n as f64;
        let (sd, cd) = step.sin_cos();
        for (index, shape) in shapes.iter().enumerate() {
            let Some((bc, br)) = bounding_disk(shape) else {
                continue;
            };
            let w = bc.sub(origin);
            let d = w.dot(w).sqrt();
            if d - br > range {
                continue;
            }
            // Origin inside: every ray reads 0.
            let inside = match shape {
                Shape::Disk(c, r) => (*c).sub(origin).dot((*c).sub(origin)) <= r * r,
                Shape::Polygon(poly) => point_in_ring(origin, poly),
            };
            let mut u = [1.0, 0.0];
            for k in 0..n {
                if k % 32 == 0 {
                    let (s, c) = (step * k as f64).sin_cos();
                    u = [c, s];
                }
                let dir = u;
                u = [u[0] * cd - u[1] * sd, u[0] * sd + u[1] * cd];
                let best = out.ranges[k];
                let t = if inside {
                    Some(0.0)
                } else {
                    // Bounding-disk reject, then the shape.
                    match ray_disk(origin, dir, bc, br) {
                        Some(tb) if tb < best => match shape {
                            Shape::Disk(c, r) => ray_disk(origin, dir, *c, *r),
                            Shape::Polygon(poly) => ray_edges(origin, dir, poly),
                        },
                        _ => None,
                    }
                };
                if let Some(t) = t {
                    if t < best || (t == 0.0 && out.hits[k].is_none()) {
                        out.ranges[k] = t.max(0.0);
                        out.hits[k] = Some(index);
                    }
                }
            }
        }
    }

    /// `range` if positive, else 0 (NaN included).
    fn max_range(&self) -> f64 {
        if self.range > 0.0 {
            self.range
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::rngs::ChaCha8Rng;
    use rand::SeedableRng;

    fn near(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-9
    }

    /// A square room of inner half-width 1 around the origin: four wall rectangles 0.1 thick.
    fn room() -> Vec<Shape> {
        vec![
            Shape::Polygon(vec![[1.0, -1.1], [1.1, -1.1], [1.1, 1.1], [1.0, 1.1]]),
            Shape::Polygon(vec![[-1.1, 1.0], [1.1, 1.0], [1.1, 1.1], [-1.1, 1.1]]),
            Shape::Polygon(vec![[-1.1, -1.1], [-1.0, -1.1], [-1.0, 1.1], [-1.1, 1.1]]),
            Shape::Polygon(vec![[-1.1, -1.1], [1.1, -1.1], [1.1, -1.0], [-1.1, -1.0]]),
        ]
    }

    #[test]
    fn ray_helpers_by_hand() {
        // Disk straight ahead, behind, tangent, missed, containing the origin.
        assert!(near(
            ray_disk([0.0, 0.0], [1.0, 0.0], [2.0, 0.0], 0.5).unwrap(),
            1.5
        ));
        assert!(near(
            ray_disk([0.0, 0.0], [2.0, 0.0], [2.0, 0.0], 0.5).unwrap(),
            0.75
        ));
        assert_eq!(ray_disk([0.0, 0.0], [-1.0, 0.0], [2.0, 0.0], 0.5), None);
        assert!(near(
            ray_disk([0.0, 0.0], [1.0, 0.0], [2.0, 0.5], 0.5).unwrap(),
            2.0
        ));
        assert_eq!(ray_disk([0.0, 0.0], [1.0, 0.0], [2.0, 0.6], 0.5), None);
        assert_eq!(ray_disk([0.0, 0.0], [1.0, 0.0], [0.1, 0.0], 0.5), Some(0.0));
        assert_eq!(ray_disk([0.0, 0.0], [1.0, 0.0], [2.0, 0.0], f64::NAN), None);
        assert_eq!(ray_disk([0.0, 0.0], [0.0, 0.0], [2.0, 0.0], 0.5), None);
        // Polygons: a square ahead, at 45°, a U shape (non-convex) whose notch the ray enters.
        let sq = [[2.0, -1.0], [3.0, -1.0], [3.0, 1.0], [2.0, 1.0]];
        assert!(near(ray_polygon([0.0, 0.0], [1.0, 0.0], &sq).unwrap(), 2.0));
        let d = [4.0 / 17f64.sqrt(), 1.0 / 17f64.sqrt()]; // meets x = 2 at y = 0.5
        assert!(near(
            ray_polygon([0.0, 0.0], d, &sq).unwrap(),
            17f64.sqrt() / 2.0
        ));
        assert_eq!(ray_polygon([0.0, 0.0], [0.0, 1.0], &sq), None);
        let u = [
            [2.0, -1.0],
            [4.0, -1.0],
            [4.0, 1.0],
            [3.5, 1.0],
            [3.5, -0.5],
            [2.5, -0.5],
            [2.5, 1.0],
            [2.0, 1.0],
        ];
        assert!(near(ray_polygon([3.0, 2.0], [0.0, -1.0], &u).unwrap(), 2.5));
        assert!(near(ray_polygon([0.0, 0.0], [1.0, 0.0], &u).unwrap(), 2.0));
        assert_eq!(
            ray_polygon([3.0, 0.5], [1.0, 0.0], &u).map(|t| near(t, 0.5)),
            Some(true)
        );
        // Inside, on the boundary, clockwise, invalid.
        assert_eq!(ray_polygon([2.5, 0.0], [1.0, 0.0], &sq), Some(0.0));
        assert_eq!(ray_polygon([2.0, 0.0], [-1.0, 0.0], &sq), Some(0.0));
        let mut cw = sq.to_vec();
        cw.reverse();
        assert!(near(ray_polygon([0.0, 0.0], [1.0, 0.0], &cw).unwrap(), 2.0));
        assert_eq!(ray_polygon([0.0, 0.0], [1.0, 0.0], &[]), None);
        assert_eq!(ray_polygon([0.0, 0.0], [1.0, 0.0], &sq[..2]), None);
        assert_eq!(
            ray_polygon(
                [0.0, 0.0],
                [1.0, 0.0],
                &[[2.0, f64::NAN], [3.0, 0.0], [3.0, 1.0]]
            ),
            None
        );
    }

    #[test]
    fn exact_scans_by_hand() {
        let sensor = RangeSensor::default();
        let mut scan = Scan::default();
        // Disk straight ahead (ray 0) and nothing elsewhere.
        sensor.scan_exact([0.0, 0.0], &[Shape::Disk([2.0, 0.0], 0.5)], &mut scan);
        assert_eq!(scan.ranges.len(), 360);
        assert!(near(scan.ranges[0], 1.5));
        assert_eq!(scan.hits[0], Some(0));
        assert_eq!(scan.ranges[90], 3.0);
        assert_eq!(scan.hits[90], None);
        assert_eq!(scan.hits.iter().filter(|h| h.is_some()).count(), 29); // |angle| < asin(0.25)
                                                                          // A square room around the origin: 1 / cos of the angle to the nearest wall normal.
        let walls = room();
        sensor.scan_exact([0.0, 0.0], &walls, &mut scan);
        for k in 0..360 {
            let a = (k as f64).to_radians();
            let want = 1.0 / a.cos().abs().max(a.sin().abs());
            assert!(
                (scan.ranges[k] - want).abs() < 1e-9,
                "ray {k}: {}",
                scan.ranges[k]
            );
        }
        assert_eq!(scan.hits[0], Some(0));
        assert_eq!(scan.hits[90], Some(1));
        assert_eq!(scan.hits[180], Some(2));
        assert_eq!(scan.hits[270], Some(3));
        assert!(scan.hits[30..=40].iter().all(|&h| h == Some(0)));
        assert!(scan.hits[50..=60].iter().all(|&h| h == Some(1)));
        // Origin inside a shape: 0 everywhere, labelled with it.
        let shapes = vec![
            Shape::Disk([0.5, 0.0], 0.2),
            Shape::Polygon(vec![[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]]),
        ];
        sensor.scan_exact([0.0, 0.0], &shapes, &mut scan);
        assert!(scan.ranges.iter().all(|&r| r == 0.0));
        assert!(scan.hits.iter().all(|&h| h == Some(1)));
        // Beyond range: skipped; the same scan buffer is reused.
        sensor.scan_exact([0.0, 0.0], &[Shape::Disk([5.0, 0.0], 1.0)], &mut scan);
        assert!(scan.ranges.iter().all(|&r| r == 3.0));
        assert!(scan.hits.iter().all(|h| h.is_none()));
    }

    #[test]
    fn hits_label_the_nearest_shape() {
        let sensor = RangeSensor {
            rays: 4,
            ..RangeSensor::default()
        };
        let mut scan = Scan::default();
        let shapes = vec![
            Shape::Disk([2.5, 0.0], 0.3), // behind 1 on ray 0
            Shape::Polygon(vec![[1.0, -0.5], [1.5, -0.5], [1.5, 0.5], [1.0, 0.5]]), // nearest on ray 0
            Shape::Disk([0.0, 2.0], 0.5),                                           // ray 1
            Shape::Polygon(vec![]),                                                 // invalid
            Shape::Disk([f64::NAN, 0.0], 1.0),                                      // invalid
            Shape::Disk([0.0, -2.0], -1.0),                                         // invalid
            Shape::Polygon(vec![[-2.0, -0.1], [f64::INFINITY, 0.0], [-2.0, 0.1]]),  // invalid
        ];
        sensor.scan_exact([0.0, 0.0], &shapes, &mut scan);
        assert_eq!(scan.hits, vec![Some(1), Some(2), None, None]);
        assert!(near(scan.ranges[0], 1.0) && near(scan.ranges[1], 1.5));
        assert_eq!(&scan.ranges[2..], &[3.0, 3.0]);
        // Equal distances keep the shape listed first.
        let twins = vec![Shape::Disk([2.0, 0.0], 0.5), Shape::Disk([2.0, 0.0], 0.5)];
        sensor.scan_exact([0.0, 0.0], &twins, &mut scan);
        assert_eq!(scan.hits[0], Some(0));
        // Degenerate sensors and origins do not panic.
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for s in [
            RangeSensor {
                rays: 0,
                ..RangeSensor::default()
            },
            RangeSensor {
                range: f64::NAN,
                ..RangeSensor::default()
            },
            RangeSensor {
                range: -1.0,
                noise_sd: f64::NAN,
                ..RangeSensor::default()
            },
        ] {
            s.scan([0.0, 0.0], &shapes, &mut rng, &mut scan);
            assert_eq!(scan.ranges.len(), s.rays);
            assert!(scan.ranges.iter().all(|r| r.is_finite() && *r >= 0.0));
        }
        sensor.scan([f64::NAN, 0.0], &shapes, &mut rng, &mut scan);
        assert!(scan.hits.iter().all(|h| h.is_none()));
    }

    #[test]
    fn noise_is_unbiased_with_the_stated_sd() {
        let sensor = RangeSensor::default();
        let walls = room();
        let mut exact = Scan::default();
        let mut noisy = Scan::default();
        let mut rng = ChaCha8Rng::seed_from_u64(42);
        sensor.scan_exact([0.1, -0.2], &walls, &mut exact);
        let (mut sum, mut sum2, mut count) = (0.0, 0.0, 0usize);
        for _ in 0..100 {
            sensor.scan([0.1, -0.2], &walls, &mut rng, &mut noisy);
            assert_eq!(noisy.hits, exact.hits);
            for (a, b) in noisy.ranges.iter().zip(&exact.ranges) {
                let e = a - b;
                sum += e;
                sum2 += e * e;
                count += 1;
            }
        }
        let mean = sum / count as f64;
        let sd = (sum2 / count as f64 - mean * mean).sqrt();
        // 36,000 samples: the mean's standard error is 5e-5.
        assert!(mean.abs() < 3e-4, "mean {mean}");
        assert!((sd - 0.01).abs() < 0.002, "sd {sd}");
        // Readings stay in [0, range], and no-hit rays read exactly range.
        let loud = RangeSensor {
            noise_sd: 2.0,
            ..RangeSensor::default()
        };
        let shapes = [Shape::Disk([1.0, 0.0], 0.5)];
        loud.scan([0.0, 0.0], &shapes, &mut rng, &mut noisy);
        assert!(noisy.ranges.iter().all(|&r| (0.0..=3.0).contains(&r)));
        assert!(noisy
            .ranges
            .iter()
            .zip(&noisy.hits)
            .all(|(&r, h)| h.is_some() || r == 3.0));
    }

    #[test]
    fn seeded_scans_are_deterministic() {
        let sensor = RangeSensor::default();
        let walls = room();
        let scan_with = |seed: u64| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let mut s = Scan::default();
            let mut all = Vec::new();
            for _ in 0..3 {
                sensor.scan([0.3, 0.2], &walls, &mut rng, &mut s);
                all.extend_from_slice(&s.ranges);
            }
            all
        };
        assert_eq!(scan_with(9), scan_with(9));
        assert_ne!(scan_with(9), scan_with(10));
    }

    #[test]
    fn exact_scans_agree_with_brute_force() {
        use rand::RngExt;
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let sensor = RangeSensor {
            rays: 720,
            range: 4.0,
            noise_sd: 0.0,
        };
        let mut scan = Scan::default();
        for _ in 0..20 {
            let mut shapes = Vec::new();
            for _ in 0..6 {
                let c = [
                    8.0 * rng.random::<f64>() - 4.0,
                    8.0 * rng.random::<f64>() - 4.0,
                ];
                if rng.random::<f64>() < 0.5 {
                    shapes.push(Shape::Disk(c, 0.2 + 0.5 * rng.random::<f64>()));
                } else {
                    // A random star-shaped (often non-convex) polygon.
                    let m = rng.random_range(3..9);
                    let poly = (0..m)
                        .map(|j| {
                            let a = TAU * (j as f64 + 0.5 * rng.random::<f64>()) / m as f64;
                            let r = 0.2 + 0.6 * rng.random::<f64>();
                            [c[0] + r * a.cos(), c[1] + r * a.sin()]
                        })
                        .collect();
                    shapes.push(Shape::Polygon(poly));
                }
            }
            let origin = [rng.random::<f64>() - 0.5, rng.random::<f64>() - 0.5];
            sensor.scan_exact(origin, &shapes, &mut scan);
            for k in 0..sensor.rays {
                let a = TAU * k as f64 / sensor.rays as f64;
                let dir = [a.cos(), a.sin()];
                let mut want = (sensor.range, None);
                for (i, s) in shapes.iter().enumerate() {
                    let t = match s {
                        Shape::Disk(c, r) => ray_disk(origin, dir, *c, *r),
                        Shape::Polygon(p) => ray_polygon(origin, dir, p),
                    };
                    if let Some(t) = t {
                        if t < want.0 {
                            want = (t, Some(i));
                        }
                    }
                }
                assert!((scan.ranges[k] - want.0).abs() < 1e-9, "ray {k}");
                if (scan.ranges[k] - want.0).abs() < 1e-12 {
                    assert_eq!(scan.hits[k], want.1, "ray {k}");
                }
            }
        }
    }
}
