//! Convex pieces of polygons and conservative Minkowski sums of convex pieces with a disk.
//! Shared by the freespace (global) and sweep (local) contracts.

use super::polygon::{cross, dist, dot, finite, signed_area, sub, Point, Polygon, MAX_COORD};
use geo::TriangulateEarcut;

/// Largest angle one straight piece of an approximated arc may span. The pieces are tangent to
/// the arc (circumscribed), so the approximation only ever errs outwards, by at most
/// `r * (1 / cos(MAX_ARC_STEP / 2) - 1)` (0.5% of `r`) at the corners.
pub const MAX_ARC_STEP: f64 = std::f64::consts::PI / 16.0;

/// Convex hull (counter-clockwise, no collinear vertices) of the given points that are finite
/// and within [`MAX_COORD`]; the others are ignored. It has
/// 0, 1 or 2 points when the input has that few distinct points or is collinear.
pub fn convex_hull(points: &[Point]) -> Vec<Point> {
    let mut pts: Vec<Point> = points
        .iter()
        .copied()
        .filter(|p| finite(*p) && p[0].abs() <= MAX_COORD && p[1].abs() <= MAX_COORD)
        .collect();
    pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let mut hull: Vec<Point> = Vec::with_capacity(2 * pts.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &Point>> = if pass == 0 {
            Box::new(pts.iter())
        } else {
            Box::new(pts.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2 {
                let (a, b) = (hull[hull.len() - 2], hull[hull.len() - 1]);
                if cross(sub(b, a), sub(p, a)) <= 0.0 {
                    hull.pop();
                } else {
                    break;
                }
            }
            hull.push(p);
        }
        hull.pop(); // the last point starts the other chain
    }
    hull
}

/// Drops vertices where the ring goes straight on (within a relative 1e-12).
fn drop_collinear(points: &[Point]) -> Vec<Point> {
    let n = points.len();
    let out: Vec<Point> = (0..n)
        .filter(|&i| {
            let (p, v, q) = (points[(i + n - 1) % n], points[i], points[(i + 1) % n]);
            let (e1, e2) = (sub(v, p), sub(q, v));
            let scale = dot(e1, e1).sqrt() * dot(e2, e2).sqrt();
            cross(e1, e2).abs() > 1e-12 * scale || dot(e1, e2) < 0.0
        })
        .map(|i| points[i])
        .collect();
    if out.len() >= 3 {
        out
    } else {
        points.to_vec()
    }
}

fn is_convex_ccw(points: &[Point]) -> bool {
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

/// A convex counter-clockwise polygon containing `piece ⊕ disk(r)` (the Minkowski sum), tight
/// along the offset edges and circumscribing the round corners (steps of at most
/// [`MAX_ARC_STEP`]). `piece` is a convex CCW polygon, a segment (2 points: the result is a
/// stadium) or a point (1 point: a circumscribing polygon of the disk). `r` must be `>= 0`.
pub fn grow_convex(piece: &[Point], r: f64) -> Vec<Point> {
    let n = piece.len();
    let r = r.max(0.0);
    if n == 0 {
        return vec![];
    }
    if n == 1 {
        let k = (2.0 * std::f64::consts::PI / MAX_ARC_STEP).ceil() as usize;
        return Polygon::circumscribing_disk(piece[0], r, k).points;
    }
    // Outward unit normal of edge i (piece[i] -> piece[i+1]).
    let normals: Vec<Point> = (0..n)
        .map(|i| {
            let e = sub(piece[(i + 1) % n], piece[i]);
            let len = dot(e, e).sqrt();
            if len > 0.0 {
                [e[1] / len, -e[0] / len]
            } else {
                [0.0, 0.0]
            }
        })
        .collect();
    let mut out: Vec<Point> = Vec::with_capacity(n * 12);
    let mut push = |p: Point| {
        if out.last().is_none_or(|q| dist(*q, p) > 1e-12) {
            out.push(p);
        }
    };
    for i in 0..n {
        let v = piece[i];
        let (np, nn) = (normals[(i + n - 1) % n], normals[i]);
        let turn = if n == 2 {
            std::f64::consts::PI
        } else {
            cross(np, nn).atan2(dot(np, nn)).max(0.0)
        };
        push([v[0] + r * np[0], v[1] + r * np[1]]);
        if turn > 1e-12 {
            let k = (turn / MAX_ARC_STEP).ceil().max(1.0);
            let step = turn / k;
            let big = r / (0.5 * step).cos();
            let a0 = np[1].atan2(np[0]);
            for j in 0..k as usize {
                let (s, c) = (a0 + (j as f64 + 0.5) * step).sin_cos();
                push([v[0] + big * c, v[1] + big * s]);
            }
            push([v[0] + r * nn[0], v[1] + r * nn[1]]);
        }
    }
    if out.len() >= 2 && dist(out[0], out[out.len() - 1]) <= 1e-12 {
        out.pop();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::polygon::{disk_inside_polygon, point_segment_distance};

    #[test]
    fn hull() {
        let h = convex_hull(&[
            [0.0, 0.0],
            [1.0, 0.0],
            [0.5, 0.5],
            [1.0, 1.0],
            [0.0, 1.0],
            [0.5, 0.0],
            [f64::NAN, 3.0],
        ]);
        assert_eq!(h, vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]);
        assert_eq!(convex_hull(&[[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]).len(), 2);
        assert_eq!(convex_hull(&[[1.0, 1.0], [1.0, 1.0]]).len(), 1);
        assert!(convex_hull(&[]).is_empty());
    }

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

    #[test]
    fn grown_piece_is_conservative_and_tight() {
        let tri = vec![[0.0, 0.0], [2.0, 0.0], [0.5, 1.0]];
        let r = 0.3;
        let g = Polygon {
            points: grow_convex(&tri, r),
        };
        assert!(g.is_convex() && signed_area(&g.points) > 0.0);
        let t = Polygon {
            points: tri.clone(),
        };
        // every boundary point of the grown shape is at least r from the triangle, and at most
        // r / cos(step / 2)
        let max_ratio = 1.0 / (0.5 * MAX_ARC_STEP).cos() + 1e-9;
        for (i, p) in g.points.iter().enumerate() {
            let q = g.points[(i + 1) % g.points.len()];
            for k in 0..=20 {
                let s = k as f64 / 20.0;
                let x = [p[0] + s * (q[0] - p[0]), p[1] + s * (q[1] - p[1])];
                let d = t.distance_to_point(x);
                assert!(d >= r - 1e-12, "{d}");
                assert!(d <= r * max_ratio, "{d}");
            }
        }
        // stadium around a segment
        let st = Polygon {
            points: grow_convex(&[[0.0, 0.0], [1.0, 0.0]], 0.5),
        };
        for k in 0..100 {
            let x = [-1.0 + 3.0 * k as f64 / 100.0, 0.0];
            let inside = st.contains_point(x);
            assert_eq!(
                inside,
                point_segment_distance(x, [0.0, 0.0], [1.0, 0.0]) <= 0.5,
                "{x:?}"
            );
        }
        assert!(disk_inside_polygon([1.0, 0.0], 0.5, &st));
        // a point
        assert!(disk_inside_polygon(
            [2.0, 2.0],
            0.5,
            &Polygon {
                points: grow_convex(&[[2.0, 2.0]], 0.5)
            }
        ));
    }
}
