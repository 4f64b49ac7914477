//! Convex decompositions of polygons: [`convex_pieces`] (ear clipping merged by
//! Hertel-Mehlhorn), shared by the freespace (global) and sweep (local) contracts, and the
//! diffeomorphism's alternative to its purge-aware decomposition.

use super::hull::{convex_hull, drop_collinear};
use super::polygon::{Point, Polygon};
use super::predicates::signed_area;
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
