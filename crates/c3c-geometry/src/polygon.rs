//! Simple polygons (open counter-clockwise rings), their validation, and the tolerant
//! containment / clearance predicates used by the planner.
//!
//! Tolerance conventions (see [`TOUCH_TOL`]):
//! * *protrusion* of a shape out of a region may be at most `TOUCH_TOL`;
//! * *penetration* of a shape into another may be at most `TOUCH_TOL`.
//!
//! So touching is always allowed, and numerical noise below the tolerance never flips a result.

use super::clip::clip_half_plane;
use super::hull::convex_hull;
use super::pose::Pose;
use super::predicates::{
    locate_in_ring, orient, point_segment_distance, ring_edges, segment_segment_distance,
    segments_intersect, signed_area, Location, Orientation,
};
pub use super::vector::Point;
use super::vector::{bounding_box, Vec2};
use geo::{Area, BooleanOps, Buffer};

/// Tolerance of all predicates: touching is allowed, penetration (or protrusion) deeper than
/// this is not.
pub const TOUCH_TOL: f64 = 1e-6;

/// Two vertices closer than this are the same vertex; two non-adjacent edges closer than this
/// touch.
pub const VERTEX_EPS: f64 = 1e-10;
/// Rings with an absolute area below this are degenerate.
pub const MIN_AREA: f64 = 1e-9;
/// Coordinates larger than this in magnitude are rejected (they would overflow the predicates).
pub const MAX_COORD: f64 = 1e9;

/// Why a ring is not a valid simple polygon. Indices refer to the ring as given (after dropping a
/// repeated closing vertex); edge `i` runs from `points[i]` to `points[i + 1]` (cyclically).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PolygonError {
    /// A coordinate is NaN or infinite.
    #[error("vertex {index} has a non-finite coordinate")]
    NonFinite {
        /// Index of the offending vertex.
        index: usize,
    },
    /// A coordinate is larger than [`MAX_COORD`] in magnitude.
    #[error("vertex {index} has a coordinate larger than {MAX_COORD:e} in magnitude")]
    OutOfRange {
        /// Index of the offending vertex.
        index: usize,
    },
    /// More than [`MAX_VERTICES`] vertices.
    #[error("a polygon may have at most {max} vertices, got {count}")]
    TooManyVertices {
        /// Number of vertices given.
        count: usize,
        /// [`MAX_VERTICES`].
        max: usize,
    },
    /// Fewer than 3 distinct vertices.
    #[error("a polygon needs at least 3 vertices, got {count}")]
    TooFewVertices {
        /// Number of vertices after dropping a repeated closing vertex.
        count: usize,
    },
    /// Two vertices coincide (consecutive or not).
    #[error("vertices {first} and {second} coincide")]
    RepeatedVertex {
        /// Index of the first of the two vertices.
        first: usize,
        /// Index of the second of the two vertices.
        second: usize,
    },
    /// The ring encloses (almost) no area, e.g. all vertices are collinear.
    #[error(
        "the polygon is degenerate: area {area:e} is below {MIN_AREA:e} (collinear vertices?)"
    )]
    ZeroArea {
        /// Absolute area of the ring.
        area: f64,
    },
    /// Two edges cross, touch, or overlap (including an edge folding back on its neighbour).
    #[error("edges {edge_a} and {edge_b} intersect")]
    SelfIntersecting {
        /// The lower edge index.
        edge_a: usize,
        /// The higher edge index.
        edge_b: usize,
    },
}

/// A simple polygon as an open ring (first vertex not repeated), counter-clockwise.
///
/// [`Polygon::new`] guarantees these invariants; a value built with a struct literal is trusted
/// as given, and every function here stays panic-free (if not meaningful) on rings that break them.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Polygon {
    /// The vertices, counter-clockwise, without a repeated closing vertex.
    pub points: Vec<Point>,
}

/// Most vertices a polygon may have ([`Polygon::new`] rejects more): validation is
/// `O(n log n + k)` for `k` pairs of edges whose boxes overlap, and every consumer (the boolean
/// operations, the decompositions, the diffeomorphism) grows at least linearly with `n`.
pub const MAX_VERTICES: usize = 100_000;

/// The first pair `(i, j)`, `i < j` in lexicographic order, of vertices closer than
/// [`VERTEX_EPS`]: a sweep over the vertices sorted by `x` (only pairs within `VERTEX_EPS` in
/// `x` are compared).
fn repeated_vertex(points: &[Point]) -> Option<(usize, usize)> {
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| points[a][0].total_cmp(&points[b][0]));
    let window = 2.0 * VERTEX_EPS;
    let mut best: Option<(usize, usize)> = None;
    for (k, &i) in order.iter().enumerate() {
        for &j in &order[k + 1..] {
            if points[j][0] - points[i][0] > window {
                break;
            }
            if points[i].dist(points[j]) <= VERTEX_EPS {
                let pair = (i.min(j), i.max(j));
                best = Some(best.map_or(pair, |b| b.min(pair)));
            }
        }
    }
    best
}

/// Whether edges `i < j` of the ring intersect in a way a simple polygon forbids: adjacent
/// edges that fold back onto each other, or non-adjacent edges closer than [`VERTEX_EPS`].
fn edges_clash(points: &[Point], i: usize, j: usize) -> bool {
    let n = points.len();
    let edge = |i: usize| (points[i], points[(i + 1) % n]);
    let (a, b) = edge(i);
    let (c, d) = edge(j);
    if j == i + 1 || (i == 0 && j == n - 1) {
        // Adjacent edges share a vertex `v`; they overlap iff they fold back onto each
        // other (collinear, with the far ends on the same side of `v`).
        let (p, v, q) = if j == i + 1 { (a, b, d) } else { (b, a, c) };
        orient(p, v, q) == Orientation::Collinear && p.sub(v).dot(q.sub(v)) > 0.0
    } else {
        segment_segment_distance(a, b, c, d) <= VERTEX_EPS
    }
}

/// The first pair of clashing edges (see [`edges_clash`]) in lexicographic order. Broad phase:
/// a sweep over the edges' bounding boxes (grown by twice [`VERTEX_EPS`]) sorted by their lower
/// `x`; only pairs whose boxes overlap reach the exact test.
fn self_intersection(points: &[Point]) -> Option<(usize, usize)> {
    let n = points.len();
    let pad = 2.0 * VERTEX_EPS;
    let boxes: Vec<(Point, Point)> = (0..n)
        .map(|i| {
            let (a, b) = (points[i], points[(i + 1) % n]);
            (
                [a[0].min(b[0]) - pad, a[1].min(b[1]) - pad],
                [a[0].max(b[0]) + pad, a[1].max(b[1]) + pad],
            )
        })
        .collect();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| boxes[a].0[0].total_cmp(&boxes[b].0[0]));
    let mut active: Vec<usize> = Vec::new();
    let mut best: Option<(usize, usize)> = None;
    for &e in &order {
        let (lo, hi) = boxes[e];
        active.retain(|&o| boxes[o].1[0] >= lo[0]);
        for &o in &active {
            let (olo, ohi) = boxes[o];
            if olo[1] > hi[1] || lo[1] > ohi[1] {
                continue;
            }
            let pair = (e.min(o), e.max(o));
            if best.is_some_and(|b| b <= pair) {
                continue;
            }
            if edges_clash(points, pair.0, pair.1) {
                best = Some(pair);
            }
        }
        active.push(e);
    }
    best
}

fn validation_error(points: &[Point]) -> Option<PolygonError> {
    if let Some((first, second)) = repeated_vertex(points) {
        return Some(PolygonError::RepeatedVertex { first, second });
    }
    // Collinear (or nearly) rings: report the degeneracy, not the folds it implies.
    let hull_area = signed_area(&convex_hull(points));
    if hull_area < MIN_AREA {
        return Some(PolygonError::ZeroArea {
            area: signed_area(points).abs(),
        });
    }
    if let Some((edge_a, edge_b)) = self_intersection(points) {
        return Some(PolygonError::SelfIntersecting { edge_a, edge_b });
    }
    let area = signed_area(points).abs();
    if area < MIN_AREA {
        return Some(PolygonError::ZeroArea { area });
    }
    None
}

impl Polygon {
    /// Validates a user-given ring (either orientation; a repeated closing vertex is accepted and
    /// dropped) and returns it counter-clockwise.
    ///
    /// Degenerate rings (area below [`MIN_AREA`], all vertices collinear, coinciding vertices,
    /// fewer than 3 vertices, NaN/inf or huge coordinates) and self-intersecting rings (crossing,
    /// touching or folded-back edges) are errors. Never panics, whatever the input. Collinear
    /// vertices in the middle of a straight edge are allowed and kept.
    pub fn new(points: Vec<Point>) -> Result<Polygon, PolygonError> {
        let mut points = points;
        if points.len() > MAX_VERTICES + 1 {
            return Err(PolygonError::TooManyVertices {
                count: points.len(),
                max: MAX_VERTICES,
            });
        }
        for (index, p) in points.iter().enumerate() {
            if !p.is_finite() {
                return Err(PolygonError::NonFinite { index });
            }
            if p[0].abs() > MAX_COORD || p[1].abs() > MAX_COORD {
                return Err(PolygonError::OutOfRange { index });
            }
        }
        if points.len() >= 2 && points[0].dist(points[points.len() - 1]) <= VERTEX_EPS {
            points.pop();
        }
        if points.len() > MAX_VERTICES {
            return Err(PolygonError::TooManyVertices {
                count: points.len(),
                max: MAX_VERTICES,
            });
        }
        if points.len() < 3 {
            return Err(PolygonError::TooFewVertices {
                count: points.len(),
            });
        }
        if let Some(e) = validation_error(&points) {
            return Err(e);
        }
        if signed_area(&points) < 0.0 {
            points.reverse();
        }
        Ok(Polygon { points })
    }

    /// Axis-aligned rectangle of the given width (x) and height (y), centred at the origin.
    /// Signs are ignored.
    pub fn rectangle(width: f64, height: f64) -> Polygon {
        let (w, h) = (0.5 * width.abs(), 0.5 * height.abs());
        Polygon {
            points: vec![[-w, -h], [w, -h], [w, h], [-w, h]],
        }
    }

    /// Regular `n`-gon that circumscribes the disk `(center, radius)`: the disk lies inside it
    /// (its apothem is `radius`, plus a relative 1e-12 against rounding). `n` below 3 is taken
    /// as 3; the sign of `radius` is ignored.
    pub fn circumscribing_disk(center: Point, radius: f64, n: usize) -> Polygon {
        let n = n.max(3);
        let step = 2.0 * std::f64::consts::PI / n as f64;
        let big = radius.abs() / (0.5 * step).cos() * (1.0 + 1e-12);
        let points = (0..n)
            .map(|k| {
                let (s, c) = (k as f64 * step).sin_cos();
                [center[0] + big * c, center[1] + big * s]
            })
            .collect();
        Polygon { points }
    }

    /// The polygon moved by `pose` (rotated about the origin, then translated).
    pub fn transformed(&self, pose: &Pose) -> Polygon {
        // `Pose::apply`'s arithmetic, with the rotation's sine and cosine taken once.
        let (s, c) = pose.theta.sin_cos();
        Polygon {
            points: self
                .points
                .iter()
                .map(|p| [pose.x + c * p[0] - s * p[1], pose.y + s * p[0] + c * p[1]])
                .collect(),
        }
    }

    /// Enclosed area (non-negative whatever the orientation).
    pub fn area(&self) -> f64 {
        signed_area(&self.points).abs()
    }

    /// Area centroid; the vertex average for a degenerate ring, `[0, 0]` for an empty one.
    pub fn centroid(&self) -> Point {
        let n = self.points.len();
        if n == 0 {
            return [0.0, 0.0];
        }
        let a = signed_area(&self.points);
        if a.abs() < 1e-300 {
            let sx: f64 = self.points.iter().map(|p| p[0]).sum();
            let sy: f64 = self.points.iter().map(|p| p[1]).sum();
            return [sx / n as f64, sy / n as f64];
        }
        let o = self.points[0];
        let (mut cx, mut cy) = (0.0, 0.0);
        for (p, q) in ring_edges(&self.points) {
            let (p, q) = (p.sub(o), q.sub(o));
            let w = p.cross(q);
            cx += (p[0] + q[0]) * w;
            cy += (p[1] + q[1]) * w;
        }
        [o[0] + cx / (6.0 * a), o[1] + cy / (6.0 * a)]
    }

    /// True if every turn goes the same way (collinear vertices allowed). Assumes a simple ring.
    pub fn is_convex(&self) -> bool {
        let n = self.points.len();
        if n < 3 {
            return false;
        }
        let sign = signed_area(&self.points).signum();
        (0..n).all(|i| {
            let p = self.points[(i + n - 1) % n];
            let v = self.points[i];
            let q = self.points[(i + 1) % n];
            let (e1, e2) = (v.sub(p), q.sub(v));
            let scale = e1.dot(e1).sqrt() * e2.dot(e2).sqrt();
            sign * e1.cross(e2) >= -1e-12 * scale
        })
    }

    /// Axis-aligned bounding box `(min, max)`; `([0, 0], [0, 0])` for an empty ring.
    pub fn bounding_box(&self) -> (Point, Point) {
        bounding_box(&self.points)
    }

    /// Radius of the smallest disk centred at `center` that contains the polygon (its farthest
    /// vertex); 0 for an empty ring.
    pub fn circumradius_about(&self, center: Point) -> f64 {
        self.points
            .iter()
            .map(|p| p.dist(center))
            .fold(0.0, f64::max)
    }

    /// Point-in-polygon test for the closed polygon (boundary points count), exact; see
    /// [`super::predicates`] for the boundary rule.
    pub fn contains_point(&self, p: Point) -> bool {
        locate_in_ring(p, &self.points) != Location::Outside
    }

    /// Distance from `p` to the boundary ring (inside or outside); infinite for an empty ring.
    pub fn boundary_distance(&self, p: Point) -> f64 {
        ring_edges(&self.points)
            .map(|(a, b)| point_segment_distance(p, a, b))
            .fold(f64::INFINITY, f64::min)
    }

    /// Distance from `p` to the polygon: 0 inside or on the boundary.
    pub fn distance_to_point(&self, p: Point) -> f64 {
        if self.contains_point(p) {
            0.0
        } else {
            self.boundary_distance(p)
        }
    }

    /// Signed distance from `p`: negative inside (minus the distance to the boundary), positive
    /// outside, 0 on the boundary.
    pub fn signed_distance(&self, p: Point) -> f64 {
        let d = self.boundary_distance(p);
        if self.contains_point(p) {
            -d
        } else {
            d
        }
    }

    /// The polygon as a `geo` polygon (closed ring, no holes).
    pub fn to_geo(&self) -> geo::Polygon<f64> {
        let ring: Vec<geo::Coord<f64>> = self
            .points
            .iter()
            .map(|p| geo::Coord { x: p[0], y: p[1] })
            .collect();
        geo::Polygon::new(geo::LineString::new(ring), vec![])
    }
}

/// True iff the disk `(center, radius)` lies inside `poly`, protruding by at most [`TOUCH_TOL`].
pub fn disk_inside_polygon(center: Point, radius: f64, poly: &Polygon) -> bool {
    poly.signed_distance(center) + radius.max(0.0) <= TOUCH_TOL
}

/// True iff the disk `(center, radius)` penetrates `poly` by at most [`TOUCH_TOL`] (touching is
/// clear).
pub fn disk_clear_of_polygon(center: Point, radius: f64, poly: &Polygon) -> bool {
    poly.signed_distance(center) >= radius.max(0.0) - TOUCH_TOL
}

fn bboxes_overlap_by(a: &Polygon, b: &Polygon, t: f64) -> bool {
    let (alo, ahi) = a.bounding_box();
    let (blo, bhi) = b.bounding_box();
    (0..2).all(|k| ahi[k].min(bhi[k]) - alo[k].max(blo[k]) > t)
}

/// Every pair `(i, j)`, `i < j`, of closed boxes `(lo, hi)` that meet (a shared edge or corner
/// counts), sorted: the broad phase of pairwise tests over many bodies. A sweep over the boxes
/// sorted by their lower `x`, keeping those whose `x` range is still open; `O(n log n + m)` for
/// `m` pairs that meet in `x`. An inverted box (`lo > hi` on an axis) meets nothing.
pub fn meeting_boxes(boxes: &[(Point, Point)]) -> Vec<(usize, usize)> {
    let mut order: Vec<usize> = (0..boxes.len())
        .filter(|&i| (0..2).all(|k| boxes[i].0[k] <= boxes[i].1[k]))
        .collect();
    order.sort_by(|&a, &b| boxes[a].0[0].total_cmp(&boxes[b].0[0]).then(a.cmp(&b)));
    let mut active: Vec<usize> = Vec::new();
    let mut out = vec![];
    for &e in &order {
        let (lo, hi) = boxes[e];
        active.retain(|&o| boxes[o].1[0] >= lo[0]);
        for &o in &active {
            let (olo, ohi) = boxes[o];
            if olo[1] <= hi[1] && lo[1] <= ohi[1] {
                out.push((e.min(o), e.max(o)));
            }
        }
        active.push(e);
    }
    out.sort_unstable();
    out
}

/// True iff `inner` lies inside `outer`, protruding by at most [`TOUCH_TOL`] anywhere
/// (`inner ⊆ outer ⊕ disk(TOUCH_TOL)`). Exact for a convex `outer`; otherwise checked with
/// `geo`'s boolean operations.
pub fn polygon_inside_polygon(inner: &Polygon, outer: &Polygon) -> bool {
    if inner.points.is_empty() || outer.points.len() < 3 {
        return false;
    }
    if !inner
        .points
        .iter()
        .all(|p| outer.signed_distance(*p) <= TOUCH_TOL)
    {
        return false;
    }
    if outer.is_convex() || inner.points.len() < 3 {
        // A convex region (grown by the tolerance) contains the hull of points it contains.
        return outer.is_convex();
    }
    // Only validated rings reach geo (i_overlay panics on NaN).
    let (Ok(outer), Some(inner)) = (Polygon::new(outer.points.clone()), valid_or_hull(inner))
    else {
        return false;
    };
    let grown = outer.to_geo().buffer(TOUCH_TOL);
    inner.to_geo().difference(&grown).unsigned_area() <= 1e-13
}

/// The ring if it passes [`Polygon::new`]; otherwise the convex hull of its finite, in-range
/// points (a superset, the conservative stand-in for an obstacle), or `None` if that hull is
/// degenerate.
pub fn valid_or_hull(p: &Polygon) -> Option<Polygon> {
    Polygon::new(p.points.clone())
        .or_else(|_| Polygon::new(convex_hull(&p.points)))
        .ok()
}

/// True iff the interiors of `a` and `b` overlap by more than the tolerance: their intersection
/// contains a disk of diameter [`TOUCH_TOL`] (two squares overlapping in a strip are reported
/// iff the strip is wider than the tolerance). Exact for two convex polygons; otherwise checked
/// with `geo`'s boolean operations and an inward buffer.
pub fn polygons_overlap(a: &Polygon, b: &Polygon) -> bool {
    if a.points.len() < 3 || b.points.len() < 3 || !bboxes_overlap_by(a, b, TOUCH_TOL) {
        return false;
    }
    let half = 0.5 * TOUCH_TOL;
    if a.is_convex() && b.is_convex() {
        // (a ∩ b) eroded by h == (a eroded by h) ∩ (b eroded by h): clip by shifted edges.
        let mut region = a.points.clone();
        if signed_area(&region) < 0.0 {
            region.reverse();
        }
        for poly in [a, b] {
            let ccw = signed_area(&poly.points) >= 0.0;
            for (p, q) in ring_edges(&poly.points) {
                let (p, q) = if ccw { (p, q) } else { (q, p) };
                region = clip_half_plane(&region, p, q, half);
            }
        }
        return signed_area(&region) > 1e-18;
    }
    // Only validated rings reach geo (i_overlay panics on NaN); bad literals become hulls.
    let (Some(a), Some(b)) = (valid_or_hull(a), valid_or_hull(b)) else {
        return false;
    };
    let inter = a.to_geo().intersection(&b.to_geo());
    if inter.unsigned_area() <= 1e-18 {
        return false;
    }
    inter.buffer(-half).unsigned_area() > 1e-18
}

/// Distance between two closed polygons: 0 if they intersect (including containment), infinite
/// if either ring is empty.
pub fn polygon_distance(a: &Polygon, b: &Polygon) -> f64 {
    if a.points.is_empty() || b.points.is_empty() {
        return f64::INFINITY;
    }
    if a.contains_point(b.points[0]) || b.contains_point(a.points[0]) {
        return 0.0;
    }
    let finite = |p: &Polygon| {
        p.points
            .iter()
            .all(|v| v[0].is_finite() && v[1].is_finite())
    };
    if !(finite(a) && finite(b)) {
        return edge_pairs_distance(a, b);
    }
    // The same answer as every pair of edges (`edge_pairs_distance`), with less work: edges
    // meet only if their boxes do, and apart from that the distance of two edges is the least
    // of their ends' distances to the other edge, so the least over all pairs is the least of
    // every vertex's distance to every edge of the other polygon.
    let edge_box = |p: Point, q: Point| {
        (
            [p[0].min(q[0]), p[1].min(q[1])],
            [p[0].max(q[0]), p[1].max(q[1])],
        )
    };
    let meet =
        |x: (Point, Point), y: (Point, Point)| (0..2).all(|k| x.0[k] <= y.1[k] && y.0[k] <= x.1[k]);
    let whole = b.bounding_box();
    for (p, q) in ring_edges(&a.points) {
        let pq = edge_box(p, q);
        if !meet(pq, whole) {
            continue;
        }
        for (r, s) in ring_edges(&b.points) {
            if meet(pq, edge_box(r, s)) && segments_intersect(p, q, r, s) {
                return 0.0;
            }
        }
    }
    let mut best = f64::INFINITY;
    for (from, to) in [(a, b), (b, a)] {
        for v in &from.points {
            for (r, s) in ring_edges(&to.points) {
                best = best.min(point_segment_distance(*v, r, s));
            }
        }
    }
    best
}

/// [`polygon_distance`] over every pair of edges (also the oracle of its tests).
fn edge_pairs_distance(a: &Polygon, b: &Polygon) -> f64 {
    let mut best = f64::INFINITY;
    for (p, q) in ring_edges(&a.points) {
        for (r, s) in ring_edges(&b.points) {
            best = best.min(segment_segment_distance(p, q, r, s));
            if best == 0.0 {
                return 0.0;
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sq(x0: f64, y0: f64, s: f64) -> Polygon {
        Polygon::new(vec![[x0, y0], [x0 + s, y0], [x0 + s, y0 + s], [x0, y0 + s]]).unwrap()
    }

    #[test]
    fn validation_errors() {
        // bow-tie: edges 0 ([0,0]-[1,1]) and 2 ([1,0]-[0,1]) cross
        assert_eq!(
            Polygon::new(vec![[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]),
            Err(PolygonError::SelfIntersecting {
                edge_a: 0,
                edge_b: 2
            })
        );
        // all collinear
        assert!(matches!(
            Polygon::new(vec![[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]),
            Err(PolygonError::ZeroArea { area }) if area == 0.0
        ));
        // tiny area
        assert!(matches!(
            Polygon::new(vec![[0.0, 0.0], [1.0, 0.0], [0.5, 1e-10]]),
            Err(PolygonError::ZeroArea { .. })
        ));
        // repeated vertex (consecutive and not)
        assert_eq!(
            Polygon::new(vec![[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [0.0, 1.0]]),
            Err(PolygonError::RepeatedVertex {
                first: 1,
                second: 2
            })
        );
        assert_eq!(
            Polygon::new(vec![
                [0.0, 0.0],
                [2.0, 0.0],
                [1.0, 1.0],
                [2.0, 2.0],
                [0.0, 2.0],
                [1.0, 1.0]
            ]),
            Err(PolygonError::RepeatedVertex {
                first: 2,
                second: 5
            })
        );
        // two points, one, none
        assert_eq!(
            Polygon::new(vec![[0.0, 0.0], [1.0, 0.0]]),
            Err(PolygonError::TooFewVertices { count: 2 })
        );
        assert_eq!(
            Polygon::new(vec![]),
            Err(PolygonError::TooFewVertices { count: 0 })
        );
        // a closed triangle with its closing vertex is fine; a closed "2-gon" is too few
        assert_eq!(
            Polygon::new(vec![[0.0, 0.0], [1.0, 0.0], [0.0, 0.0]]),
            Err(PolygonError::TooFewVertices { count: 2 })
        );
        // NaN / inf / huge
        assert_eq!(
            Polygon::new(vec![[0.0, 0.0], [1.0, f64::NAN], [0.0, 1.0]]),
            Err(PolygonError::NonFinite { index: 1 })
        );
        assert_eq!(
            Polygon::new(vec![[0.0, 0.0], [1.0, 0.0], [f64::INFINITY, 1.0]]),
            Err(PolygonError::NonFinite { index: 2 })
        );
        assert_eq!(
            Polygon::new(vec![[0.0, 0.0], [1e300, 0.0], [0.0, 1.0]]),
            Err(PolygonError::OutOfRange { index: 1 })
        );
        // spike: edge 1 folds back onto edge 0
        assert_eq!(
            Polygon::new(vec![[0.0, 0.0], [2.0, 0.0], [1.0, 0.0], [1.0, 1.0]]),
            Err(PolygonError::SelfIntersecting {
                edge_a: 0,
                edge_b: 1
            })
        );
        // a vertex touching a non-adjacent edge
        assert!(matches!(
            Polygon::new(vec![
                [0.0, 0.0],
                [2.0, 0.0],
                [2.0, 2.0],
                [1.0, 0.0],
                [0.0, 2.0]
            ]),
            Err(PolygonError::SelfIntersecting { .. })
        ));
        // errors display
        let e = PolygonError::SelfIntersecting {
            edge_a: 0,
            edge_b: 2,
        };
        assert_eq!(e.to_string(), "edges 0 and 2 intersect");
    }

    #[test]
    fn never_panics_on_garbage() {
        let values = [
            0.0,
            1.0,
            2.0,
            -1.0,
            0.5,
            1e-12,
            1e12,
            f64::NAN,
            f64::INFINITY,
            -0.0,
        ];
        let mut state = 12345u64;
        let mut pick = |m: usize| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 33) as usize % m
        };
        let (mut ok, mut err) = (0, 0);
        for _ in 0..20000 {
            let n = pick(8);
            let pts: Vec<Point> = (0..n)
                .map(|_| {
                    let lim = if pick(10) == 0 { values.len() } else { 5 };
                    [values[pick(lim)], values[pick(lim)]]
                })
                .collect();
            match Polygon::new(pts.clone()) {
                Ok(p) => {
                    ok += 1;
                    assert!(signed_area(&p.points) >= MIN_AREA);
                    assert!(validation_error(&p.points).is_none());
                    let _ = polygons_overlap(&p, &Polygon::rectangle(1.0, 1.0));
                    let _ = polygon_inside_polygon(&p, &Polygon::rectangle(1.0, 1.0));
                }
                Err(_) => err += 1,
            }
            // the predicates accept any literal
            let lit = Polygon { points: pts };
            let sq = Polygon::rectangle(2.0, 2.0);
            let _ = (
                lit.area(),
                lit.centroid(),
                lit.is_convex(),
                lit.bounding_box(),
            );
            let _ = (
                lit.contains_point([0.5, 0.5]),
                lit.distance_to_point([0.5, 0.5]),
            );
            let _ = polygons_overlap(&lit, &sq);
            let _ = polygon_inside_polygon(&lit, &sq);
            let _ = polygon_inside_polygon(&sq, &lit);
            let _ = polygon_distance(&lit, &sq);
            let _ = disk_inside_polygon([0.0, 0.0], 0.5, &lit);
        }
        assert!(ok > 500 && err > 500, "{ok} {err}");
    }

    #[test]
    fn orientation_and_closing_vertex() {
        let cw = vec![[0.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.0]];
        let p = Polygon::new(cw).unwrap();
        assert!(signed_area(&p.points) > 0.0);
        assert_eq!(p.points.len(), 4);
        assert!((p.area() - 1.0).abs() < 1e-15);
        let closed = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.0, 0.0]];
        let q = Polygon::new(closed).unwrap();
        assert_eq!(
            q.points,
            vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]
        );
        // collinear middle vertex is kept and the polygon is valid
        let r = Polygon::new(vec![[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [2.0, 1.0]]).unwrap();
        assert_eq!(r.points.len(), 4);
        assert!(r.is_convex());
    }

    #[test]
    fn measures() {
        let r = Polygon::rectangle(4.0, 2.0);
        assert!((r.area() - 8.0).abs() < 1e-12);
        assert_eq!(r.centroid(), [0.0, 0.0]);
        assert_eq!(r.bounding_box(), ([-2.0, -1.0], [2.0, 1.0]));
        assert!((r.circumradius_about([0.0, 0.0]) - 5f64.sqrt()).abs() < 1e-12);
        assert!(r.is_convex());
        let moved = r.transformed(&Pose::new(1.0, 1.0, std::f64::consts::FRAC_PI_2));
        let c = moved.centroid();
        assert!((c[0] - 1.0).abs() < 1e-12 && (c[1] - 1.0).abs() < 1e-12);
        let (lo, hi) = moved.bounding_box();
        assert!((lo[0] - 0.0).abs() < 1e-12 && (hi[1] - 3.0).abs() < 1e-12);
        assert!(signed_area(&moved.points) > 0.0);
        // L-shape: not convex, centroid off the reflex corner
        let l = Polygon::new(vec![
            [0.0, 0.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [1.0, 1.0],
            [1.0, 2.0],
            [0.0, 2.0],
        ])
        .unwrap();
        assert!(!l.is_convex());
        assert!((l.area() - 3.0).abs() < 1e-12);
        let c = l.centroid();
        assert!((c[0] - 5.0 / 6.0).abs() < 1e-12 && (c[1] - 5.0 / 6.0).abs() < 1e-12);
        // contains / distance, boundary is closed
        assert!(l.contains_point([0.5, 1.5]));
        assert!(!l.contains_point([1.5, 1.5]));
        assert!(l.contains_point([1.0, 1.5]));
        assert!(l.contains_point([2.0, 0.0]));
        assert!(!l.contains_point([f64::NAN, 0.0]));
        assert_eq!(l.distance_to_point([0.5, 0.5]), 0.0);
        assert!((l.distance_to_point([1.5, 1.5]) - 0.5).abs() < 1e-12);
        assert!((l.distance_to_point([3.0, 4.0]) - 8f64.sqrt()).abs() < 1e-12);
        assert!((l.signed_distance([0.5, 0.25]) + 0.25).abs() < 1e-12);
        // a degenerate literal never panics
        let bad = Polygon { points: vec![] };
        assert_eq!(bad.area(), 0.0);
        assert_eq!(bad.centroid(), [0.0, 0.0]);
        assert!(!bad.contains_point([0.0, 0.0]));
        assert_eq!(bad.distance_to_point([0.0, 0.0]), f64::INFINITY);
    }

    #[test]
    fn circumscribing_polygon_contains_disk() {
        for &n in &[3usize, 4, 7, 16, 64] {
            let c = [1.5, -2.0];
            let r = 0.3;
            let p = Polygon::circumscribing_disk(c, r, n);
            assert_eq!(p.points.len(), n);
            assert!(signed_area(&p.points) > 0.0);
            assert!(p.is_convex());
            for k in 0..720 {
                let a = k as f64 * std::f64::consts::PI / 360.0;
                for &f in &[1.0, 0.999, 0.5] {
                    let q = [c[0] + f * r * a.cos(), c[1] + f * r * a.sin()];
                    assert!(p.contains_point(q), "n={n} k={k} f={f}");
                }
            }
            // and it is tight: the apothem is r
            assert!((p.boundary_distance(c) - r).abs() < 1e-9);
            assert!(disk_inside_polygon(c, r, &p));
        }
        assert_eq!(
            Polygon::circumscribing_disk([0.0, 0.0], 1.0, 1)
                .points
                .len(),
            3
        );
    }

    /// The distance of two polygons is, to the bit, the least distance of their edge pairs:
    /// on random rings (convex or not, apart, touching, crossing, nested, on a grid so that
    /// vertices and edges meet exactly).
    #[test]
    fn polygon_distance_is_the_least_over_edge_pairs() {
        let mut seed = 0x2545_F491_4F6C_DD1Du64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let oracle = |a: &Polygon, b: &Polygon| {
            if a.contains_point(b.points[0]) || b.contains_point(a.points[0]) {
                0.0
            } else {
                edge_pairs_distance(a, b)
            }
        };
        let mut zero = 0;
        for round in 0..3000 {
            let mut ring = |n: usize, grid: bool| -> Polygon {
                let (cx, cy) = (next() * 6.0, next() * 6.0);
                Polygon {
                    points: (0..n)
                        .map(|i| {
                            let t = std::f64::consts::TAU * (i as f64 + 0.3 * next()) / n as f64;
                            let rho = 0.5 + 2.0 * next();
                            let p = [cx + rho * t.cos(), cy + rho * t.sin()];
                            if grid {
                                [p[0].round(), p[1].round()]
                            } else {
                                p
                            }
                        })
                        .collect(),
                }
            };
            let grid = round % 3 == 0;
            let a = ring(1 + round % 9, grid);
            let b = ring(1 + (round / 9) % 7, grid);
            let (fast, all) = (polygon_distance(&a, &b), oracle(&a, &b));
            assert_eq!(fast.to_bits(), all.to_bits(), "round {round}: {a:?} {b:?}");
            zero += usize::from(fast == 0.0);
        }
        assert!(zero > 300, "{zero}");
        let bad = Polygon {
            points: vec![[0.0, 0.0], [f64::NAN, 1.0], [1.0, 0.0]],
        };
        let sq = sq(3.0, 0.0, 1.0);
        assert_eq!(
            polygon_distance(&bad, &sq).to_bits(),
            oracle(&bad, &sq).to_bits()
        );
    }

    /// The sweep finds exactly the pairs of boxes a test of every pair finds, touching ones
    /// included, in order; inverted boxes meet nothing.
    #[test]
    fn meeting_boxes_is_every_pair_that_meets() {
        let mut seed = 0x9E37_79B9_7F4A_7C15u64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for round in 0..20 {
            let n = 1 + round * 7;
            let mut boxes: Vec<(Point, Point)> = (0..n)
                .map(|_| {
                    // On a coarse grid, so that shared edges and corners occur.
                    let (x, y) = ((next() * 20.0).floor(), (next() * 20.0).floor());
                    let (w, h) = ((next() * 4.0).floor(), (next() * 4.0).floor());
                    ([x, y], [x + w, y + h])
                })
                .collect();
            boxes.push(([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]));
            let meet = |a: &(Point, Point), b: &(Point, Point)| {
                (0..2).all(|k| a.0[k] <= a.1[k] && b.0[k] <= b.1[k])
                    && (0..2).all(|k| a.0[k] <= b.1[k] && b.0[k] <= a.1[k])
            };
            let mut all = vec![];
            for i in 0..boxes.len() {
                for j in i + 1..boxes.len() {
                    if meet(&boxes[i], &boxes[j]) {
                        all.push((i, j));
                    }
                }
            }
            assert_eq!(meeting_boxes(&boxes), all, "round {round}");
        }
        assert!(meeting_boxes(&[]).is_empty());
    }

    #[test]
    fn disk_predicates() {
        let s = sq(0.0, 0.0, 2.0);
        assert!(disk_inside_polygon([1.0, 1.0], 1.0, &s)); // touches all four sides
        assert!(disk_inside_polygon([1.0, 1.0], 1.0 + 0.5e-6, &s));
        assert!(!disk_inside_polygon([1.0, 1.0], 1.0 + 2e-6, &s));
        assert!(!disk_inside_polygon([3.0, 1.0], 0.1, &s));
        assert!(disk_clear_of_polygon([3.0, 1.0], 1.0, &s)); // touching
        assert!(disk_clear_of_polygon([3.0, 1.0], 1.0 + 0.5e-6, &s));
        assert!(!disk_clear_of_polygon([3.0, 1.0], 1.0 + 2e-6, &s));
        assert!(!disk_clear_of_polygon([1.0, 1.0], 0.0, &s)); // centre deep inside
                                                              // corner: distance to the corner, not to the edge lines
        let d = 2f64.sqrt() * 0.5;
        assert!(disk_clear_of_polygon([2.5, 2.5], d, &s));
        assert!(!disk_clear_of_polygon([2.5, 2.5], d + 1e-5, &s));
    }

    #[test]
    fn polygon_predicates() {
        let big = sq(0.0, 0.0, 4.0);
        let small = sq(1.0, 1.0, 1.0);
        assert!(polygon_inside_polygon(&small, &big));
        assert!(!polygon_inside_polygon(&big, &small));
        assert!(polygon_inside_polygon(&sq(0.0, 0.0, 4.0), &big)); // equal
        assert!(polygon_inside_polygon(&sq(3.0 + 0.5e-6, 1.0, 1.0), &big));
        assert!(!polygon_inside_polygon(&sq(3.0 + 2e-6, 1.0, 1.0), &big));
        // non-convex outer with a notch cutting through `inner` between its vertices
        let notched = Polygon::new(vec![
            [-3.0, -3.0],
            [3.0, -3.0],
            [3.0, 3.0],
            [-3.0, 3.0],
            [-3.0, 0.6],
            [2.0, 0.6],
            [2.0, 0.5],
            [-3.0, 0.5],
        ])
        .unwrap();
        let unit = sq(0.0, 0.0, 1.0);
        assert!(!polygon_inside_polygon(&unit, &notched));
        assert!(polygon_inside_polygon(&sq(0.0, -1.5, 1.0), &notched));
        assert!(polygon_inside_polygon(&sq(0.0, -0.5, 1.0), &notched)); // touching the notch

        // overlap
        let a = sq(0.0, 0.0, 1.0);
        assert!(polygons_overlap(&a, &sq(0.5, 0.5, 1.0)));
        assert!(polygons_overlap(&a, &a.clone()));
        assert!(!polygons_overlap(&a, &sq(1.0, 0.0, 1.0))); // shared edge
        assert!(!polygons_overlap(&a, &sq(1.0 - 0.5e-6, 0.0, 1.0))); // within tolerance
        assert!(polygons_overlap(&a, &sq(1.0 - 2e-6, 0.0, 1.0)));
        assert!(!polygons_overlap(&a, &sq(3.0, 0.0, 1.0)));
        assert!(polygons_overlap(&small, &big)); // containment
                                                 // non-convex path
        let l = Polygon::new(vec![
            [0.0, 0.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [1.0, 1.0],
            [1.0, 2.0],
            [0.0, 2.0],
        ])
        .unwrap();
        assert!(!polygons_overlap(&l, &sq(1.0, 1.0, 1.0))); // sits in the notch
        assert!(!polygons_overlap(&l, &sq(1.0 - 0.5e-6, 1.0, 1.0)));
        assert!(polygons_overlap(&l, &sq(0.9, 1.0, 1.0)));
        assert!(polygons_overlap(&l, &sq(0.2, 0.2, 0.5)));

        // distance
        assert_eq!(polygon_distance(&a, &sq(0.5, 0.5, 1.0)), 0.0);
        assert_eq!(polygon_distance(&small, &big), 0.0);
        assert_eq!(polygon_distance(&a, &sq(1.0, 0.0, 1.0)), 0.0);
        assert!((polygon_distance(&a, &sq(3.0, 0.0, 1.0)) - 2.0).abs() < 1e-12);
        assert!((polygon_distance(&a, &sq(2.0, 2.0, 1.0)) - 2f64.sqrt()).abs() < 1e-12);
        assert!((polygon_distance(&l, &sq(1.5, 1.5, 1.0)) - 0.5).abs() < 1e-12);
        assert_eq!(
            polygon_distance(&a, &Polygon { points: vec![] }),
            f64::INFINITY
        );
    }
}
