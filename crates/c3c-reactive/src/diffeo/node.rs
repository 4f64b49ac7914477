//! Purge nodes: one purge step (deformation, collar, switch) and its evaluation with the
//! Jacobian, and their construction from a piece and its purge role.

use super::*;
use c3c_geometry::clip::clip_convex_by;
use c3c_geometry::offset::{dedup_ring, grow_convex_inscribed};

#[derive(Clone, Debug)]
pub(super) enum Deform {
    /// Projection along rays from the centre onto the line `n·(y - c) = d0`.
    Edge { n: Point, d0: f64 },
    /// Onto the circle of this radius about the centre.
    Disk { radius: f64 },
}

/// One purge step.
#[derive(Clone, Debug)]
pub(super) struct Node {
    pub(super) lo: Point,
    pub(super) hi: Point,
    pub(super) center: Point,
    pub(super) deform: Deform,
    /// Edges of `conv(piece ∪ {centre})` (the region where `σ = 1`).
    pub(super) inner: Vec<HalfPlane>,
    /// Edges of the collar (`σ = 0` outside).
    pub(super) collar: Vec<HalfPlane>,
}

impl Node {
    /// `h_k(x)` and `Dh_k(x)` (row-major), or `None` where `h_k` is the identity.
    #[inline]
    pub(super) fn apply(&self, x: Point, prm: &Prm) -> Option<(Point, [f64; 4])> {
        if x[0] < self.lo[0] || x[0] > self.hi[0] || x[1] < self.lo[1] || x[1] > self.hi[1] {
            return None;
        }
        let (gamma, dgamma) = rfun(&self.collar, x, &prm.ex);
        if gamma.is_nan() || gamma <= 0.0 {
            return None;
        }
        let (rin, drin) = rfun(&self.inner, x, &prm.ex);
        let beta = -rin;
        if beta.is_nan() || beta >= prm.eps {
            return None;
        }
        let d = x.sub(self.center);
        let r = d.norm();
        if r.is_nan() || r <= prm.tiny {
            return None;
        }
        let (nu, dnu) = match self.deform {
            Deform::Edge { n, d0 } => {
                let nd = n.dot(d);
                if nd.is_nan() || nd <= prm.tiny {
                    return None;
                }
                let nu = d0 / nd;
                (nu, [-nu / nd * n[0], -nu / nd * n[1]])
            }
            Deform::Disk { radius } => {
                let nu = radius / r;
                let k = -nu / (r * r);
                (nu, [k * d[0], k * d[1]])
            }
        };
        let (sigma, dsigma) = if beta < -prm.inside_tol {
            (1.0, [0.0, 0.0]) // inside the obstacle: project
        } else {
            let e = prm.eps - beta;
            let sb_exp = prm.mu1 / prm.eps - prm.mu1 / e;
            let ge = prm.mu2 * r / gamma;
            if sb_exp < -700.0 || ge > 700.0 {
                return None;
            }
            let sb = sb_exp.exp();
            // ∇σβ = -μ1 σβ / (ε - β)² ∇β, with ∇β = -∇R
            let kb = prm.mu1 * sb / (e * e);
            let dsb = [kb * drin[0], kb * drin[1]];
            let sg = (-ge).exp();
            // ∇σγ = -μ2 σγ ∇(r / γ) = -μ2 σγ (d / (r γ) - r ∇γ / γ²)
            let kg = -prm.mu2 * sg;
            let (a1, a2) = (1.0 / (r * gamma), r / (gamma * gamma));
            let dsg = [
                kg * (d[0] * a1 - dgamma[0] * a2),
                kg * (d[1] * a1 - dgamma[1] * a2),
            ];
            let den = sb * sg + 1.0 - sb;
            if den > 0.0 {
                let f = 1.0 / (den * den);
                let c2 = sb * (1.0 - sb);
                (
                    sb * sg / den,
                    [
                        (sg * dsb[0] + c2 * dsg[0]) * f,
                        (sg * dsb[1] + c2 * dsg[1]) * f,
                    ],
                )
            } else {
                (1.0, [0.0, 0.0])
            }
        };
        let s1 = sigma * (nu - 1.0);
        let a = 1.0 + s1;
        let h = [x[0] + s1 * d[0], x[1] + s1 * d[1]];
        let w = [
            (nu - 1.0) * dsigma[0] + sigma * dnu[0],
            (nu - 1.0) * dsigma[1] + sigma * dnu[1],
        ];
        Some((
            h,
            [a + d[0] * w[0], d[0] * w[1], d[1] * w[0], a + d[1] * w[1]],
        ))
    }
}

/// Distance along the ray `o + t u` (`t >= 0`) to where it leaves the half-planes.
pub(super) fn ray_exit(o: Point, u: Point, planes: &[HalfPlane]) -> f64 {
    let mut t = f64::INFINITY;
    for h in planes {
        let rate = h.n.dot(u);
        if rate < -1e-12 {
            t = t.min(h.value(o).max(0.0) / -rate);
        }
    }
    t
}

/// Length of the part of the segment `a b` inside the convex ring `poly`.
pub(super) fn segment_inside_length(a: Point, b: Point, poly: &[Point]) -> f64 {
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for h in edge_planes(poly, 0.0) {
        let (va, vb) = (h.value(a), h.value(b));
        if va < 0.0 && vb < 0.0 {
            return 0.0;
        }
        if (va < 0.0) != (vb < 0.0) {
            let t = va / (va - vb);
            if va < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    (t1 - t0).max(0.0) * a.dist(b)
}

pub(super) fn line_intersection(a: Point, da: Point, b: Point, db: Point) -> Option<Point> {
    let den = da.cross(db);
    if den.abs() < 1e-12 * da.norm() * db.norm() {
        return None;
    }
    let s = b.sub(a).cross(db) / den;
    Some([a[0] + s * da[0], a[1] + s * da[1]])
}

/// The vertices of `conv(piece ∪ {c})` for `c` beyond edge `k` of `piece`: `c` is inserted
/// between the edge's endpoints (the ring starts at the edge's end).
pub(super) fn augmented(piece: &[Point], k: usize, c: Point) -> Vec<Point> {
    let n = piece.len();
    let mut out: Vec<Point> = (0..n).map(|j| piece[(k + 1 + j) % n]).collect();
    out.push(c);
    out
}

/// Clips a convex ring to a half-plane.
pub(super) fn clip(poly: &[Point], h: &HalfPlane) -> Vec<Point> {
    clip_convex_by(poly, |p| h.value(p))
}

/// A half-plane containing the convex ring `s` and no interior point of the convex ring `q`,
/// bounded by the midline of the widest separation along an edge normal of either ring. When
/// several normals separate equally well (two pieces touching at a vertex), the normal halfway
/// between the extreme ones is used: the line then halves the free angle at the contact instead
/// of running along the edge of `s` (which would leave no room for the switch there).
pub(super) fn separating_plane(s: &[Point], q: &[Point], tol: f64) -> Option<HalfPlane> {
    let gap_of = |u: Point| {
        let ms = s
            .iter()
            .map(|p| u.dot(*p))
            .fold(f64::NEG_INFINITY, f64::max);
        let mq = q.iter().map(|p| u.dot(*p)).fold(f64::INFINITY, f64::min);
        (mq - ms, ms)
    };
    // outward edge normals of s, inward edge normals of q
    let mut cands: Vec<(Point, f64)> = Vec::new();
    for (ring, sign) in [(s, 1.0), (q, -1.0)] {
        let n = ring.len();
        for i in 0..n {
            let d = ring[(i + 1) % n].sub(ring[i]);
            let len = d.norm();
            if len > 0.0 {
                let u = [sign * d[1] / len, -sign * d[0] / len];
                cands.push((u, gap_of(u).0));
            }
        }
    }
    let &(ubest, best) = cands.iter().max_by(|a, b| a.1.total_cmp(&b.1))?;
    let near: Vec<Point> = cands
        .iter()
        .filter(|c| c.1 >= best - tol)
        .map(|c| c.0)
        .collect();
    let sum = near
        .iter()
        .fold([0.0, 0.0], |acc, u| [acc[0] + u[0], acc[1] + u[1]]);
    let mut u = ubest;
    if near.len() > 1 && sum.norm() > 1e-9 {
        let mean = sum.unit();
        let angle = |v: &Point| mean.cross(*v).atan2(mean.dot(*v));
        let lo = near.iter().map(angle).fold(f64::INFINITY, f64::min);
        let hi = near.iter().map(angle).fold(f64::NEG_INFINITY, f64::max);
        let (sn, cs) = (0.5 * (lo + hi)).sin_cos();
        let mid = [cs * mean[0] - sn * mean[1], sn * mean[0] + cs * mean[1]];
        if gap_of(mid).0 >= best - tol {
            u = mid;
        }
    }
    let (gap, ms) = gap_of(u);
    let off = ms + 0.5 * gap.max(0.0);
    Some(HalfPlane {
        n: [-u[0], -u[1]],
        o: -off,
    })
}

#[allow(clippy::too_many_arguments)]
pub(super) fn build_node(
    tree: &Tree,
    pi: usize,
    forbidden: &[&Piece],
    w: &[Point],
    wplanes: &[HalfPlane],
    params: &DiffeoParams,
    scale: f64,
) -> Result<Node, DiffeoError> {
    let piece = &tree.pieces[pi].points;
    let n = piece.len();
    let planes_of = |k: usize| HalfPlane::left_of(piece[k % n], piece[(k + 1) % n]);
    // deformation, conv(piece ∪ {c}) and the two sides of the cone at c
    let edge_setup = |k: usize, c: Point| {
        let (v0, v1) = (piece[k], piece[(k + 1) % n]);
        let nin = [-(v1[1] - v0[1]), v1[0] - v0[0]].unit();
        let aug = augmented(piece, k, c);
        let cone = [HalfPlane::left_of(v0, c), HalfPlane::left_of(c, v1)];
        (
            Deform::Edge {
                n: nin,
                d0: nin.dot(v0.sub(c)),
            },
            aug,
            cone,
        )
    };
    let far_from = |k: usize| {
        let (v0, v1) = (piece[k], piece[(k + 1) % n]);
        let nin = [-(v1[1] - v0[1]), v1[0] - v0[0]];
        *piece
            .iter()
            .max_by(|a, b| nin.dot((**a).sub(v0)).total_cmp(&nin.dot((**b).sub(v0))))
            .unwrap_or(&v0)
    };
    // (centre, deformation, aug polygon, cone sides, sides of W the collar may cross, sides of W
    // that leave the centre outside)
    let tol_on = 1e-9 * scale;
    let (center, deform, aug, cone, skip_sides, outside) = match tree.roles[pi] {
        Role::Child { parent, edge: k } => {
            let (v0, v1) = (piece[k], piece[(k + 1) % n]);
            let m = [0.5 * (v0[0] + v1[0]), 0.5 * (v0[1] + v1[1])];
            let u = m.sub(far_from(k)).unit();
            let mut planes = tree.pieces[parent].planes.clone();
            planes.extend(planes_of(k + n - 1));
            planes.extend(planes_of(k + 1));
            let t = (0.5 * ray_exit(m, u, &planes)).min(0.5 * v0.dist(v1));
            let c = [m[0] + t * u[0], m[1] + t * u[1]];
            let (deform, aug, cone) = edge_setup(k, c);
            (c, deform, aug, cone.to_vec(), Vec::new(), Vec::new())
        }
        Role::Boundary {
            edge: k,
            side,
            blocked,
        } => {
            let (v0, v1) = (piece[k], piece[(k + 1) % n]);
            let m = [0.5 * (v0[0] + v1[0]), 0.5 * (v0[1] + v1[1])];
            let nin = [-(v1[1] - v0[1]), v1[0] - v0[0]].unit();
            let walls = &tree.walls[pi];
            let wall_prev = walls[(k + n - 1) % n].filter(|&s| s != side);
            let wall_next = walls[(k + 1) % n].filter(|&s| s != side);
            // An edge next to the merge edge that lies on another side of W, or is shared with a
            // piece still present, must not be crossed by the rays from c: c goes on its line.
            let force = [
                blocked[0] || wall_prev.is_some(),
                blocked[1] || wall_next.is_some(),
            ];
            let (vp, vn) = (piece[(k + n - 1) % n], piece[(k + 2) % n]);
            let planes_from = |o: Point| {
                let mut planes = vec![HalfPlane {
                    n: [-nin[0], -nin[1]],
                    o: -nin.dot(v0),
                }];
                planes.extend(planes_of(k + n - 1));
                planes.extend(planes_of(k + 1));
                planes.extend(
                    wplanes
                        .iter()
                        .enumerate()
                        .filter(|(s, h)| *s != side && h.value(o).abs() > tol_on)
                        .map(|(_, h)| *h),
                );
                planes
            };
            let corner = if force[0] && force[1] {
                line_intersection(v0, v0.sub(vp), v1, v1.sub(vn))
                    .filter(|x| nin.dot((*x).sub(v0)) < -tol_on && (*x).dist(m) <= 4.0 * scale)
            } else {
                None
            };
            let c = match corner {
                Some(x) => x,
                None => {
                    // (both forced but the lines do not meet beyond ∂W: keep the side shared
                    // with a piece, or the one before)
                    let use_prev = force[0] && (!force[1] || blocked[0] || !blocked[1]);
                    let (o, u) = if use_prev {
                        (v0, v0.sub(vp).unit())
                    } else if force[1] {
                        (v1, v1.sub(vn).unit())
                    } else {
                        (m, m.sub(far_from(k)).unit())
                    };
                    let t = (0.5 * ray_exit(o, u, &planes_from(o))).min(0.5 * v0.dist(v1));
                    [o[0] + t * u[0], o[1] + t * u[1]]
                }
            };
            // A side of W carrying the edge next to the merge edge contains c: rays from c
            // slide along it, so the collar may cross it (it bounds the cone there anyway);
            // this keeps the switch smooth along that side.
            let (deform, aug, mut cone) = edge_setup(k, c);
            let on_line = |a: Point, b: Point| {
                let d = b.sub(a).unit();
                d.cross(c.sub(a)).abs() <= tol_on
            };
            let mut skip = vec![side];
            if wall_prev.is_some() && on_line(vp, v0) {
                cone[0] = None;
                skip.extend(wall_prev);
            }
            if wall_next.is_some() && on_line(v1, vn) {
                cone[1] = None;
                skip.extend(wall_next);
            }
            let outside: Vec<usize> = wplanes
                .iter()
                .enumerate()
                .filter(|(s, h)| !skip.contains(s) && h.value(c) < -tol_on)
                .map(|(s, _)| s)
                .collect();
            (c, deform, aug, cone.to_vec(), skip, outside)
        }
        Role::Disk => {
            let c = Polygon {
                points: piece.clone(),
            }
            .centroid();
            let inradius = tree.pieces[pi]
                .planes
                .iter()
                .map(|h| h.value(c))
                .fold(f64::INFINITY, f64::min);
            if inradius.is_nan() || inradius <= 0.0 {
                return Err(DiffeoError::Unsupported(
                    "a convex piece has no interior".to_string(),
                ));
            }
            (
                c,
                Deform::Disk {
                    radius: params.disk_ratio * inradius,
                },
                piece.clone(),
                Vec::new(),
                Vec::new(),
                Vec::new(),
            )
        }
    };
    // the collar
    let mut collar = grow_convex_inscribed(&aug, params.collar, std::f64::consts::FRAC_PI_4);
    let reach = bbox(&collar);
    for h in cone.iter().flatten() {
        collar = clip(&collar, h);
    }
    for q in forbidden {
        if boxes_overlap(reach, (q.lo, q.hi)) {
            if let Some(h) = separating_plane(&aug, &q.points, 1e-9 * scale) {
                collar = clip(&collar, &h);
            }
        }
    }
    for (s, h) in wplanes.iter().enumerate() {
        if !skip_sides.contains(&s) && !outside.contains(&s) {
            collar = clip(&collar, h);
        }
    }
    // A side of W with the centre beyond it (a corner obstacle merged along a shared edge's
    // line) is left alone so that the collar keeps its centre; the collar must then not reach
    // that side inside W (the half-plane separating the piece from its neighbour sees to that),
    // else it is clipped there after all.
    for &s in &outside {
        let (a, b) = (w[s], w[(s + 1) % w.len()]);
        if segment_inside_length(a, b, &collar) > tol_on {
            collar = clip(&collar, &wplanes[s]);
        }
    }
    let collar = dedup_ring(collar, 1e-12 * scale);
    if collar.len() < 3 || signed_area(&collar) <= 0.0 {
        return Err(DiffeoError::Unsupported(
            "a collar is empty (obstacles too close together)".to_string(),
        ));
    }
    let (lo, hi) = bbox(&collar);
    Ok(Node {
        lo,
        hi,
        center,
        deform,
        inner: edge_planes(&aug, 1e-9 * scale),
        collar: edge_planes(&collar, 1e-9 * scale),
    })
}
