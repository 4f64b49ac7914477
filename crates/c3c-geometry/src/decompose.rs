//! Convex decompositions of polygons:
//! * [`convex_pieces`]: ear clipping merged by Hertel-Mehlhorn, shared by the freespace (global)
//!   and sweep (local) contracts;
//! * [`purge_pieces`]: cuts from reflex vertices chosen so that every piece can be purged toward
//!   its neighbours with wide free wedges (the diffeomorphism's decomposition; Hertel-Mehlhorn
//!   is its fallback).

use super::halfplane::HalfPlane;
use super::hull::{convex_hull, drop_collinear};
use super::polygon::{Point, Polygon};
use super::predicates::{segments_intersect, signed_area};
use super::simplify::wall_side;
use super::vector::bounding_box;
use super::vector::Vec2;
use geo::TriangulateEarcut;

/// A counter-clockwise convex ring of at least 3 vertices (collinear vertices allowed).
pub fn is_convex_ccw(points: &[Point]) -> bool {
    points.len() >= 3
        && signed_area(points) > 0.0
        && Polygon {
            points: points.to_vec(),
        }
        .is_convex()
}

/// Splits a polygon into convex counter-clockwise pieces whose union is the polygon.
///
/// A valid convex polygon is one piece; a valid non-convex one is ear-clipped and merged
/// (Hertel-Mehlhorn). A ring that fails validation (a struct literal), or whose decomposition
/// does not check out, is replaced by the convex hull of its finite points: a superset, which is
/// the conservative choice for an obstacle. The hull may have 1 or 2 points (a point or segment).
pub fn convex_pieces(poly: &Polygon) -> Vec<Vec<Point>> {
    let hull = || {
        let h = convex_hull(&poly.points);
        if h.is_empty() {
            vec![]
        } else {
            vec![h]
        }
    };
    let Ok(valid) = Polygon::new(poly.points.clone()) else {
        return hull();
    };
    let pts = drop_collinear(&valid.points);
    if is_convex_ccw(&pts) {
        return vec![pts];
    }
    let area = signed_area(&pts);
    let raw = Polygon { points: pts }.to_geo().earcut_triangles_raw();
    let verts: Vec<parry2d_f64::math::Vector> = raw
        .vertices
        .iter()
        .map(|v| parry2d_f64::math::Vector::new(v[0], v[1]))
        .collect();
    let mut tris: Vec<[u32; 3]> = Vec::new();
    for t in raw.triangle_indices.chunks(3) {
        if t.len() != 3 || t.iter().any(|&i| i >= verts.len()) {
            return hull();
        }
        let corner = |k: usize| [verts[t[k]].x, verts[t[k]].y];
        let a = signed_area(&[corner(0), corner(1), corner(2)]);
        if a.abs() <= 1e-15 {
            continue; // a sliver adds nothing; its edges belong to neighbours too
        }
        let (i0, i1, i2) = (t[0] as u32, t[1] as u32, t[2] as u32);
        tris.push(if a > 0.0 { [i0, i1, i2] } else { [i0, i2, i1] });
    }
    let tri_area: f64 = tris
        .iter()
        .map(|t| {
            let c = |k: usize| [verts[t[k] as usize].x, verts[t[k] as usize].y];
            signed_area(&[c(0), c(1), c(2)])
        })
        .sum();
    if (tri_area - area).abs() > 1e-9 * area.max(1.0) {
        return hull();
    }
    let merged: Vec<Vec<Point>> = parry2d_f64::transformation::hertel_mehlhorn(&verts, &tris)
        .into_iter()
        .map(|piece| piece.iter().map(|v| [v.x, v.y]).collect())
        .collect();
    let merged_area: f64 = merged.iter().map(|p| signed_area(p)).sum();
    if merged.iter().all(|p| is_convex_ccw(p)) && (merged_area - area).abs() <= 1e-9 * area.max(1.0)
    {
        return merged;
    }
    tris.iter()
        .map(|t| {
            t.iter()
                .map(|&i| [verts[i as usize].x, verts[i as usize].y])
                .collect()
        })
        .collect()
}

// ---------------------------------------------------------------------------------------------
// Purge-aware decomposition (for the diffeomorphism of the reactive layer).

/// A purge is well conditioned when the purged piece's angles at the ends of the edge it is
/// purged across (or of the edge it shares with the neighbour that blocks its merge) stay this
/// far below `π` (rad): the free wedge there, where the switch falls from 1 to 0, is
/// `π - angle - ∠(v0 v1, v0 c)` wide.
pub const GOOD_PURGE: f64 = 0.5;

/// Kind of an edge of a sub-polygon while an obstacle is cut into convex pieces.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum EdgeKind {
    /// The obstacle's boundary, off `∂W`.
    Free,
    /// The obstacle's boundary on `∂W`: the pieces holding it are merged into the boundary.
    Wall,
    /// A cut.
    Cut,
    /// The cut this sub-polygon hangs from: its pieces are purged toward it.
    Root,
}

impl EdgeKind {
    fn anchor(self) -> bool {
        matches!(self, EdgeKind::Wall | EdgeKind::Root)
    }

    fn cut(self) -> bool {
        matches!(self, EdgeKind::Cut | EdgeKind::Root)
    }
}

#[derive(Clone, Debug)]
struct SubPolygon {
    pts: Vec<Point>,
    /// `kinds[i]` is the kind of the edge `pts[i] pts[i + 1]`.
    kinds: Vec<EdgeKind>,
}

/// Angle from `u` counter-clockwise to `w`, in `[0, 2π)`.
pub fn ccw_angle(u: Point, w: Point) -> f64 {
    let a = u.cross(w).atan2(u.dot(w));
    if a < 0.0 {
        a + std::f64::consts::TAU
    } else {
        a
    }
}

/// Interior angle at `v` of a counter-clockwise ring `... a v b ...`.
pub fn interior_angle(a: Point, v: Point, b: Point) -> f64 {
    ccw_angle(b.sub(v), a.sub(v))
}

pub fn is_reflex(a: Point, v: Point, b: Point) -> bool {
    let (e1, e2) = (v.sub(a), b.sub(v));
    e1.cross(e2) < -1e-9 * e1.norm() * e2.norm()
}

/// Where a cut from a reflex vertex ends.
#[derive(Clone, Copy, Debug)]
enum CutEnd {
    Vertex(usize),
    /// Inside edge `k`, at the point.
    Edge(usize, Point),
}

#[derive(Clone, Copy, Debug)]
struct CutChoice {
    from: usize,
    to: CutEnd,
    len: f64,
    quality: f64,
    /// Which side hangs from the other (`Some(0)`: the side from `from` forward), if any.
    child: Option<usize>,
}

impl SubPolygon {
    fn len(&self) -> usize {
        self.pts.len()
    }

    fn at(&self, i: usize) -> Point {
        self.pts[i % self.len()]
    }

    fn reflex(&self, i: usize) -> bool {
        let n = self.len();
        is_reflex(self.at(i + n - 1), self.at(i), self.at(i + 1))
    }

    /// The two sides of the cut `from -> to`: vertex rings (counter-clockwise) with edge kinds,
    /// the cut being the last edge of each (kind `Cut` for now).
    fn split(&self, from: usize, to: CutEnd) -> [SubPolygon; 2] {
        let n = self.len();
        let walk = |a: usize, b: usize| -> Vec<usize> {
            let mut v = vec![a % n];
            let mut k = a % n;
            while k != b % n {
                k = (k + 1) % n;
                v.push(k);
            }
            v
        };
        let (mut s0, mut s1) = (
            SubPolygon {
                pts: vec![],
                kinds: vec![],
            },
            SubPolygon {
                pts: vec![],
                kinds: vec![],
            },
        );
        match to {
            CutEnd::Vertex(j) => {
                for k in walk(from, j) {
                    s0.pts.push(self.pts[k]);
                    s0.kinds
                        .push(if k == j { EdgeKind::Cut } else { self.kinds[k] });
                }
                for k in walk(j, from) {
                    s1.pts.push(self.pts[k]);
                    s1.kinds.push(if k == from {
                        EdgeKind::Cut
                    } else {
                        self.kinds[k]
                    });
                }
            }
            CutEnd::Edge(e, h) => {
                for k in walk(from, e) {
                    s0.pts.push(self.pts[k]);
                    s0.kinds.push(self.kinds[k]);
                }
                s0.pts.push(h);
                s0.kinds.push(EdgeKind::Cut);
                s1.pts.push(h);
                s1.kinds.push(self.kinds[e]);
                for k in walk(e + 1, from) {
                    s1.pts.push(self.pts[k]);
                    s1.kinds.push(if k == from {
                        EdgeKind::Cut
                    } else {
                        self.kinds[k]
                    });
                }
            }
        }
        [s0, s1]
    }

    /// First crossing of the ray from vertex `i` along `d` with an edge not at `i`.
    fn ray_hit(&self, i: usize, d: Point, snap: f64) -> Option<CutEnd> {
        let n = self.len();
        let v = self.pts[i];
        let mut best: Option<(f64, usize, f64)> = None;
        for k in 0..n {
            if k == i || (k + 1) % n == i {
                continue;
            }
            let (p, q) = (self.pts[k], self.at(k + 1));
            let e = q.sub(p);
            let den = d.cross(e);
            if den.abs() <= 1e-12 * e.norm() {
                continue;
            }
            let t = p.sub(v).cross(e) / den;
            let s = p.sub(v).cross(d) / den;
            if t > snap && (-1e-12..=1.0 + 1e-12).contains(&s) && best.is_none_or(|b| t < b.0) {
                best = Some((t, k, s));
            }
        }
        let (t, k, _) = best?;
        let h = [v[0] + t * d[0], v[1] + t * d[1]];
        if h.dist(self.pts[k]) <= snap {
            Some(CutEnd::Vertex(k))
        } else if h.dist(self.at(k + 1)) <= snap {
            Some(CutEnd::Vertex((k + 1) % n))
        } else if self.kinds[k].cut() {
            None // (a T-junction on a cut would break the shared-edge tree)
        } else {
            Some(CutEnd::Edge(k, h))
        }
    }

    /// The cut `from -> to` if it is valid (inside, resolving the reflex vertex `from`, no
    /// slivers), with its length, quality and the side that hangs from the other.
    fn judge(&self, from: usize, to: CutEnd, on_wall: &dyn Fn(Point) -> bool) -> Option<CutChoice> {
        let n = self.len();
        let (a, v, b) = (self.at(from + n - 1), self.pts[from], self.at(from + 1));
        let (t, tp, tn, skip) = match to {
            CutEnd::Vertex(j) => {
                if j == from || j == (from + 1) % n || (j + 1) % n == from {
                    return None;
                }
                (
                    self.pts[j],
                    self.at(j + n - 1),
                    self.at(j + 1),
                    [j, (j + n - 1) % n],
                )
            }
            CutEnd::Edge(k, h) => (h, self.pts[k], self.at(k + 1), [k, k]),
        };
        let len = v.dist(t);
        if len.is_nan() || len <= 0.0 {
            return None;
        }
        // angles at `from` and at the far end, on side 0 (from forward to the end) and side 1
        let alpha = interior_angle(a, v, b);
        let on_side0 = ccw_angle(b.sub(v), t.sub(v));
        let at_v = [on_side0, alpha - on_side0];
        let at_t = [interior_angle(tp, t, v), interior_angle(v, t, tn)];
        let tol = 1e-7;
        let sliver = 0.05;
        if at_v.iter().chain(&at_t).any(|&x| x < sliver)
            || at_v.iter().any(|&x| x > std::f64::consts::PI + tol)
            || at_t[0] + at_t[1] > std::f64::consts::TAU - sliver
        {
            return None;
        }
        if let CutEnd::Vertex(_) = to {
            // inside the interior angle at the far end too
            let beta = interior_angle(tp, t, tn);
            if (at_t[0] + at_t[1] - beta).abs() > 1e-6 {
                return None;
            }
        }
        for k in 0..n {
            if k == from || (k + 1) % n == from || skip.contains(&k) {
                continue;
            }
            if segments_intersect(v, t, self.pts[k], self.at(k + 1)) {
                return None;
            }
        }
        let sides = self.split(from, to);
        let anchored: Vec<bool> = sides
            .iter()
            .map(|s| s.kinds[..s.len() - 1].iter().any(|k| k.anchor()))
            .collect();
        let worst = |side: usize, ends: &[(Point, [f64; 2])]| {
            ends.iter().map(|(_, ang)| ang[side]).fold(0.0f64, f64::max)
        };
        let ends = [(v, at_v), (t, at_t)];
        let (child, quality) = match (anchored[0], anchored[1]) {
            (true, true) => {
                // both sides reach ∂W: the one merged first must not leave a flat angle at the
                // cut's free end(s)
                let free: Vec<(Point, [f64; 2])> =
                    ends.iter().copied().filter(|(p, _)| !on_wall(*p)).collect();
                let q = (0..2)
                    .map(|s| std::f64::consts::PI - worst(s, &free))
                    .fold(f64::NEG_INFINITY, f64::max);
                (None, q)
            }
            (a0, a1) => {
                // the side away from the anchor (the smaller one if neither has one)
                let c = usize::from(
                    a0 || (!a1 && signed_area(&sides[0].pts) >= signed_area(&sides[1].pts)),
                );
                let q = if ends.iter().any(|(p, _)| on_wall(*p)) {
                    -1.0 // the purged side would touch ∂W at a point
                } else {
                    std::f64::consts::PI - worst(c, &ends)
                };
                (Some(c), q)
            }
        };
        Some(CutChoice {
            from,
            to,
            len,
            quality,
            child,
        })
    }

    /// The best cut from a reflex vertex: among those that leave well-conditioned purges the
    /// shortest, else the best conditioned.
    fn best_cut(&self, on_wall: &dyn Fn(Point) -> bool, snap: f64) -> Option<CutChoice> {
        let n = self.len();
        let mut best: Option<CutChoice> = None;
        let better =
            |c: &CutChoice, b: &CutChoice| match (c.quality >= GOOD_PURGE, b.quality >= GOOD_PURGE)
            {
                (true, true) => c.len < b.len,
                (true, false) => true,
                (false, true) => false,
                (false, false) => c.quality > b.quality,
            };
        for i in (0..n).filter(|&i| self.reflex(i)) {
            let (a, v, b) = (self.at(i + n - 1), self.pts[i], self.at(i + 1));
            let mut ends: Vec<CutEnd> = [v.sub(a).unit(), v.sub(b).unit()]
                .iter()
                .filter_map(|d| self.ray_hit(i, *d, snap))
                .collect();
            if n <= 120 {
                ends.extend((0..n).map(CutEnd::Vertex));
            }
            for to in ends {
                if let Some(c) = self.judge(i, to, on_wall) {
                    if best.as_ref().is_none_or(|b| better(&c, b)) {
                        best = Some(c);
                    }
                }
            }
        }
        best
    }
}

/// Splits a simple counter-clockwise obstacle ring into convex pieces (collinear vertices kept)
/// by cuts from its reflex vertices (edge extensions and diagonals, each resolving its reflex
/// vertex), chosen so that every piece can be purged toward the rest with wide free wedges at
/// the ends of its shared edge: the shortest cut whose purged side (the one away from `∂W`, or
/// the smaller one for an obstacle off `∂W`) has angles at least [`GOOD_PURGE`] below `π` at both
/// ends, else the best conditioned one. `None` if no valid cut is found (the caller then falls
/// back on Hertel-Mehlhorn).
pub fn purge_pieces(
    ring: &[Point],
    wplanes: &[HalfPlane],
    tol_wall: f64,
) -> Option<Vec<Vec<Point>>> {
    let n = ring.len();
    if n < 3 {
        return None;
    }
    let on_wall = |p: Point| wplanes.iter().any(|h| h.value(p).abs() <= tol_wall);
    let kinds = (0..n)
        .map(|i| {
            if wall_side(ring[i], ring[(i + 1) % n], wplanes, tol_wall).is_some() {
                EdgeKind::Wall
            } else {
                EdgeKind::Free
            }
        })
        .collect();
    let (lo, hi) = bounding_box(ring);
    let snap = 1e-9 * (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-300);
    let mut todo = vec![SubPolygon {
        pts: ring.to_vec(),
        kinds,
    }];
    let mut out = Vec::new();
    let mut cuts = 0;
    while let Some(s) = todo.pop() {
        if (0..s.len()).all(|i| !s.reflex(i)) {
            out.push(s.pts);
            continue;
        }
        cuts += 1;
        if cuts > 4 * n + 16 {
            return None;
        }
        let c = s.best_cut(&on_wall, snap)?;
        let mut sides = s.split(c.from, c.to);
        if let Some(k) = c.child {
            let last = sides[k].len() - 1;
            sides[k].kinds[last] = EdgeKind::Root;
        }
        if sides
            .iter()
            .any(|s| s.len() < 3 || signed_area(&s.pts) <= 0.0)
        {
            return None;
        }
        todo.extend(sides);
    }
    Some(out)
}

/// How well conditioned the purge of piece `points` is (see [`GOOD_PURGE`]): `π` minus its
/// largest angle at the ends (off `∂W`) of edge `k`.
pub fn purge_quality(points: &[Point], k: usize, on_wall: &dyn Fn(Point) -> bool) -> f64 {
    let n = points.len();
    let at = |i: usize| points[i % n];
    [k, k + 1]
        .iter()
        .filter(|&&i| !on_wall(at(i)))
        .map(|&i| std::f64::consts::PI - interior_angle(at(i + n - 1), at(i), at(i + 1)))
        .fold(std::f64::consts::PI, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pieces_cover_polygon() {
        let u = Polygon::new(vec![
            [0.0, 0.0],
            [3.0, 0.0],
            [3.0, 3.0],
            [2.0, 3.0],
            [2.0, 1.0],
            [1.0, 1.0],
            [1.0, 3.0],
            [0.0, 3.0],
        ])
        .unwrap();
        let pieces = convex_pieces(&u);
        assert!(pieces.len() >= 3 && pieces.len() <= 6, "{}", pieces.len());
        let total: f64 = pieces.iter().map(|p| signed_area(p)).sum();
        assert!((total - u.area()).abs() < 1e-12);
        assert!(pieces.iter().all(|p| is_convex_ccw(p)));
        // convex with a collinear vertex: one piece, collinear vertex dropped
        let r = Polygon::new(vec![[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [2.0, 1.0]]).unwrap();
        assert_eq!(
            convex_pieces(&r),
            vec![vec![[0.0, 0.0], [2.0, 0.0], [2.0, 1.0]]]
        );
        // an invalid literal (bow-tie) becomes its hull
        let bow = Polygon {
            points: vec![[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]],
        };
        assert_eq!(convex_pieces(&bow).len(), 1);
        assert!((signed_area(&convex_pieces(&bow)[0]) - 1.0).abs() < 1e-12);
    }
}
