//! The sensor-based navigation law of Arslan and Koditschek in the model world.
//!
//! The model world is a convex polygon (the boundary, CCW) with disjoint disk obstacles; the
//! robot is a point (the caller has already added the robot radius to the obstacles and
//! eroded the boundary). The law only sees range readings: `n` rays at world-frame angles
//! `2πk/n`, each at most `range` (`range` when nothing is hit).
//!
//! One control step:
//!
//! 1. **Local freespace** `LF(x)` ([`local_freespace`]), following the reference notes, with two
//!    additions that the discrete sensor needs (marked *).
//!    * Every local minimum `k` of the readings (`r_k <= r_{k-1}`, `r_k <= r_{k+1}`,
//!      `r_k < range`; a plateau gives one per ray, so no obstacle is missed by a strict
//!      comparison) is the closest point of an obstacle or wall. It contributes the separating
//!      half-plane `{q : (q - x)·u <= r / 2}`, halfway to the closest point, which excludes that
//!      obstacle and its whole shadow. (*) Direction `u` and distance `r` are refined below the
//!      ray spacing by the vertex of the parabola through the three readings
//!      ([`refine_minimum`]): with raw ray directions the half-plane's normal is piecewise
//!      constant along an obstacle, and the closed loop gets small spurious attractors on
//!      obstacles, where the continuous law has its saddles (measured: 0.3% of random runs and
//!      12% of starts on a saddle's stable line got stuck; none with the refinement).
//!    * (*) *Occlusion.* An obstacle whose closest point is hidden behind a nearer one has no
//!      local minimum, and the construction of the notes then lets `LF` reach into it (found
//!      by the sampled tests in dense worlds). So every sector between two adjacent rays is
//!      checked: what may be sensed in it (near the chord of a smooth surface, or beyond the
//!      nearer reading at a jump, unless the near side is a surface reached smoothly from a
//!      minimum) must lie beyond one of the half-planes, else the sector gets its own
//!      half-plane `{q : q·u_mid <= m cos(Δ/2) / 2}` with `m` its nearer reading. In worlds
//!      without occlusion nothing is added.
//!    * The half-planes (bounded by a square) form a convex polygon `C`; the *star* polygon of
//!      the halved readings (vertices `x + (r_k / 2) u_k`, star-shaped around `x`) is clipped by
//!      the half-planes that support an edge of `C` (Sutherland–Hodgman; the result stays
//!      star-shaped and angularly ordered), and `LF` is the convex hull of what is left
//!      (Graham's scan in that angular order, O(n)).
//!
//!    `LF` is convex, contains `x` in its interior (when every reading is positive), lies in
//!    the ball of radius `range / 2` and in every half-plane, hence is disjoint from every
//!    obstacle the rays resolve (checked by sampling: the unit tests cover thousands of random
//!    dense worlds with 60 to 720 rays and clearances down to 1e-9; a throwaway stress run of
//!    a million such configurations found no violation).
//! 2. **Local goals.** Linear: the projection of the goal onto `LF ∩ {x + t e : t >= 0}`
//!    ([`project_onto_ray_in`]); angular: the projection of the goal onto `LF`
//!    ([`project_onto_convex`], the goal itself when inside).
//! 3. **Virtual inputs** ([`unicycle_command`]): `v̂ = k_v (g_lin - x)·e >= 0`,
//!    `ŵ = k_w atan2((g_ang - x)·e⊥, (g_ang - x)·e)`; for a fully actuated point,
//!    [`holonomic_command`] returns `k_v (Π_LF(goal) - x)`.
//!
//! [`model_ranges`] ray casts the model world itself (boundary from inside, disks), visiting
//! only the rays inside each disk's and each boundary edge's angular window, so a cast costs
//! about one ray-primitive test per ray. A control step allocates nothing: buffers live in a
//! reusable [`Scratch`].
//!
//! Reference: O. Arslan and D. E. Koditschek, "Sensor-based reactive navigation in unknown
//! convex sphere worlds", IJRR 2019 (WAFR 2016); the construction is described in
//! `docs/reactive.md`.

use c3c_geometry::clip::clip_convex_into;
use c3c_geometry::{Point, Vec2};
use std::f64::consts::TAU;

/// Parameters of the law and of the range sensor it reads.
#[derive(Clone, Debug)]
pub struct LawParams {
    /// Linear gain: `v̂ = k_v (g_lin - x)·e`.
    pub k_v: f64,
    /// Angular gain: `ŵ = k_w · angle to g_ang`.
    pub k_w: f64,
    /// Sensing range (m); a reading equal to `range` means no hit.
    pub range: f64,
    /// Number of rays of [`model_ranges`] (the law itself uses `ranges.len()`).
    pub rays: usize,
}

impl Default for LawParams {
    fn default() -> Self {
        LawParams {
            k_v: 1.0,
            k_w: 1.0,
            range: 3.0,
            rays: 360,
        }
    }
}

/// Reusable buffers, so that a control step allocates nothing once they have grown.
#[derive(Clone, Debug, Default)]
pub struct Scratch {
    /// Unit ray directions for `dirs.len()` rays.
    dirs: Vec<Point>,
    /// Half-planes `p·u <= h` (local frame, origin at `x`) at the local minima.
    cuts: Vec<(Point, f64)>,
    /// The convex polygon of the cuts, and its double buffer.
    conv: Vec<Point>,
    conv_tmp: Vec<Point>,
    /// The star polygon of the halved readings, and its double buffer.
    star: Vec<Point>,
    star_tmp: Vec<Point>,
    /// The ray of each local-minimum cut, and the minimum whose surface each ray sees.
    min_rays: Vec<usize>,
    label: Vec<u32>,
    /// The last local freespace computed by a command (world frame).
    lf: Vec<Point>,
}

impl Scratch {
    /// Empty buffers; they grow on first use.
    pub fn new() -> Scratch {
        Scratch::default()
    }

    /// The local freespace computed by the last [`unicycle_command`] or [`holonomic_command`]
    /// (world frame, CCW), e.g. for plots.
    pub fn freespace(&self) -> &[Point] {
        &self.lf
    }

    fn ensure_dirs(&mut self, n: usize) {
        if self.dirs.len() != n {
            self.dirs.clear();
            self.dirs.extend((0..n).map(|k| ray_direction(k, n)));
        }
    }
}

/// Unit direction of ray `k` of `n`: angle `2πk/n` in the world frame.
pub fn ray_direction(k: usize, n: usize) -> Point {
    let (s, c) = (TAU * k as f64 / n as f64).sin_cos();
    [c, s]
}

/// Twice the signed area of a polygon (positive when CCW).
fn signed_area2(poly: &[Point]) -> f64 {
    let m = poly.len();
    (0..m)
        .map(|i| poly[i].cross(poly[(i + 1) % m]))
        .sum::<f64>()
}

/// Calls `f(k, u_k)` for the rays `k` (taken mod `n`) whose angle lies in `[lo, hi]`, plus one
/// ray of slack on each side, with `u_k` advanced by rotation (exact `sin_cos` at the start).
fn for_rays_in_window(n: usize, lo: f64, hi: f64, mut f: impl FnMut(usize, Point)) {
    let step = TAU / n as f64;
    let k0 = (lo / step).floor() - 1.0;
    let k1 = (hi / step).ceil() + 1.0;
    if !(k0.is_finite() && k1.is_finite()) || k1 < k0 {
        return;
    }
    // Never visit a ray twice.
    let count = ((k1 - k0) as usize + 1).min(n);
    let k0 = k0 as i64;
    let (sd, cd) = step.sin_cos();
    let (s, c) = (step * k0 as f64).sin_cos();
    let mut u = [c, s];
    for i in 0..count {
        let k = (k0 + i as i64).rem_euclid(n as i64) as usize;
        f(k, u);
        u = [u[0] * cd - u[1] * sd, u[0] * sd + u[1] * cd];
    }
}

/// Ray casts from `x` against the convex `boundary` (from inside) and the `disks`
/// (`(centre, radius)`), writing `p.rays` readings (each at most `p.range`) into `out`.
///
/// Each boundary edge and each disk visits only the rays in its angular window (disks farther
/// than `range + radius` are skipped), so the cost is about `p.rays + 2·edges + window sizes`
/// ray tests. A point on or outside the boundary, or inside a disk, reads 0 on every ray (it is
/// in collision). Boundaries with fewer than three vertices, non-finite vertices or disks are
/// ignored.
pub fn model_ranges(
    x: Point,
    boundary: &[Point],
    disks: &[(Point, f64)],
    p: &LawParams,
    out: &mut Vec<f64>,
) {
    let n = p.rays;
    let range = if p.range > 0.0 { p.range } else { 0.0 }; // NaN → 0
    out.clear();
    out.resize(n, range);
    if n == 0 {
        return;
    }
    if !x.is_finite() {
        out.iter_mut().for_each(|r| *r = 0.0);
        return;
    }
    let m = boundary.len();
    if m >= 3 && boundary.iter().all(|&v| v.is_finite()) {
        let orient = if signed_area2(boundary) >= 0.0 {
            1.0
        } else {
            -1.0
        };
        // x strictly inside every edge's half-plane?
        let inside = (0..m).all(|i| {
            let (a, b) = (boundary[i], boundary[(i + 1) % m]);
            a == b || orient * b.sub(a).cross(x.sub(a)) > 0.0
        });
        if !inside {
            out.iter_mut().for_each(|r| *r = 0.0);
            return;
        }
        for i in 0..m {
            let (a, b) = (boundary[i], boundary[(i + 1) % m]);
            let e = b.sub(a).scale(orient);
            let len = e.dot(e).sqrt();
            if len == 0.0 {
                continue;
            }
            let nrm = [e[1] / len, -e[0] / len]; // outward unit normal
            let s = a.sub(x).dot(nrm); // > 0: distance from x to the edge's line
            let (mut lo, mut hi) = {
                let (pa, pb) = (a.sub(x), b.sub(x));
                (pa[1].atan2(pa[0]), pb[1].atan2(pb[0]))
            };
            if orient < 0.0 {
                std::mem::swap(&mut lo, &mut hi);
            }
            if hi < lo {
                hi += TAU;
            }
            for_rays_in_window(n, lo, hi, |k, u| {
                let den = u.dot(nrm);
                if den > 0.0 {
                    let t = s / den;
                    if t < out[k] {
                        out[k] = t;
                    }
                }
            });
        }
    }
    for &(c, rho) in disks {
        if !(c.is_finite() && rho.is_finite() && rho >= 0.0) {
            continue;
        }
        let w = c.sub(x);
        let d2 = w.dot(w);
        let d = d2.sqrt();
        if d - rho > range {
            continue;
        }
        if d <= rho {
            out.iter_mut().for_each(|r| *r = 0.0);
            return;
        }
        let c0 = d2 - rho * rho; // > 0
        let phi = w[1].atan2(w[0]);
        let alpha = (rho / d).asin();
        for_rays_in_window(n, phi - alpha, phi + alpha, |k, u| {
            let b = u.dot(w);
            if b <= 0.0 {
                return;
            }
            let disc = b * b - c0;
            if disc < 0.0 {
                return;
            }
            let t = c0 / (b + disc.sqrt());
            if t < out[k] {
                out[k] = t;
            }
        });
    }
}

/// Clips polygon `src` by the half-plane `p·u <= h` into `dst`.
fn clip_halfplane(src: &[Point], u: Point, h: f64, dst: &mut Vec<Point>) {
    clip_convex_into(src, |p| h - p.dot(u), dst);
}

/// Convex hull (CCW) of a polygon that is star-shaped around the origin, the origin in its
/// interior, vertices in angular order: Graham's scan from the vertex farthest from the origin
/// (a hull vertex). Collinear points and points within `eps` of the previous one are dropped.
fn hull_of_star(pts: &[Point], eps: f64, out: &mut Vec<Point>) {
    out.clear();
    let m = pts.len();
    if m == 0 {
        return;
    }
    let mut start = 0;
    let mut best = -1.0;
    for (i, &p) in pts.iter().enumerate() {
        let d = p.dot(p);
        if d > best {
            best = d;
            start = i;
        }
    }
    let eps2 = eps * eps;
    let close = |a: Point, b: Point| a.sub(b).dot(a.sub(b)) <= eps2;
    for i in 0..m {
        let p = pts[(start + i) % m];
        if out.last().is_some_and(|&t| close(t, p)) {
            continue;
        }
        while out.len() >= 2 {
            let l = out.len();
            if out[l - 1].sub(out[l - 2]).cross(p.sub(out[l - 1])) <= 0.0 {
                out.pop();
            } else {
                break;
            }
        }
        out.push(p);
    }
    // Close the chain: the last and the second vertex must also make left turns.
    loop {
        let l = out.len();
        if l < 3 {
            break;
        }
        if close(out[l - 1], out[0])
            || out[l - 1].sub(out[l - 2]).cross(out[0].sub(out[l - 1])) <= 0.0
        {
            out.pop();
        } else if out[0].sub(out[l - 1]).cross(out[1].sub(out[0])) <= 0.0 {
            out.remove(1);
        } else {
            break;
        }
    }
}

/// No label (see [`local_freespace_with`]).
const NONE: u32 = u32::MAX;

/// Margin of [`sector_covered`]: a point counts as beyond a cut `q·u <= h` when
/// `q·u >= EXPLAINED · h`. A cut's own obstacle lies beyond `2h`, so its sensed points pass.
const EXPLAINED: f64 = 1.5;

/// Largest sideways step, relative to the shorter chord, between successive chords of sensed
/// points that still counts as one smooth surface (see [`smooth_turn`]); the strict value
/// applies when the readings differ by more than a factor of 2.
const SMOOTH_TURN: f64 = 0.17;
const SMOOTH_TURN_STRICT: f64 = 0.01;

/// Whether the sensed points `p0`, `p1`, `p2` (of three adjacent rays) lie on one smooth
/// surface: the chords go on in the same direction, and the end of each is within `τ` times
/// the shorter chord of the other's line (`|a × b| <= τ · min(|a|, |b|)²`), with
/// `τ = SMOOTH_TURN`, or `SMOOTH_TURN_STRICT` when the readings differ by more than a factor
/// of 2. A flat wall passes at any incidence; a disk of radius `ρ` passes while the chords are
/// shorter than about `0.17 ρ` (near its silhouette, where the readings grow fast, only while
/// it looks flat); a short chord followed by a long one almost in line (a jump from a surface
/// seen at grazing incidence to an object behind it) does not, unless it is in line to 1%.
fn smooth_turn(p0: Point, p1: Point, p2: Point) -> bool {
    let (a, b) = (p1.sub(p0), p2.sub(p1));
    let r2 = [p0.dot(p0), p1.dot(p1), p2.dot(p2)];
    let (lo, hi) = (r2[0].min(r2[1]).min(r2[2]), r2[0].max(r2[1]).max(r2[2]));
    let tau = if hi > 4.0 * lo {
        SMOOTH_TURN_STRICT
    } else {
        SMOOTH_TURN
    };
    a.dot(b) > 0.0 && a.cross(b).abs() <= tau * a.dot(a).min(b.dot(b))
}

/// Whether the test points `pa`, `pb` of a sector lie beyond one of `cuts` (the same one for
/// both, with the margin [`EXPLAINED`]); `last` is where the search starts, and is updated, as
/// adjacent sectors are usually covered by the same cut.
fn sector_covered(cuts: &[(Point, f64)], last: &mut usize, pa: Point, pb: Point) -> bool {
    let count = cuts.len();
    for i in 0..count {
        let j = (*last + i) % count;
        let (u, h) = cuts[j];
        let t = EXPLAINED * h;
        if pa.dot(u) >= t && pb.dot(u) >= t {
            *last = j;
            return true;
        }
    }
    false
}

/// Sub-ray estimate of the closest point at a local minimum `r0` of the readings (ray direction
/// `u0`, neighbours `rp` before and `rn` after, ray spacing `step`): the vertex of the parabola
/// through the three readings gives the direction `u` and the distance `h <= r0`.
///
/// With the raw ray direction, the half-plane's normal would only take `n` values, constant
/// while the robot moves over a sector of an obstacle; the projected-goal flow then has small
/// spurious attractors on the obstacle (where the saddle of the continuous law is), which
/// the refinement removes. The parabola is not used across a jump (a neighbour on another
/// object or reading nothing: more than 10% farther) or when it is not convex; the shift is at
/// most half a ray spacing.
fn refine_minimum(u0: Point, step: f64, rp: f64, r0: f64, rn: f64) -> (Point, f64) {
    let den = rp - 2.0 * r0 + rn;
    if den.is_nan() || den <= 0.0 || rp.max(rn) > 1.1 * r0 {
        return (u0, r0);
    }
    let t = (0.5 * (rp - rn) / den).clamp(-0.5, 0.5);
    let h = (r0 + 0.5 * (rn - rp) * t + 0.5 * den * t * t).min(r0);
    let (sn, cs) = (t * step).sin_cos();
    ([u0[0] * cs - u0[1] * sn, u0[0] * sn + u0[1] * cs], h)
}

/// The local freespace `LF(x)` of the readings `ranges` (ray `k` at angle `2πk/n`,
/// `n = ranges.len()`), written into `out` as a convex CCW polygon in the world frame.
///
/// See the module documentation for the construction. Readings above `p.range` count as
/// `p.range`; a NaN reading counts as 0. When some reading is 0 (or below 1e-12), or there are
/// fewer than three rays, `LF` degenerates to the single point `x`.
///
/// This convenience function allocates its buffers; a control loop should call
/// [`local_freespace_with`] with a reused [`Scratch`].
pub fn local_freespace(x: Point, ranges: &[f64], p: &LawParams, out: &mut Vec<Point>) {
    let mut scratch = Scratch::new();
    local_freespace_with(x, ranges, p, &mut scratch, out);
}

/// [`local_freespace`] with reusable buffers: allocates nothing once `scratch` and `out` have
/// grown.
pub fn local_freespace_with(
    x: Point,
    ranges: &[f64],
    p: &LawParams,
    s: &mut Scratch,
    out: &mut Vec<Point>,
) {
    out.clear();
    let n = ranges.len();
    if n < 3 || !x.is_finite() {
        out.push(x);
        return;
    }
    let range = if p.range > 0.0 {
        p.range
    } else {
        f64::INFINITY
    };
    let read = |k: usize| {
        let r = ranges[k];
        if r.is_nan() {
            0.0
        } else {
            r.min(range)
        }
    };
    let mut rmin = f64::INFINITY;
    let mut rmax: f64 = 0.0;
    for k in 0..n {
        let r = read(k);
        rmin = rmin.min(r);
        rmax = rmax.max(r);
    }
    if rmin <= 1e-12 || !rmax.is_finite() {
        out.push(x);
        return;
    }
    s.ensure_dirs(n);
    // Half-planes at the local minima (plateaus give one per ray), refined below the ray
    // spacing.
    let hit = if range.is_finite() {
        range * (1.0 - 1e-12)
    } else {
        f64::INFINITY
    };
    let step = TAU / n as f64;
    s.cuts.clear();
    s.min_rays.clear();
    for k in 0..n {
        let r = read(k);
        let (rp, rn) = (read((k + n - 1) % n), read((k + 1) % n));
        if r < hit && r <= rp && r <= rn {
            let (u, h) = refine_minimum(s.dirs[k], step, rp, r, rn);
            s.cuts.push((u, 0.5 * h));
            s.min_rays.push(k);
        }
    }
    let minima = s.cuts.len();
    let point = |k: usize| s.dirs[k].scale(read(k));
    // The surface of each minimum: the rays reached from it through smooth turns.
    s.label.clear();
    s.label.resize(n, NONE);
    for (j, &i) in s.min_rays.iter().enumerate() {
        s.label[i] = j as u32;
        for forward in [true, false] {
            let next = |k: usize| {
                if forward {
                    (k + 1) % n
                } else {
                    (k + n - 1) % n
                }
            };
            let (mut a, mut b) = (
                if forward {
                    (i + n - 1) % n
                } else {
                    (i + 1) % n
                },
                i,
            );
            for _ in 1..n {
                let c = next(b);
                if !(read(a) < hit && read(c) < hit) || s.label[c] != NONE {
                    break;
                }
                let (pa, pb, pc) = (point(a), point(b), point(c));
                if !smooth_turn(pa, pb, pc) {
                    break;
                }
                s.label[c] = j as u32;
                (a, b) = (b, c);
            }
        }
    }
    // Occluded closest points. Every obstacle point lies beyond the first hit in its direction,
    // so it suffices that, in every sector between two adjacent rays, whatever may be sensed
    // there lies beyond some cut. A local-minimum cut covers its own obstacle and that
    // obstacle's shadow; an obstacle whose closest point is hidden behind another one has no
    // cut, and the sectors it is seen in get their own.
    let (sh, ch) = (0.5 * step).sin_cos();
    let mut last = 0;
    for k in 0..n {
        let k1 = (k + 1) % n;
        let (ra, rb) = (read(k), read(k1));
        let m = ra.min(rb);
        if m >= hit {
            continue;
        }
        let (pa, pb) = (point(k), point(k1));
        let (k0, k2) = ((k + n - 1) % n, (k + 2) % n);
        let smooth = ra.max(rb).max(read(k0)).max(read(k2)) < hit
            && smooth_turn(point(k0), pa, pb)
            && smooth_turn(pa, pb, point(k2));
        let (near, far_hits) = if ra <= rb {
            (k, rb < hit)
        } else {
            (k1, ra < hit)
        };
        let covered = if smooth {
            // One smooth surface: it lies near the chord, whose ends must be beyond a cut.
            sector_covered(&s.cuts[..minima], &mut last, pa, pb)
        } else if s.label[near] != NONE {
            // A jump whose near side is the surface of a minimum: what continues it lies
            // beyond that cut; what continues the far side lies beyond the far reading on its
            // ray and beyond the near one on the other (or there is no far side).
            !far_hits || sector_covered(&s.cuts[..minima], &mut last, pa, pb)
        } else {
            // A jump from an unknown surface: the unseen part of the sector lies beyond the
            // nearer reading, and the sector's corners there must be beyond a cut.
            let (ua, ub) = (s.dirs[k], s.dirs[k1]);
            sector_covered(&s.cuts[..minima], &mut last, ua.scale(m), ub.scale(m))
        };
        if !covered {
            // The sector beyond the nearer reading: q·u_mid >= m cos(Δ/2).
            let ua = s.dirs[k];
            let um = [ua[0] * ch - ua[1] * sh, ua[0] * sh + ua[1] * ch];
            s.cuts.push((um, 0.5 * m * ch));
        }
    }
    // Their convex polygon, bounded by a square that contains every halved reading.
    let b = rmax + 1.0;
    s.conv.clear();
    s.conv
        .extend_from_slice(&[[-b, -b], [b, -b], [b, b], [-b, b]]);
    for &(u, h) in &s.cuts {
        clip_halfplane(&s.conv, u, h, &mut s.conv_tmp);
        std::mem::swap(&mut s.conv, &mut s.conv_tmp);
    }
    // Only the cuts that support an edge of it clip anything.
    let tol = 1e-9 * b;
    let conv = &s.conv;
    s.cuts
        .retain(|&(u, h)| conv.iter().any(|&v| v.dot(u) - h > -tol));
    // The star polygon of the halved readings, clipped.
    s.star.clear();
    for k in 0..n {
        s.star.push(s.dirs[k].scale(0.5 * read(k)));
    }
    for &(u, h) in &s.cuts {
        clip_halfplane(&s.star, u, h, &mut s.star_tmp);
        std::mem::swap(&mut s.star, &mut s.star_tmp);
    }
    hull_of_star(&s.star, 1e-12 * b, out);
    if out.len() < 3 {
        out.clear();
        out.push(x);
        return;
    }
    for v in out.iter_mut() {
        *v = (*v).add(x);
    }
}

/// Closest point on segment `[a, b]` to `q`.
fn closest_on_segment(q: Point, a: Point, b: Point) -> Point {
    let e = b.sub(a);
    let l2 = e.dot(e);
    if l2 == 0.0 {
        return a;
    }
    let t = (q.sub(a).dot(e) / l2).clamp(0.0, 1.0);
    a.add(e.scale(t))
}

/// The closest point of the convex polygon `poly` (either orientation) to `q`: `q` itself
/// when inside (boundary included). A one-vertex polygon is a point, a two-vertex one a
/// segment; an empty polygon returns `q`.
pub fn project_onto_convex(q: Point, poly: &[Point]) -> Point {
    let m = poly.len();
    match m {
        0 => return q,
        1 => return poly[0],
        2 => return closest_on_segment(q, poly[0], poly[1]),
        _ => {}
    }
    let orient = if signed_area2(poly) >= 0.0 { 1.0 } else { -1.0 };
    let inside = (0..m).all(|i| {
        let (a, b) = (poly[i], poly[(i + 1) % m]);
        orient * b.sub(a).cross(q.sub(a)) >= 0.0
    });
    if inside {
        return q;
    }
    let mut best = poly[0];
    let mut best_d = f64::INFINITY;
    for i in 0..m {
        let c = closest_on_segment(q, poly[i], poly[(i + 1) % m]);
        let d = c.sub(q).dot(c.sub(q));
        if d < best_d {
            best_d = d;
            best = c;
        }
    }
    best
}

/// The linear local goal: the projection of `q` onto the segment
/// `{x + t dir : t >= 0} ∩ poly` (`poly` convex, either orientation; clipped by Cyrus–Beck).
/// Returns `x` when that segment is empty, when `dir` is zero, or when `poly` has fewer than
/// three vertices.
pub fn project_onto_ray_in(x: Point, dir: Point, q: Point, poly: &[Point]) -> Point {
    let m = poly.len();
    let d2 = dir.dot(dir);
    if m < 3 || d2.is_nan() || d2 <= 0.0 {
        return x;
    }
    let orient = if signed_area2(poly) >= 0.0 { 1.0 } else { -1.0 };
    let (mut lo, mut hi) = (0.0f64, f64::INFINITY);
    for i in 0..m {
        let (a, b) = (poly[i], poly[(i + 1) % m]);
        let e = b.sub(a).scale(orient);
        let nrm = [-e[1], e[0]]; // inward normal
        let num = x.sub(a).dot(nrm); // constraint: num + t·den >= 0
        let den = dir.dot(nrm);
        if den > 0.0 {
            lo = lo.max(-num / den);
        } else if den < 0.0 {
            hi = hi.min(-num / den);
        } else if num < 0.0 {
            return x;
        }
    }
    if lo.is_nan() || hi.is_nan() || lo > hi {
        return x;
    }
    let t = (q.sub(x).dot(dir) / d2).max(lo).min(hi);
    x.add(dir.scale(t))
}

/// Virtual unicycle inputs `(v̂, ŵ)` toward `goal` from position `x` and heading `psi`, given
/// the readings `ranges` (see the module documentation). `v̂ >= 0` always; `ŵ` is in
/// `[-k_w π, k_w π]`. Allocates nothing once `scratch` has grown; the local freespace used is
/// left in [`Scratch::freespace`].
pub fn unicycle_command(
    x: Point,
    psi: f64,
    goal: Point,
    ranges: &[f64],
    p: &LawParams,
    scratch: &mut Scratch,
) -> (f64, f64) {
    let mut lf = std::mem::take(&mut scratch.lf);
    local_freespace_with(x, ranges, p, scratch, &mut lf);
    let (sn, cs) = psi.sin_cos();
    let e = [cs, sn];
    let g_lin = project_onto_ray_in(x, e, goal, &lf);
    let g_ang = project_onto_convex(goal, &lf);
    scratch.lf = lf;
    let v = (p.k_v * g_lin.sub(x).dot(e)).max(0.0); // NaN → 0
    let dg = g_ang.sub(x);
    let w = if dg.dot(dg) > 1e-24 {
        p.k_w * e.cross(dg).atan2(dg.dot(e))
    } else {
        0.0
    };
    (v, if w.is_finite() { w } else { 0.0 })
}

/// Fully actuated version: the velocity `k_v (Π_LF(goal) - x)`. Allocates nothing once
/// `scratch` has grown; the local freespace used is left in [`Scratch::freespace`].
pub fn holonomic_command(
    x: Point,
    goal: Point,
    ranges: &[f64],
    p: &LawParams,
    scratch: &mut Scratch,
) -> Point {
    let mut lf = std::mem::take(&mut scratch.lf);
    local_freespace_with(x, ranges, p, scratch, &mut lf);
    let g = project_onto_convex(goal, &lf);
    scratch.lf = lf;
    let v = g.sub(x).scale(p.k_v);
    if v.is_finite() {
        v
    } else {
        [0.0, 0.0]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::rngs::ChaCha8Rng;
    use rand::{RngExt, SeedableRng};

    const SIDE: f64 = 10.0;

    fn square() -> Vec<Point> {
        vec![[0.0, 0.0], [SIDE, 0.0], [SIDE, SIDE], [0.0, SIDE]]
    }

    /// 5-8 disjoint disks (radius 0.3-0.8) inside the square, `gap` apart from each other and
    /// from the walls.
    fn random_disks(rng: &mut ChaCha8Rng, count: usize, gap: f64) -> Vec<(Point, f64)> {
        let mut disks: Vec<(Point, f64)> = Vec::new();
        let mut tries = 0;
        while disks.len() < count && tries < 10_000 {
            tries += 1;
            let r = 0.3 + 0.5 * rng.random::<f64>();
            let lo = r + gap;
            let c = [
                lo + (SIDE - 2.0 * lo) * rng.random::<f64>(),
                lo + (SIDE - 2.0 * lo) * rng.random::<f64>(),
            ];
            if disks
                .iter()
                .all(|&(c2, r2)| c.sub(c2).dot(c.sub(c2)).sqrt() > r + r2 + gap)
            {
                disks.push((c, r));
            }
        }
        disks
    }

    /// Signed clearance of `q`: distance to the nearest disk or wall (negative inside).
    fn clearance(q: Point, disks: &[(Point, f64)]) -> f64 {
        let mut c = q[0].min(SIDE - q[0]).min(q[1]).min(SIDE - q[1]);
        for &(d, r) in disks {
            c = c.min(q.sub(d).dot(q.sub(d)).sqrt() - r);
        }
        c
    }

    fn free_point(rng: &mut ChaCha8Rng, disks: &[(Point, f64)], min_clear: f64) -> Point {
        loop {
            let q = [SIDE * rng.random::<f64>(), SIDE * rng.random::<f64>()];
            if clearance(q, disks) >= min_clear {
                return q;
            }
        }
    }

    fn inside_convex(q: Point, poly: &[Point], tol: f64) -> bool {
        let m = poly.len();
        (0..m).all(|i| {
            let (a, b) = (poly[i], poly[(i + 1) % m]);
            let e = b.sub(a);
            e.cross(q.sub(a)) >= -tol * e.dot(e).sqrt()
        })
    }

    fn is_convex_ccw(poly: &[Point]) -> bool {
        let m = poly.len();
        m >= 3
            && (0..m).all(|i| {
                let (a, b, c) = (poly[i], poly[(i + 1) % m], poly[(i + 2) % m]);
                b.sub(a).cross(c.sub(b)) > -1e-12
            })
            && signed_area2(poly) > 0.0
    }

    /// Brute-force reading of one ray: every edge and every disk.
    fn brute_range(
        x: Point,
        u: Point,
        boundary: &[Point],
        disks: &[(Point, f64)],
        range: f64,
    ) -> f64 {
        let mut best = range;
        let m = boundary.len();
        for i in 0..m {
            let (a, b) = (boundary[i], boundary[(i + 1) % m]);
            let e = b.sub(a);
            let den = u.cross(e);
            if den.abs() < 1e-15 {
                continue;
            }
            let t = a.sub(x).cross(e) / den;
            let s = a.sub(x).cross(u) / den;
            if t >= 0.0 && (-1e-12..=1.0 + 1e-12).contains(&s) {
                best = best.min(t);
            }
        }
        for &(c, r) in disks {
            let w = c.sub(x);
            let b = u.dot(w);
            let disc = b * b - (w.dot(w) - r * r);
            if b > 0.0 && disc >= 0.0 {
                best = best.min(b - disc.sqrt());
            }
        }
        best
    }

    #[test]
    fn model_ranges_match_brute_force() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let p = LawParams::default();
        let mut out = Vec::new();
        for trial in 0..40 {
            let disks = random_disks(&mut rng, 8, 0.05);
            // A non-square convex boundary too.
            let boundary = if trial % 2 == 0 {
                square()
            } else {
                vec![
                    [0.0, 0.0],
                    [6.0, -1.0],
                    [SIDE, 3.0],
                    [9.0, 9.0],
                    [2.0, SIDE],
                    [-0.5, 5.0],
                ]
            };
            for _ in 0..5 {
                let x = free_point(&mut rng, &disks, 0.01);
                if !inside_convex(x, &boundary, -1e-3) {
                    continue;
                }
                model_ranges(x, &boundary, &disks, &p, &mut out);
                assert_eq!(out.len(), p.rays);
                for (k, &r) in out.iter().enumerate() {
                    let want = brute_range(x, ray_direction(k, p.rays), &boundary, &disks, p.range);
                    assert!((r - want).abs() < 1e-9, "ray {k}: {r} vs {want}");
                }
            }
        }
        // Collision and bad input.
        model_ranges([-1.0, 5.0], &square(), &[], &p, &mut out);
        assert!(out.iter().all(|&r| r == 0.0));
        model_ranges([5.0, 5.0], &square(), &[([5.2, 5.0], 0.5)], &p, &mut out);
        assert!(out.iter().all(|&r| r == 0.0));
        model_ranges([5.0, 5.0], &[], &[([f64::NAN, 5.0], 0.5)], &p, &mut out);
        assert!(out.iter().all(|&r| r == p.range));
        // A clockwise boundary reads like its CCW twin.
        let mut cw = square();
        cw.reverse();
        let mut out2 = Vec::new();
        model_ranges([3.0, 4.0], &square(), &[], &p, &mut out);
        model_ranges([3.0, 4.0], &cw, &[], &p, &mut out2);
        assert!(out.iter().zip(&out2).all(|(a, b)| (a - b).abs() < 1e-12));
    }

    /// Checks LF(x) for one configuration: convex, contains x, inside the boundary, in the
    /// ball of radius range / 2, disjoint from every disk (vertices, edge points and interior
    /// samples).
    fn check_lf(
        x: Point,
        disks: &[(Point, f64)],
        lf: &[Point],
        p: &LawParams,
        rng: &mut ChaCha8Rng,
    ) {
        assert!(is_convex_ccw(lf), "not convex: {lf:?}");
        assert!(inside_convex(x, lf, 0.0), "x {x:?} not in {lf:?}");
        let mut samples: Vec<Point> = lf.to_vec();
        let m = lf.len();
        for i in 0..m {
            for j in 1..10 {
                let t = j as f64 / 10.0;
                samples.push(lf[i].add(lf[(i + 1) % m].sub(lf[i]).scale(t)));
            }
        }
        for _ in 0..200 {
            let (i, j) = (rng.random_range(0..m), rng.random_range(0..m));
            let (a, b) = (rng.random::<f64>(), rng.random::<f64>());
            let (a, b) = if a + b > 1.0 {
                (1.0 - a, 1.0 - b)
            } else {
                (a, b)
            };
            samples.push(x.add(lf[i].sub(x).scale(a).add(lf[j].sub(x).scale(b))));
        }
        for q in samples {
            assert!(
                clearance(q, disks) > -1e-9,
                "LF point {q:?} in collision (x = {x:?})"
            );
            assert!(q.sub(x).dot(q.sub(x)).sqrt() <= 0.5 * p.range + 1e-9);
        }
    }

    #[test]
    fn local_freespace_is_convex_contains_x_and_is_collision_free() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut p = LawParams::default();
        let mut ranges = Vec::new();
        let mut lf = Vec::new();
        let mut scratch = Scratch::new();
        for trial in 0..3000 {
            // Sparse worlds and dense ones (many occlusions), coarse and fine sensors.
            p.rays = [60, 90, 180, 360, 720][trial % 5];
            let count = if trial % 2 == 0 {
                5 + trial % 4
            } else {
                3 + trial % 20
            };
            let disks = random_disks(&mut rng, count, 0.01);
            // Uniform points, and points at clearances from 1e-9 to 1 from a disk or a wall.
            let x = loop {
                let d = 10f64.powf(-9.0 + 9.0 * rng.random::<f64>());
                let (c, r) = disks[rng.random_range(0..disks.len())];
                let a = TAU * rng.random::<f64>();
                let t = SIDE * rng.random::<f64>();
                let q = match trial % 3 {
                    0 => free_point(&mut rng, &disks, 1e-3),
                    1 => c.add([a.cos(), a.sin()].scale(r + d)),
                    _ => [[d, t], [SIDE - d, t], [t, d], [t, SIDE - d]][trial % 4],
                };
                if clearance(q, &disks) > 0.0 {
                    break q;
                }
            };
            model_ranges(x, &square(), &disks, &p, &mut ranges);
            local_freespace_with(x, &ranges, &p, &mut scratch, &mut lf);
            check_lf(x, &disks, &lf, &p, &mut rng);
        }
        // The allocating convenience version agrees.
        let mut lf2 = Vec::new();
        local_freespace([5.0, 5.0], &ranges, &p, &mut lf2);
        local_freespace_with([5.0, 5.0], &ranges, &p, &mut scratch, &mut lf);
        assert_eq!(lf, lf2);
    }

    /// Two configurations where an obstacle's closest point is hidden behind a nearer one
    /// (found by sampling): without the sector cuts, LF reached into the hidden obstacle.
    #[test]
    fn local_freespace_excludes_occluded_obstacles() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let p = LawParams::default();
        let cases: [(Point, Vec<(Point, f64)>); 2] = [
            // The hidden disk shows only a few rays beside the near one.
            (
                [5.923671827844867, 2.406243750127244],
                vec![
                    ([5.913670897219914, 3.5789233344098754], 0.5661034188509624),
                    (
                        [5.5202336929234415, 2.5828382171090527],
                        0.43653478900882287,
                    ),
                    ([7.7841847422314165, 2.432691773170424], 0.558523220236935),
                    ([5.059405176334948, 0.727506173435567], 0.6224140969307146),
                ],
            ),
            // The hidden disk's silhouette lies between a ray that hits it and one that misses.
            (
                [7.102668079759908, 3.7616486031470195],
                vec![
                    ([6.468326004457897, 4.941919079162677], 0.4501972496923133),
                    ([7.394822289258378, 4.080232709881146], 0.43191979266099817),
                    ([6.5052907172125085, 2.8701576502432578], 0.6621688886989763),
                    ([8.713428224786664, 4.331249982074269], 0.3178027513612696),
                ],
            ),
        ];
        let (mut ranges, mut lf) = (Vec::new(), Vec::new());
        for (x, disks) in &cases {
            model_ranges(*x, &square(), disks, &p, &mut ranges);
            local_freespace(*x, &ranges, &p, &mut lf);
            check_lf(*x, disks, &lf, &p, &mut rng);
            let m = lf.len();
            for i in 0..m {
                for j in 0..=200 {
                    let q = lf[i].add(lf[(i + 1) % m].sub(lf[i]).scale(j as f64 / 200.0));
                    assert!(clearance(q, disks) > -1e-9, "{q:?} in collision");
                }
            }
        }
    }

    /// Hugging a disk in open space: the face of LF along the disk keeps the length of the
    /// continuous construction, about `sqrt(d ρ / 8)` each way (a sector cut there would make it
    /// proportional to `d`, and the unicycle would creep into the disk).
    #[test]
    fn hugging_a_disk_keeps_the_full_face() {
        let p = LawParams::default();
        let (c, rho) = ([5.0, 5.0], 0.6);
        let (mut ranges, mut lf) = (Vec::new(), Vec::new());
        for d in [1e-2, 1e-4, 1e-6, 1e-9] {
            for a in [0.0f64, 0.3, 1.0] {
                let n = [a.cos(), a.sin()];
                let x = c.sub(n.scale(rho + d));
                model_ranges(x, &square(), &[(c, rho)], &p, &mut ranges);
                local_freespace(x, &ranges, &p, &mut lf);
                let t = [-n[1], n[0]];
                let (lo, hi) = lf.iter().fold((0.0f64, 0.0f64), |(lo, hi), &v| {
                    let s = v.sub(x).dot(t);
                    (lo.min(s), hi.max(s))
                });
                let want = 0.5 * (d * rho / 8.0).sqrt();
                assert!(-lo > want && hi > want, "d {d}: face [{lo:e}, {hi:e}]");
            }
        }
    }

    #[test]
    fn local_freespace_plateau_and_degenerate_cases() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let p = LawParams::default();
        let mut ranges = Vec::new();
        let mut lf = Vec::new();
        // Closest point exactly between two rays: equal readings, no strict minimum.
        let half = 0.5 * TAU / p.rays as f64;
        let x = [5.0, 5.0];
        for d in [1e-4, 0.01, 0.3, 1.0] {
            let r = 0.8;
            let c = x.add([half.cos(), half.sin()].scale(d + r));
            let disks = [(c, r)];
            model_ranges(x, &square(), &disks, &p, &mut ranges);
            local_freespace(x, &ranges, &p, &mut lf);
            check_lf(x, &disks, &lf, &p, &mut rng);
        }
        // Nothing in range: LF is the polygon of the halved range.
        let open = vec![f64::INFINITY; 360];
        local_freespace(x, &open, &p, &mut lf);
        assert!(is_convex_ccw(&lf));
        for &v in &lf {
            assert!((v.sub(x).dot(v.sub(x)).sqrt() - 1.5).abs() < 1e-9);
        }
        // A zero or NaN reading: LF is the point x, and the commands are zero.
        let mut touching = vec![2.0; 360];
        touching[17] = 0.0;
        local_freespace(x, &touching, &p, &mut lf);
        assert_eq!(lf, vec![x]);
        touching[17] = f64::NAN;
        local_freespace(x, &touching, &p, &mut lf);
        assert_eq!(lf, vec![x]);
        let mut scratch = Scratch::new();
        assert_eq!(
            unicycle_command(x, 0.3, [8.0, 8.0], &touching, &p, &mut scratch),
            (0.0, 0.0)
        );
        assert_eq!(
            holonomic_command(x, [8.0, 8.0], &touching, &p, &mut scratch),
            [0.0, 0.0]
        );
        local_freespace(x, &[1.0, 1.0], &p, &mut lf);
        assert_eq!(lf, vec![x]);
    }

    fn random_convex(rng: &mut ChaCha8Rng) -> Vec<Point> {
        let m = rng.random_range(3..12);
        let mut angles: Vec<f64> = (0..m).map(|_| TAU * rng.random::<f64>()).collect();
        angles.sort_by(f64::total_cmp);
        let c = [
            4.0 * rng.random::<f64>() - 2.0,
            4.0 * rng.random::<f64>() - 2.0,
        ];
        let (ra, rb) = (
            0.5 + 2.0 * rng.random::<f64>(),
            0.5 + 2.0 * rng.random::<f64>(),
        );
        let poly: Vec<Point> = angles
            .iter()
            .map(|&a| [c[0] + ra * a.cos(), c[1] + rb * a.sin()])
            .collect();
        poly
    }

    #[test]
    fn projections_match_brute_force() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut checked = 0;
        for trial in 0..200 {
            let mut poly = random_convex(&mut rng);
            if signed_area2(&poly).abs() < 1e-3 {
                continue;
            }
            if trial % 5 == 0 {
                poly.reverse(); // clockwise input works too
            }
            let ccw: Vec<Point> = if signed_area2(&poly) > 0.0 {
                poly.clone()
            } else {
                poly.iter().rev().copied().collect()
            };
            let q = [
                8.0 * rng.random::<f64>() - 4.0,
                8.0 * rng.random::<f64>() - 4.0,
            ];
            // Metric projection: brute force over a fine boundary sampling (+ q if inside).
            let pr = project_onto_convex(q, &poly);
            let mut best = f64::INFINITY;
            if inside_convex(q, &ccw, 0.0) {
                best = 0.0;
            }
            let m = ccw.len();
            for i in 0..m {
                for j in 0..=400 {
                    let s = ccw[i].add(ccw[(i + 1) % m].sub(ccw[i]).scale(j as f64 / 400.0));
                    best = best.min(s.sub(q).dot(s.sub(q)).sqrt());
                }
            }
            let got = pr.sub(q).dot(pr.sub(q)).sqrt();
            assert!(inside_convex(pr, &ccw, 1e-9));
            assert!(got <= best + 1e-9 && got >= best - 0.02, "{got} vs {best}");
            // Projection onto the ray inside the polygon: brute force over t.
            let x = if trial % 3 == 0 {
                q // possibly outside
            } else {
                let (a, b) = (rng.random::<f64>(), rng.random::<f64>());
                let (a, b) = if a + b > 1.0 {
                    (1.0 - a, 1.0 - b)
                } else {
                    (a, b)
                };
                ccw[0].add(ccw[1].sub(ccw[0]).scale(a).add(ccw[2].sub(ccw[0]).scale(b)))
            };
            let th = TAU * rng.random::<f64>();
            let dir = [th.cos(), th.sin()];
            let g = [
                8.0 * rng.random::<f64>() - 4.0,
                8.0 * rng.random::<f64>() - 4.0,
            ];
            let pg = project_onto_ray_in(x, dir, g, &poly);
            let mut best: Option<(f64, Point)> = None;
            for j in 0..=20_000 {
                let s = x.add(dir.scale(j as f64 * 1e-3));
                if inside_convex(s, &ccw, 0.0) {
                    let d = s.sub(g).dot(s.sub(g)).sqrt();
                    if best.is_none_or(|(bd, _)| d < bd) {
                        best = Some((d, s));
                    }
                }
            }
            match best {
                None => assert!(pg == x || inside_convex(pg, &ccw, 1e-9)),
                Some((bd, _)) => {
                    let d = pg.sub(g).dot(pg.sub(g)).sqrt();
                    assert!(inside_convex(pg, &ccw, 1e-9), "{pg:?} outside");
                    assert!(dir.cross(pg.sub(x)).abs() < 1e-9 && dir.dot(pg.sub(x)) >= -1e-12);
                    assert!(d <= bd + 1e-9 && d >= bd - 2e-3, "{d} vs {bd}");
                    checked += 1;
                }
            }
        }
        assert!(checked > 100);
        // Degenerate polygons.
        assert_eq!(project_onto_convex([1.0, 1.0], &[]), [1.0, 1.0]);
        assert_eq!(project_onto_convex([1.0, 1.0], &[[0.0, 0.0]]), [0.0, 0.0]);
        assert_eq!(
            project_onto_convex([1.0, 1.0], &[[0.0, 0.0], [2.0, 0.0]]),
            [1.0, 0.0]
        );
        assert_eq!(
            project_onto_ray_in([0.0, 0.0], [1.0, 0.0], [3.0, 0.0], &[[0.0, 0.0]]),
            [0.0, 0.0]
        );
        let sq = [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]];
        assert_eq!(
            project_onto_ray_in([0.0, 0.0], [1.0, 0.0], [3.0, 2.0], &sq),
            [1.0, 0.0]
        );
        assert_eq!(
            project_onto_ray_in([0.0, 0.0], [1.0, 0.0], [-3.0, 2.0], &sq),
            [0.0, 0.0]
        );
        assert_eq!(
            project_onto_ray_in([0.0, 0.0], [0.0, 0.0], [3.0, 2.0], &sq),
            [0.0, 0.0]
        );
        assert_eq!(
            project_onto_ray_in([5.0, 0.0], [1.0, 0.0], [3.0, 2.0], &sq),
            [5.0, 0.0]
        );
    }

    #[test]
    fn commands_in_open_space() {
        let p = LawParams::default();
        let mut scratch = Scratch::new();
        let mut ranges = Vec::new();
        let x = [5.0, 5.0];
        model_ranges(x, &square(), &[], &p, &mut ranges);
        // Goal straight ahead, inside LF: v = k_v · distance, w = 0.
        let (v, w) = unicycle_command(x, 0.0, [6.0, 5.0], &ranges, &p, &mut scratch);
        assert!((v - 1.0).abs() < 1e-9 && w.abs() < 1e-12);
        // Goal to the left: turn left, and move along the heading toward its projection.
        let (v, w) = unicycle_command(x, 0.0, [5.5, 6.0], &ranges, &p, &mut scratch);
        assert!((v - 0.5).abs() < 1e-9 && (w - 1.0f64.atan2(0.5)).abs() < 1e-9);
        // Goal behind: no reversing.
        let (v, w) = unicycle_command(x, 0.0, [4.0, 5.0 - 1e-3], &ranges, &p, &mut scratch);
        assert!(v == 0.0 && w.abs() > 3.0);
        // Far goal: the local goal is on the LF boundary, at most range / 2 away.
        let (v, _) = unicycle_command(x, 0.0, [50.0, 5.0], &ranges, &p, &mut scratch);
        assert!(v > 1.49 && v <= 1.5 + 1e-9);
        let u = holonomic_command(x, [5.0, 50.0], &ranges, &p, &mut scratch);
        assert!(u[0].abs() < 1e-9 && u[1] > 1.49 && u[1] <= 1.5 + 1e-9);
        assert!(is_convex_ccw(scratch.freespace()));
    }

    struct Run {
        reached: bool,
        steps: usize,
        min_clear: f64,
    }

    const DT: f64 = 0.01;
    const V_MAX: f64 = 0.5;
    const W_MAX: f64 = 1.5;
    const MAX_STEPS: usize = 20_000;

    fn run_unicycle(disks: &[(Point, f64)], start: Point, psi0: f64, goal: Point) -> Run {
        let p = LawParams::default();
        let boundary = square();
        let mut scratch = Scratch::new();
        let mut ranges = Vec::new();
        let (mut x, mut psi) = (start, psi0);
        let mut min_clear = f64::INFINITY;
        for step in 0..MAX_STEPS {
            if x.sub(goal).dot(x.sub(goal)).sqrt() < 0.05 {
                return Run {
                    reached: true,
                    steps: step,
                    min_clear,
                };
            }
            model_ranges(x, &boundary, disks, &p, &mut ranges);
            let (v, w) = unicycle_command(x, psi, goal, &ranges, &p, &mut scratch);
            let s = 1.0f64.min(V_MAX / v.abs()).min(W_MAX / w.abs());
            let (v, w) = (v * s, w * s);
            x = x.add([psi.cos(), psi.sin()].scale(v * DT));
            psi += w * DT;
            min_clear = min_clear.min(clearance(x, disks));
            if min_clear <= -1e-9 {
                return Run {
                    reached: false,
                    steps: step,
                    min_clear,
                };
            }
        }
        Run {
            reached: false,
            steps: MAX_STEPS,
            min_clear,
        }
    }

    fn run_holonomic(disks: &[(Point, f64)], start: Point, goal: Point) -> Run {
        let p = LawParams::default();
        let boundary = square();
        let mut scratch = Scratch::new();
        let mut ranges = Vec::new();
        let mut x = start;
        let mut min_clear = f64::INFINITY;
        for step in 0..MAX_STEPS {
            if x.sub(goal).dot(x.sub(goal)).sqrt() < 0.05 {
                return Run {
                    reached: true,
                    steps: step,
                    min_clear,
                };
            }
            model_ranges(x, &boundary, disks, &p, &mut ranges);
            let u = holonomic_command(x, goal, &ranges, &p, &mut scratch);
            let speed = u.dot(u).sqrt();
            let s = if speed > V_MAX { V_MAX / speed } else { 1.0 };
            x = x.add(u.scale(s * DT));
            min_clear = min_clear.min(clearance(x, disks));
            if min_clear <= -1e-9 {
                return Run {
                    reached: false,
                    steps: step,
                    min_clear,
                };
            }
        }
        Run {
            reached: false,
            steps: MAX_STEPS,
            min_clear,
        }
    }

    /// Disks, start, initial heading, goal.
    type Scenario = (Vec<(Point, f64)>, Point, f64, Point);

    /// Seeded random worlds, starts and goals (clearance >= 0.1, at least 2 m apart).
    fn scenarios(seed: u64, count: usize) -> Vec<Scenario> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..count)
            .map(|_| {
                let n = rng.random_range(5..=8);
                let disks = random_disks(&mut rng, n, 0.1);
                let start = free_point(&mut rng, &disks, 0.1);
                let goal = loop {
                    let g = free_point(&mut rng, &disks, 0.1);
                    if g.sub(start).dot(g.sub(start)).sqrt() >= 2.0 {
                        break g;
                    }
                };
                (disks, start, TAU * rng.random::<f64>(), goal)
            })
            .collect()
    }

    fn report(name: &str, runs: &[Run]) {
        let ok: Vec<&Run> = runs.iter().filter(|r| r.reached).collect();
        let steps: Vec<usize> = ok.iter().map(|r| r.steps).collect();
        let mean = steps.iter().sum::<usize>() as f64 / steps.len().max(1) as f64;
        let min_clear = runs
            .iter()
            .map(|r| r.min_clear)
            .fold(f64::INFINITY, f64::min);
        println!(
            "{name}: {}/{} reached, steps mean {mean:.0} max {}, min clearance {min_clear:.2e}",
            ok.len(),
            runs.len(),
            steps.iter().max().unwrap_or(&0)
        );
    }

    #[test]
    fn closed_loop_unicycle_is_safe_and_converges() {
        let runs: Vec<Run> = scenarios(2024, 60)
            .iter()
            .map(|(disks, start, psi, goal)| run_unicycle(disks, *start, *psi, *goal))
            .collect();
        report("unicycle", &runs);
        for (i, r) in runs.iter().enumerate() {
            assert!(r.min_clear > -1e-9, "run {i} collided");
            assert!(r.reached, "run {i} did not converge in {MAX_STEPS} steps");
        }
    }

    /// Starts on the stable line of a saddle: straight behind a disk as seen from the goal,
    /// heading at it. The continuous law would stop on the disk; rounding pushes it off, and
    /// the discrete law must not hold it there.
    #[test]
    fn closed_loop_escapes_saddles() {
        let mut runs = (Vec::new(), Vec::new());
        for (disks, _, _, goal) in scenarios(555, 80) {
            let (c, r) = disks[0];
            let back = c.sub(goal);
            let back = back.scale(1.0 / back.dot(back).sqrt());
            let start = c.add(back.scale(r + 1.0));
            if clearance(start, &disks) < 0.1 || runs.0.len() == 30 {
                continue;
            }
            let psi = (-back[1]).atan2(-back[0]);
            runs.0.push(run_unicycle(&disks, start, psi, goal));
            runs.1.push(run_holonomic(&disks, start, goal));
        }
        report("unicycle from saddle lines", &runs.0);
        report("holonomic from saddle lines", &runs.1);
        assert!(runs.0.len() >= 20);
        for r in runs.0.iter().chain(&runs.1) {
            assert!(r.reached && r.min_clear > -1e-9);
        }
    }

    #[test]
    fn closed_loop_holonomic_is_safe_and_converges() {
        let runs: Vec<Run> = scenarios(77, 60)
            .iter()
            .map(|(disks, start, _, goal)| run_holonomic(disks, *start, *goal))
            .collect();
        report("holonomic", &runs);
        for (i, r) in runs.iter().enumerate() {
            assert!(r.min_clear > -1e-9, "run {i} collided");
            assert!(r.reached, "run {i} did not converge in {MAX_STEPS} steps");
        }
    }
}
