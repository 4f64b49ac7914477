//! Property tests of the geometry kernel (proptest, a bounded number of cases each): offsets
//! are conservative, point location agrees with a brute-force ray-crossing count, and convex
//! decompositions cover their polygon exactly (no gap, no overlap, no spill).

use c3c::geometry::decompose::{convex_pieces, is_convex_ccw};
use c3c::geometry::offset::{grow_convex, FREESPACE_ARC_STEP};
use c3c::geometry::predicates::{
    locate_in_ring, point_segment_distance, ring_edges, signed_area, Location,
};
use c3c::geometry::{hull::convex_hull, Polygon};
use proptest::prelude::*;

/// A star-shaped ring around the origin (radii per angle step), valid or not.
fn star(radii: &[f64]) -> Vec<[f64; 2]> {
    let n = radii.len();
    radii
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            [r * a.cos(), r * a.sin()]
        })
        .collect()
}

fn boundary_distance(p: [f64; 2], ring: &[[f64; 2]]) -> f64 {
    ring_edges(ring)
        .map(|(a, b)| point_segment_distance(p, a, b))
        .fold(f64::INFINITY, f64::min)
}

/// Inside by the even-odd count of crossings of the ray from `p` to +x (a different algorithm
/// from the winding number of `locate_in_ring`; both agree on simple polygons).
fn brute_inside(p: [f64; 2], ring: &[[f64; 2]]) -> bool {
    let mut inside = false;
    for (a, b) in ring_edges(ring) {
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if x > p[0] {
                inside = !inside;
            }
        }
    }
    inside
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Every point within `r` of a convex piece is inside `grow_convex(piece, r)`.
    #[test]
    fn offsets_are_conservative(
        pts in prop::collection::vec((-5.0f64..5.0, -5.0f64..5.0), 3..12),
        r in 0.0f64..2.0,
        dirs in prop::collection::vec(0.0f64..std::f64::consts::TAU, 16),
    ) {
        let pts: Vec<[f64; 2]> = pts.into_iter().map(|(x, y)| [x, y]).collect();
        let piece = convex_hull(&pts);
        prop_assume!(piece.len() >= 3 && signed_area(&piece) > 1e-6);
        let grown = grow_convex(&piece, r, FREESPACE_ARC_STEP);
        for v in &piece {
            for a in &dirs {
                let q = [v[0] + r * a.cos(), v[1] + r * a.sin()];
                prop_assert!(
                    locate_in_ring(q, &grown) != Location::Outside
                        || boundary_distance(q, &grown) < 1e-9,
                    "{q:?} is within {r} of the piece but outside its offset"
                );
            }
        }
    }

    /// The winding-number point location agrees with a ray-crossing count away from the
    /// boundary, and says `Boundary` on the vertices.
    #[test]
    fn point_location_agrees_with_brute_force(
        radii in prop::collection::vec(0.5f64..4.0, 3..24),
        probes in prop::collection::vec((-5.0f64..5.0, -5.0f64..5.0), 32),
    ) {
        let Ok(poly) = Polygon::new(star(&radii)) else { return Ok(()); };
        let ring = &poly.points;
        for (x, y) in probes {
            let p = [x, y];
            if boundary_distance(p, ring) < 1e-9 {
                continue;
            }
            let loc = locate_in_ring(p, ring);
            prop_assert_eq!(loc == Location::Inside, brute_inside(p, ring), "{:?}", p);
            prop_assert!(loc != Location::Boundary);
        }
        for v in ring {
            prop_assert_eq!(locate_in_ring(*v, ring), Location::Boundary);
        }
    }

    /// The convex pieces of a polygon are convex, their areas sum to its area, and a point is
    /// in the polygon exactly when it is in a piece (away from the boundaries).
    #[test]
    fn decompositions_cover_their_polygon(
        radii in prop::collection::vec(0.5f64..4.0, 3..24),
        probes in prop::collection::vec((-5.0f64..5.0, -5.0f64..5.0), 32),
    ) {
        let Ok(poly) = Polygon::new(star(&radii)) else { return Ok(()); };
        let pieces = convex_pieces(&poly);
        let area: f64 = pieces.iter().map(|p| signed_area(p).abs()).sum();
        prop_assert!((area - poly.area()).abs() <= 1e-9 * poly.area().max(1.0),
            "pieces cover {area}, the polygon {}", poly.area());
        for p in &pieces {
            prop_assert!(p.len() < 3 || is_convex_ccw(p), "a piece is not convex: {p:?}");
        }
        for (x, y) in probes {
            let q = [x, y];
            let near = boundary_distance(q, &poly.points) < 1e-7
                || pieces.iter().any(|p| boundary_distance(q, p) < 1e-7);
            if near {
                continue;
            }
            let in_poly = locate_in_ring(q, &poly.points) == Location::Inside;
            let in_piece = pieces.iter().any(|p| locate_in_ring(q, p) == Location::Inside);
            prop_assert_eq!(in_poly, in_piece, "{:?}", q);
        }
    }
}
