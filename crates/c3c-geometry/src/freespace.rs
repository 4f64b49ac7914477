//! The global contract: where on a support polygon a disk-shaped robot can stand, split into
//! connected components, computed with `geo`'s boolean operations (i_overlay inside).
//!
//! Construction (all conservative, never optimistic):
//! `free = support − ⋃ stadium(edge, r') − ⋃ (piece ⊕ disk(r'))`, where the stadiums around the
//! support's edges erode it by `r'` (`{x ∈ S : d(x, ∂S) ≥ r'}`), the obstacles are split into
//! convex pieces whose Minkowski sums with the disk are built with circumscribed corners (see
//! [`grow_convex`]), and `r' = r + margin + 2e-8 · extent`: the spec's margin plus a term that
//! covers the coordinate snapping of the boolean operations (about `extent · 2⁻²⁹`). This is
//! exact along straight edges and overshoots by at most `r (1 / cos(step / 2) - 1)` at rounded
//! corners (0.5% of `r` for the contracts' step of π/16), so it is tighter than buffering with
//! `r / cos(step)`.
//!
//! A [`FreespaceSpec`] names the three numbers (robot radius, margin, arc step). The `motion`
//! and `carry` contracts use [`FreespaceSpec::contract`]; the reactive controller is built from
//! a component of the same freespace.

use super::clip::{clip_half_plane, shrink_convex};
use super::decompose::convex_pieces;
use super::offset::{grow_convex, FREESPACE_ARC_STEP};
use super::polygon::{Point, Polygon};
use super::vector::Vec2;
use geo::{Area, BooleanOps, BoundingRect, Distance, Euclidean};

/// What a freespace is computed for: a disk of `radius`, grown by `margin` (plus the snapping
/// term of the module documentation), its corners approximated in steps of `arc_step` radians.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FreespaceSpec {
    /// Radius of the robot's disk (or of the disk circumscribing robot and held object).
    pub radius: f64,
    /// Added to the radius, in metres.
    pub margin: f64,
    /// Largest angle one straight piece of a circumscribed corner arc spans.
    pub arc_step: f64,
}

impl FreespaceSpec {
    /// Margin of the contracts, in metres: the safety margin of the reactive controller, which
    /// drives inside exactly the certified component (2 cm to spare, so that the discretised
    /// loop and its safety filter never graze an obstacle). A passage the planner accepts is
    /// then one the controller can take.
    pub const CONTRACT_MARGIN: f64 = 0.005;

    /// The spec of the `motion` and `carry` contracts for a disk of `radius`.
    pub fn contract(radius: f64) -> FreespaceSpec {
        FreespaceSpec {
            radius,
            margin: FreespaceSpec::CONTRACT_MARGIN,
            arc_step: FREESPACE_ARC_STEP,
        }
    }

    /// The radius the obstacles and the support's edges are grown by on a support whose
    /// bounding box is `(lo, hi)`: `radius + margin + 2e-8 · extent` (see the module
    /// documentation).
    pub fn grown_radius(&self, lo: Point, hi: Point) -> f64 {
        let extent = (hi[0] - lo[0]).max(hi[1] - lo[1]) + 4.0 * self.radius + 0.01;
        self.radius + self.margin + 2e-8 * extent
    }
}

/// Components with less area than this are dropped (numerical crumbs; dropping is conservative).
const MIN_COMPONENT_AREA: f64 = 1e-10;

/// Freespace of a disk of radius `radius` on a support polygon, as connected components.
///
/// Every point inside (or on the boundary of) a component is a position where the true disk is
/// inside the support and clear of every obstacle.
#[derive(Clone, Debug)]
pub struct Freespace {
    spec: FreespaceSpec,
    components: Vec<geo::Polygon<f64>>,
    /// Bounding box `(min, max)` of each component, for fast rejection.
    bboxes: Vec<(Point, Point)>,
}

fn intersects_box(lo: Point, hi: Point, olo: Point, ohi: Point) -> bool {
    (0..2).all(|k| lo[k] <= ohi[k] && olo[k] <= hi[k])
}

/// The free area of a support among its fixed obstacles, from which the freespace of any
/// placement of further (movable) obstacles is one boolean difference away: when one movable
/// body moves, only the movable bodies are grown and cut again, not the support's edges and
/// the fixed obstacles. Conservative exactly as [`Freespace::with_spec`]: the same cutters are
/// removed, in two differences instead of one (each boolean operation snaps to the same grid,
/// well inside the margin).
#[derive(Clone, Debug)]
pub struct FreespaceBase {
    spec: FreespaceSpec,
    /// `None`: no freespace whatever the other obstacles (invalid input).
    support: Option<Polygon>,
    lo: Point,
    hi: Point,
    grown: f64,
    clip_box: [Point; 4],
    /// The support minus the grown edges and the grown fixed obstacles.
    free: geo::MultiPolygon<f64>,
}

impl FreespaceBase {
    /// The free area of `spec` on `support` among the fixed `obstacles`.
    pub fn new(spec: &FreespaceSpec, support: &Polygon, obstacles: &[Polygon]) -> FreespaceBase {
        let mut base = FreespaceBase::framed(spec, support);
        let Some(support) = &base.support else {
            return base;
        };
        let n = support.points.len();
        let mut cutters: Vec<geo::Polygon<f64>> = (0..n)
            .map(|i| {
                let seg = [support.points[i], support.points[(i + 1) % n]];
                Polygon {
                    points: grow_convex(&seg, base.grown, spec.arc_step),
                }
                .to_geo()
            })
            .collect();
        cutters.extend(base.cutters(obstacles));
        let blocked = geo::unary_union(cutters.iter());
        base.free = support.to_geo().difference(&blocked);
        base
    }

    /// The frame of a freespace on `support`: its box, the grown radius and the clipping box
    /// of the cutters, with no free area yet (`support` is `None` for invalid input).
    fn framed(spec: &FreespaceSpec, support: &Polygon) -> FreespaceBase {
        let spec = *spec;
        let radius = spec.radius;
        let mut base = FreespaceBase {
            spec,
            support: None,
            lo: [0.0; 2],
            hi: [0.0; 2],
            grown: 0.0,
            clip_box: [[0.0; 2]; 4],
            free: geo::MultiPolygon(vec![]),
        };
        if !(radius.is_finite() && radius >= 0.0 && spec.margin.is_finite() && spec.margin >= 0.0) {
            return base;
        }
        let Ok(support) = Polygon::new(support.points.clone()) else {
            return base;
        };
        let (lo, hi) = support.bounding_box();
        // Every cutter is clipped to the support's box padded by `pad`, so all coordinates the
        // boolean operations see lie within `extent` and snap to a grid of about
        // `extent * 2^-30`; the margin is some 20 grid cells.
        let grown = spec.grown_radius(lo, hi);
        let pad = 2.0 * grown + 1e-3;
        let (glo, ghi) = ([lo[0] - pad, lo[1] - pad], [hi[0] + pad, hi[1] + pad]);
        base.clip_box = [glo, [ghi[0], glo[1]], ghi, [glo[0], ghi[1]]];
        base.lo = lo;
        base.hi = hi;
        base.grown = grown;
        base.support = Some(support);
        base
    }

    /// The grown, clipped convex pieces of the obstacles that reach the support's box.
    fn cutters(&self, obstacles: &[Polygon]) -> Vec<geo::Polygon<f64>> {
        self.cutter_rings(obstacles)
            .into_iter()
            .map(|g| g.to_geo())
            .collect()
    }

    /// [`FreespaceBase::cutters`] as convex counter-clockwise rings.
    fn cutter_rings(&self, obstacles: &[Polygon]) -> Vec<Polygon> {
        let (lo, hi, grown) = (self.lo, self.hi, self.grown);
        let clip = |mut points: Vec<Point>| {
            for k in 0..4 {
                points =
                    clip_half_plane(&points, self.clip_box[k], self.clip_box[(k + 1) % 4], 0.0);
            }
            points
        };
        let mut out = vec![];
        for obstacle in obstacles {
            let (olo, ohi) = obstacle.bounding_box();
            // (bounding_box skips NaN coordinates, like the hull that replaces a bad ring)
            let (olo, ohi) = (
                [olo[0] - grown, olo[1] - grown],
                [ohi[0] + grown, ohi[1] + grown],
            );
            if !intersects_box(lo, hi, olo, ohi) {
                continue;
            }
            for piece in convex_pieces(obstacle) {
                let g = Polygon {
                    points: clip(grow_convex(&piece, grown, self.spec.arc_step)),
                };
                if g.points.len() >= 3 && g.area() > 0.0 {
                    out.push(g);
                }
            }
        }
        out
    }

    /// The freespace among the fixed obstacles and `obstacles` besides.
    pub fn with_obstacles(&self, obstacles: &[Polygon]) -> Freespace {
        if self.support.is_none() {
            return Freespace::empty_for(self.spec);
        }
        let cutters = self.cutters(obstacles);
        if cutters.is_empty() {
            return self.finish(None);
        }
        let blocked = geo::unary_union(cutters.iter());
        self.finish(Some(&blocked))
    }

    /// The components of the free area, minus `blocked` when given.
    fn finish(&self, blocked: Option<&geo::MultiPolygon<f64>>) -> Freespace {
        if self.support.is_none() {
            return Freespace::empty_for(self.spec);
        }
        let free = match blocked {
            Some(b) => self.free.difference(b),
            None => self.free.clone(),
        };
        Freespace::from_free(self.spec, free)
    }
}

impl Freespace {
    /// An empty freespace (no components) for the contract spec of `radius`.
    pub fn empty(radius: f64) -> Freespace {
        Freespace::empty_for(FreespaceSpec::contract(radius))
    }

    fn empty_for(spec: FreespaceSpec) -> Freespace {
        Freespace {
            spec,
            components: vec![],
            bboxes: vec![],
        }
    }

    /// Computes the freespace of a disk of `radius` on `support` among `obstacles`.
    ///
    /// Degenerate input gives sane, conservative results: an invalid support (checked with
    /// [`Polygon::new`]), a negative or non-finite radius, or a support too small for the disk
    /// give no components; invalid obstacles are replaced by their convex hull; obstacles outside
    /// the support are ignored; a zero radius gives the support minus the obstacles (shrunk by the
    /// numerical margin).
    pub fn compute(support: &Polygon, radius: f64, obstacles: &[Polygon]) -> Freespace {
        Freespace::with_spec(&FreespaceSpec::contract(radius), support, obstacles)
    }

    /// Computes the freespace of `spec` on `support` among `obstacles` (see [`Freespace::compute`]
    /// for degenerate input; a negative or non-finite margin also gives no components).
    pub fn with_spec(spec: &FreespaceSpec, support: &Polygon, obstacles: &[Polygon]) -> Freespace {
        FreespaceBase::new(spec, support, obstacles).finish(None)
    }

    /// [`Freespace::with_spec`] without boolean operations, when it is simple: a convex
    /// support whose grown obstacles (the cutters of the general construction) lie apart from
    /// each other and strictly inside the eroded support. The eroded support is every edge of
    /// the support moved inwards by the grown radius `g` ([`FreespaceSpec::grown_radius`], the
    /// radius of the stadiums the general construction cuts) and the support clipped by each:
    /// for a convex polygon the points at least `g` from the boundary are exactly that
    /// intersection of half-planes. The freespace is then one component, that ring with the
    /// cutters as holes: the set of the general construction without its snapping, so every
    /// point of it is at least `g` from the boundary and outside every cutter (conservative as
    /// that one is), and it contains every point that is (so it also over-approximates for a
    /// proof, which shrinks the radius first). `None` when it is not that simple (a support
    /// that is not convex, cutters whose boxes meet, or one that reaches the eroded boundary);
    /// degenerate input gives what [`Freespace::with_spec`] gives (no components).
    pub fn of_convex_support(
        spec: &FreespaceSpec,
        support: &Polygon,
        obstacles: &[Polygon],
    ) -> Option<Freespace> {
        let base = FreespaceBase::framed(spec, support);
        let Some(support) = &base.support else {
            return Some(Freespace::empty_for(*spec));
        };
        if !support.is_convex() {
            return None;
        }
        let ring = shrink_convex(&support.points, base.grown);
        if ring.len() < 3 {
            // Nothing is at least `g` from the boundary: empty whatever the obstacles.
            return Some(Freespace::empty_for(*spec));
        }
        let holes = base.cutter_rings(obstacles);
        let boxes: Vec<(Point, Point)> = holes.iter().map(Polygon::bounding_box).collect();
        if !super::polygon::meeting_boxes(&boxes).is_empty() {
            return None;
        }
        // Strictly inside: at least a snapping cell of the boolean operations inside every
        // edge of the (convex) ring, so that the general construction keeps it a hole too.
        let (lo, hi) = (base.lo, base.hi);
        let cell = 1e-9 * ((hi[0] - lo[0]).max(hi[1] - lo[1]) + 4.0 * spec.radius + 0.01);
        let m = ring.len();
        let inside = |p: Point| {
            (0..m).all(|i| {
                let (a, b) = (ring[i], ring[(i + 1) % m]);
                let d = b.sub(a);
                let len = d.dot(d).sqrt();
                len == 0.0 || d.cross(p.sub(a)) / len > cell
            })
        };
        if !holes.iter().all(|h| h.points.iter().all(|p| inside(*p))) {
            return None;
        }
        let line = |points: &[Point]| {
            geo::LineString::new(
                points
                    .iter()
                    .map(|p| geo::Coord { x: p[0], y: p[1] })
                    .collect(),
            )
        };
        let component =
            geo::Polygon::new(line(&ring), holes.iter().map(|h| line(&h.points)).collect());
        Some(Freespace::from_free(
            *spec,
            geo::MultiPolygon(vec![component]),
        ))
    }

    /// The freespace `support − ⋃ cutters`, split into components (crumbs below
    /// `MIN_COMPONENT_AREA` dropped): the last step of [`Freespace::with_spec`], shared with the
    /// layers of [`crate::layered::LayeredFreespace`].
    pub(crate) fn from_cutters(
        spec: FreespaceSpec,
        support: &Polygon,
        cutters: &[geo::Polygon<f64>],
    ) -> Freespace {
        let blocked = geo::unary_union(cutters.iter());
        Freespace::from_free(spec, support.to_geo().difference(&blocked))
    }

    /// The components of `free` (crumbs below `MIN_COMPONENT_AREA` dropped) with their boxes.
    fn from_free(spec: FreespaceSpec, free: geo::MultiPolygon<f64>) -> Freespace {
        let components: Vec<geo::Polygon<f64>> = free
            .0
            .into_iter()
            .filter(|c| c.unsigned_area() >= MIN_COMPONENT_AREA)
            .collect();
        let bboxes = components
            .iter()
            .map(|c| match c.bounding_rect() {
                Some(r) => ([r.min().x, r.min().y], [r.max().x, r.max().y]),
                None => ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]),
            })
            .collect();
        Freespace {
            spec,
            components,
            bboxes,
        }
    }

    /// The radius this freespace was computed for.
    pub fn radius(&self) -> f64 {
        self.spec.radius
    }

    /// The spec this freespace was computed for.
    pub fn spec(&self) -> &FreespaceSpec {
        &self.spec
    }

    /// The connected components (geo polygons, possibly with holes).
    pub fn components(&self) -> &[geo::Polygon<f64>] {
        &self.components
    }

    /// Number of components.
    pub fn len(&self) -> usize {
        self.components.len()
    }

    /// True if there is no component.
    pub fn is_empty(&self) -> bool {
        self.components.is_empty()
    }

    /// Distance from `p` to component `i` (0 inside or on its boundary; infinite for a bad index).
    pub fn distance_to_component(&self, i: usize, p: Point) -> f64 {
        match self.components.get(i) {
            Some(c) => Euclidean.distance(&geo::Point::new(p[0], p[1]), c),
            None => f64::INFINITY,
        }
    }

    /// Index of the component containing `p`; a point within `tol` of a component counts as in
    /// it (the nearest one wins), so points on a boundary work. `None` for non-finite input.
    pub fn component_of(&self, p: Point, tol: f64) -> Option<usize> {
        if !(p[0].is_finite() && p[1].is_finite()) || tol.is_nan() {
            return None;
        }
        let tol = tol.max(0.0);
        let mut best: Option<(usize, f64)> = None;
        for (i, (lo, hi)) in self.bboxes.iter().enumerate() {
            let near = (0..2).all(|k| p[k] >= lo[k] - tol && p[k] <= hi[k] + tol);
            if !near {
                continue;
            }
            let d = self.distance_to_component(i, p);
            if d <= tol && best.is_none_or(|(_, bd)| d < bd) {
                best = Some((i, d));
                if d == 0.0 {
                    break;
                }
            }
        }
        best.map(|(i, _)| i)
    }

    /// True iff both points lie in the same component (each within `tol`).
    pub fn same_component(&self, a: Point, b: Point, tol: f64) -> bool {
        match (self.component_of(a, tol), self.component_of(b, tol)) {
            (Some(i), Some(j)) => i == j,
            _ => false,
        }
    }

    /// A shortest route from `a` to `b` inside the component that holds both (each within
    /// `tol`; [`crate::route::shortest_route`]); `None` if no component holds both.
    pub fn route(&self, a: Point, b: Point, tol: f64) -> Option<Vec<Point>> {
        match (self.component_of(a, tol), self.component_of(b, tol)) {
            (Some(i), Some(j)) if i == j => super::route::shortest_route(&self.components[i], a, b),
            _ => None,
        }
    }

    /// Distance between components `i` and `j` (0 for `i == j`, infinite for a bad index).
    pub fn component_distance(&self, i: usize, j: usize) -> f64 {
        match (self.components.get(i), self.components.get(j)) {
            (Some(_), Some(_)) if i == j => 0.0,
            (Some(a), Some(b)) => Euclidean.distance(a, b),
            _ => f64::INFINITY,
        }
    }

    /// Total area of all components.
    pub fn total_area(&self) -> f64 {
        self.components.iter().map(|c| c.unsigned_area()).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::polygon::{disk_inside_polygon, TOUCH_TOL};

    /// The kernel with a negligible margin (the exactness tests below);
    /// `contract_margin_is_kept` checks the contracts' own.
    fn tight(support: &Polygon, r: f64, obstacles: &[Polygon]) -> Freespace {
        let spec = FreespaceSpec {
            margin: 1e-9,
            ..FreespaceSpec::contract(r)
        };
        Freespace::with_spec(&spec, support, obstacles)
    }

    #[test]
    fn contract_margin_is_kept() {
        let (r, m) = (0.3, FreespaceSpec::CONTRACT_MARGIN);
        let support = rect(0.0, 0.0, 10.0, 10.0);
        let obstacle = rect(4.0, 4.0, 6.0, 6.0);
        let f = Freespace::compute(&support, r, std::slice::from_ref(&obstacle));
        assert_eq!(f.spec().margin, m);
        assert_eq!(f.component_of([6.0 + r + 0.9 * m, 5.0], 0.0), None);
        assert_eq!(f.component_of([6.0 + r + 1.1 * m, 5.0], 0.0), Some(0));
        assert_eq!(f.component_of([r + 0.9 * m, 5.0], 0.0), None);
        assert_eq!(f.component_of([r + 1.1 * m, 5.0], 0.0), Some(0));
    }

    /// Tiny deterministic generator (xorshift64*), so the tests need no extra crate.
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
        }
        fn range(&mut self, lo: f64, hi: f64) -> f64 {
            lo + (hi - lo) * self.next()
        }
    }

    fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Polygon {
        Polygon::new(vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]]).unwrap()
    }

    /// A wall across the 10x10 support at x in [4.8, 5.2] with a gap of `gap` centred at y = 5.
    fn wall_with_gap(gap: f64) -> Vec<Polygon> {
        vec![
            rect(4.8, -1.0, 5.2, 5.0 - 0.5 * gap),
            rect(4.8, 5.0 + 0.5 * gap, 5.2, 11.0),
        ]
    }

    pub fn random_world(seed: u64, count: usize) -> (Polygon, Vec<Polygon>) {
        let mut rng = Rng(seed);
        let support = rect(0.0, 0.0, 10.0, 10.0);
        let obstacles = (0..count)
            .map(|_| {
                let (x, y) = (rng.range(0.0, 9.5), rng.range(0.0, 9.5));
                rect(x, y, x + 0.5, y + 0.5)
            })
            .collect();
        (support, obstacles)
    }

    /// The incremental freespace (the fixed obstacles once, the movable ones cut from it)
    /// decides every point as the freespace computed in one go does, away from the
    /// boundaries (within a snapping distance), with the same components.
    #[test]
    fn incremental_freespace_matches_full() {
        for seed in 1..6u64 {
            let (support, obstacles) = random_world(seed, 24);
            let (fixed, movable) = obstacles.split_at(18);
            let spec = FreespaceSpec::contract(0.25);
            let full = Freespace::with_spec(&spec, &support, &obstacles);
            let base = FreespaceBase::new(&spec, &support, fixed);
            let inc = base.with_obstacles(movable);
            assert_eq!(full.len(), inc.len(), "seed {seed}");
            assert!(
                (full.total_area() - inc.total_area()).abs() < 1e-6,
                "seed {seed}"
            );
            let mut rng = Rng(seed * 7919);
            for _ in 0..400 {
                let (a, b) = (
                    [rng.range(0.0, 10.0), rng.range(0.0, 10.0)],
                    [rng.range(0.0, 10.0), rng.range(0.0, 10.0)],
                );
                // Points within 1e-6 of a boundary may go either way.
                let near = |f: &Freespace, p: Point| {
                    f.component_of(p, 1e-6).is_some() != f.component_of(p, 0.0).is_some()
                };
                if near(&full, a) || near(&full, b) {
                    continue;
                }
                assert_eq!(
                    full.component_of(a, 0.0).is_some(),
                    inc.component_of(a, 0.0).is_some(),
                    "seed {seed}, {a:?}"
                );
                assert_eq!(
                    full.same_component(a, b, 0.0),
                    inc.same_component(a, b, 0.0),
                    "seed {seed}, {a:?} {b:?}"
                );
            }
            // Without movable obstacles the base is the freespace of the fixed ones.
            let only_fixed = Freespace::with_spec(&spec, &support, fixed);
            assert_eq!(base.with_obstacles(&[]).len(), only_fixed.len());
            assert_eq!(
                base.with_obstacles(&[]).total_area(),
                only_fixed.total_area()
            );
        }
    }

    /// The half-plane erosion of a convex support, its grown obstacles as holes, is the general
    /// construction without its snapping: on random convex polygons, radii and scattered
    /// obstacles (none in a third of the rounds), both kinds of spec (the contracts' margin,
    /// and none as for the proofs), it is one component exactly when the general one is, no
    /// point of it is closer than the grown radius to the boundary or to an obstacle, and the
    /// two are the same set up to the boolean operations' snapping grid.
    #[test]
    fn convex_support_matches_the_general_construction() {
        use crate::pose::Pose;
        use geo::Contains;
        let mut rng = Rng(0x5EED_CAFE);
        let (mut compared, mut with_holes, mut declined) = (0, 0, 0);
        for round in 0..400 {
            let (cx, cy) = (rng.range(-50.0, 50.0), rng.range(-50.0, 50.0));
            let size = rng.range(0.5, 8.0);
            let n = 3 + (rng.next() * 12.0) as usize;
            let cloud: Vec<Point> = (0..n)
                .map(|_| {
                    [
                        cx + size * rng.range(-1.0, 1.0),
                        cy + size * rng.range(-1.0, 1.0),
                    ]
                })
                .collect();
            let Ok(support) = Polygon::new(crate::hull::convex_hull(&cloud)) else {
                continue;
            };
            let count = if round % 3 == 0 {
                0
            } else {
                (rng.next() * 7.0) as usize
            };
            let r = size * rng.range(0.0, if count == 0 { 0.6 } else { 0.05 });
            let shapes = [
                Polygon::rectangle(0.1 * size, 0.05 * size),
                Polygon::new(vec![[0.0, 0.0], [0.08 * size, 0.0], [0.0, 0.06 * size]]).unwrap(),
            ];
            let obstacles: Vec<Polygon> = (0..count)
                .map(|k| {
                    let at = Pose::new(
                        cx + size * rng.range(-0.5, 0.5),
                        cy + size * rng.range(-0.5, 0.5),
                        rng.range(-3.0, 3.0),
                    );
                    shapes[k % 2].transformed(&at)
                })
                .collect();
            let spec = if round % 2 == 0 {
                FreespaceSpec::contract(r)
            } else {
                FreespaceSpec {
                    radius: r,
                    margin: 0.0,
                    arc_step: FREESPACE_ARC_STEP,
                }
            };
            let Some(fast) = Freespace::of_convex_support(&spec, &support, &obstacles) else {
                declined += 1;
                continue;
            };
            let general = Freespace::with_spec(&spec, &support, &obstacles);
            let (lo, hi) = support.bounding_box();
            let g = spec.grown_radius(lo, hi);
            // The snapping grid of the boolean operations, with room to spare.
            let grid = 1e-7 * ((hi[0] - lo[0]).max(hi[1] - lo[1]) + 4.0 * r + 0.01);
            let tol = 1e-9 * size;
            let clear = |p: Point| {
                support.contains_point(p)
                    && support.boundary_distance(p) >= g - tol
                    && obstacles.iter().all(|o| o.distance_to_point(p) >= g - tol)
            };
            assert!(fast.len() <= 1, "round {round}");
            let rings = |f: &Freespace| -> Vec<Point> {
                f.components()
                    .iter()
                    .flat_map(|c| std::iter::once(c.exterior()).chain(c.interiors()))
                    .flat_map(|ring| ring.0.iter().map(|v| [v.x, v.y]))
                    .collect()
            };
            for p in rings(&fast) {
                assert!(clear(p), "round {round}: {p:?}");
            }
            if fast.total_area() > 1e-3 * size * size {
                assert_eq!(fast.len(), general.len(), "round {round}");
                compared += 1;
                if !fast.components()[0].interiors().is_empty() {
                    with_holes += 1;
                }
            } else {
                assert!(general.total_area() <= 1e-3 * size * size, "round {round}");
            }
            // Each one's vertices lie in the other, up to the grid.
            for (a, b) in [(&fast, &general), (&general, &fast)] {
                for p in rings(a) {
                    let d = b
                        .components()
                        .iter()
                        .map(|o| Euclidean.distance(&geo::Point::new(p[0], p[1]), o))
                        .fold(f64::INFINITY, f64::min);
                    assert!(d <= grid, "round {round}: {d}");
                }
            }
            // Points well clear of the boundary and of the grown obstacles (whose corners
            // overshoot by at most 1 / cos(step / 2)) are in it; every point in it is clear.
            let overshoot = g / (0.5 * FREESPACE_ARC_STEP).cos();
            for _ in 0..60 {
                let p = [
                    cx + size * rng.range(-1.0, 1.0),
                    cy + size * rng.range(-1.0, 1.0),
                ];
                let inside = fast
                    .components()
                    .iter()
                    .any(|c| c.contains(&geo::Point::new(p[0], p[1])));
                let deep = support.contains_point(p)
                    && support.boundary_distance(p) >= g + grid
                    && obstacles
                        .iter()
                        .all(|o| o.distance_to_point(p) >= overshoot + grid);
                if deep {
                    assert!(inside, "round {round}: {p:?}");
                }
                if inside {
                    assert!(clear(p), "round {round}: {p:?}");
                }
            }
        }
        assert!(
            compared > 200 && with_holes > 80 && declined > 10,
            "{compared} {with_holes} {declined}"
        );
        // Not convex, or cutters that meet: no answer; bad input: nothing.
        let l = Polygon::new(vec![
            [0.0, 0.0],
            [6.0, 0.0],
            [6.0, 2.0],
            [2.0, 2.0],
            [2.0, 6.0],
            [0.0, 6.0],
        ])
        .unwrap();
        let spec = FreespaceSpec::contract(0.3);
        assert!(Freespace::of_convex_support(&spec, &l, &[]).is_none());
        let big = rect(0.0, 0.0, 10.0, 10.0);
        let near = [rect(4.0, 4.0, 5.0, 5.0), rect(5.5, 4.0, 6.5, 5.0)];
        assert!(Freespace::of_convex_support(&spec, &big, &near).is_none());
        let edge = [rect(0.2, 4.0, 1.0, 5.0)];
        assert!(Freespace::of_convex_support(&spec, &big, &edge).is_none());
        let apart = [rect(2.0, 2.0, 3.0, 3.0), rect(6.0, 6.0, 7.0, 7.0)];
        let f = Freespace::of_convex_support(&spec, &big, &apart).expect("apart");
        assert_eq!((f.len(), f.components()[0].interiors().len()), (1, 2));
        assert_eq!(f.component_of([2.5, 2.5], 0.0), None);
        assert_eq!(f.component_of([5.0, 5.0], 0.0), Some(0));
        let sq = rect(0.0, 0.0, 1.0, 1.0);
        for bad in [f64::NAN, -1.0, f64::INFINITY, 0.6] {
            let f = Freespace::of_convex_support(&FreespaceSpec::contract(bad), &sq, &apart);
            assert!(f.is_some_and(|f| f.is_empty()));
        }
        let bow = Polygon {
            points: vec![[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]],
        };
        let f = Freespace::of_convex_support(&FreespaceSpec::contract(0.1), &bow, &[]);
        assert!(f.is_some_and(|f| f.is_empty()));
    }

    #[test]
    fn open_square_is_one_component() {
        let f = tight(&rect(0.0, 0.0, 10.0, 10.0), 0.3, &[]);
        assert_eq!(f.len(), 1);
        // eroded square is 9.4 x 9.4, minus the margin
        assert!(
            (f.total_area() - 9.4 * 9.4).abs() < 1e-4,
            "{}",
            f.total_area()
        );
        assert_eq!(f.component_of([5.0, 5.0], 0.0), Some(0));
        assert_eq!(f.component_of([0.1, 5.0], 1e-6), None);
        assert_eq!(f.component_of([0.1, 5.0], 0.25), Some(0));
        assert!(f.same_component([1.0, 1.0], [9.0, 9.0], 0.0));
        assert_eq!(f.component_distance(0, 0), 0.0);
        assert_eq!(f.component_distance(0, 7), f64::INFINITY);
    }

    #[test]
    fn gap_narrower_than_diameter_splits() {
        let r = 0.3;
        let support = rect(0.0, 0.0, 10.0, 10.0);
        let narrow = tight(&support, r, &wall_with_gap(2.0 * r * 0.95));
        assert_eq!(narrow.len(), 2);
        assert!(!narrow.same_component([2.0, 5.0], [8.0, 5.0], 1e-6));
        let d = narrow.component_distance(0, 1);
        assert!(d > 0.4 && d < 0.4 + 2.0 * r + 1e-3, "{d}");
        let wide = tight(&support, r, &wall_with_gap(2.0 * r * 1.05));
        assert_eq!(wide.len(), 1);
        assert!(wide.same_component([2.0, 5.0], [8.0, 5.0], 1e-6));
        assert!(wide.same_component([5.0, 5.0], [8.0, 5.0], 1e-6)); // in the gap
    }

    #[test]
    fn degenerate_inputs() {
        let support = rect(0.0, 0.0, 10.0, 10.0);
        // support smaller than the disk
        assert!(tight(&rect(0.0, 0.0, 0.5, 0.5), 0.3, &[]).is_empty());
        // invalid radius or support
        assert!(tight(&support, f64::NAN, &[]).is_empty());
        assert!(tight(&support, -1.0, &[]).is_empty());
        assert!(tight(&Polygon { points: vec![] }, 0.3, &[]).is_empty());
        let bow = Polygon {
            points: vec![[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]],
        };
        assert!(tight(&bow, 0.1, &[]).is_empty());
        // zero radius: the whole square (minus the margin)
        let z = tight(&support, 0.0, &[]);
        assert_eq!(z.len(), 1);
        assert!((z.total_area() - 100.0).abs() < 1e-4);
        // obstacles outside the support, an obstacle covering everything, a bad literal
        let far = vec![rect(20.0, 20.0, 21.0, 21.0), rect(-5.0, -5.0, -4.0, -4.0)];
        assert_eq!(tight(&support, 0.3, &far).len(), 1);
        assert!(tight(&support, 0.3, &[rect(-1.0, -1.0, 11.0, 11.0)]).is_empty());
        let bad = Polygon {
            points: vec![
                [4.0, 4.0],
                [6.0, 6.0],
                [6.0, 4.0],
                [4.0, 6.0],
                [f64::NAN, 0.0],
            ],
        };
        let f = tight(
            &support,
            0.3,
            &[
                bad,
                Polygon {
                    points: vec![[2.0, 2.0]],
                },
            ],
        );
        assert_eq!(f.len(), 1);
        assert_eq!(f.component_of([5.0, 5.0], 0.0), None); // the bow-tie's hull is blocked
        assert_eq!(f.component_of([2.0, 2.0], 0.0), None); // a point obstacle blocks a disk
        assert_eq!(f.component_of([f64::NAN, 2.0], 0.0), None);
        assert_eq!(f.component_of([8.0, 8.0], f64::NAN), None);
    }

    #[test]
    fn point_exactly_r_from_an_edge() {
        let r = 0.3;
        let support = rect(0.0, 0.0, 10.0, 10.0);
        let obstacle = rect(4.0, 4.0, 6.0, 6.0);
        let f = tight(&support, r, std::slice::from_ref(&obstacle));
        assert_eq!(f.len(), 1);
        let d = r / 2f64.sqrt();
        for p in [[6.0 + r, 5.0], [5.0, 4.0 - r], [r, 5.0], [6.0 + d, 6.0 + d]] {
            let got = f.component_of(p, 1e-6);
            assert!(got.is_none() || got == Some(0), "{p:?}");
        }
        assert_eq!(f.component_of([6.0 + r + 1e-4, 5.0], 1e-6), Some(0));
        assert_eq!(f.component_of([6.0 + r - 1e-4, 5.0], 1e-6), None);
    }

    #[test]
    fn conservative_on_random_worlds() {
        for seed in 1..=12u64 {
            let (support, obstacles) = random_world(seed * 7919, 20);
            let mut rng = Rng(seed * 31 + 5);
            let r = rng.range(0.1, 0.5);
            let f = tight(&support, r, &obstacles);
            assert!(!f.is_empty());
            let mut inside = 0;
            for _ in 0..4000 {
                let p = [rng.range(0.0, 10.0), rng.range(0.0, 10.0)];
                if f.component_of(p, 0.0).is_none() {
                    continue;
                }
                inside += 1;
                assert!(support.contains_point(p));
                assert!(
                    support.boundary_distance(p) >= r - 1e-9,
                    "seed {seed} {p:?}"
                );
                assert!(disk_inside_polygon(p, r, &support));
                for o in &obstacles {
                    let d = o.distance_to_point(p);
                    assert!(d >= r - 1e-9, "seed {seed} {p:?}: {d} < {r}");
                }
            }
            assert!(inside > 100, "seed {seed}: only {inside}");
            // Component boundaries too (vertices are the extreme points).
            for c in f.components() {
                for ring in std::iter::once(c.exterior()).chain(c.interiors()) {
                    for v in &ring.0 {
                        let p = [v.x, v.y];
                        assert!(support.boundary_distance(p) >= r - 1e-9);
                        for o in &obstacles {
                            assert!(o.distance_to_point(p) >= r - 1e-9);
                        }
                    }
                }
            }
            // And not too conservative: grid points clearly free are found.
            for i in 0..50 {
                for j in 0..50 {
                    let p = [0.1 + 0.2 * i as f64, 0.1 + 0.2 * j as f64];
                    let clear = support.boundary_distance(p) >= r + 1e-3 + TOUCH_TOL
                        && obstacles
                            .iter()
                            .all(|o| o.distance_to_point(p) >= r * 1.006 + 1e-6);
                    if clear {
                        assert!(f.component_of(p, 0.0).is_some(), "seed {seed} {p:?}");
                    }
                }
            }
        }
    }

    #[test]
    fn conservative_on_rotated_non_convex_worlds() {
        use crate::pose::Pose;
        let l = Polygon::new(vec![
            [0.0, 0.0],
            [10.0, 0.0],
            [10.0, 4.0],
            [4.0, 4.0],
            [4.0, 10.0],
            [0.0, 10.0],
        ])
        .unwrap();
        let u = Polygon::new(vec![
            [0.0, 0.0],
            [1.5, 0.0],
            [1.5, 1.5],
            [1.0, 1.5],
            [1.0, 0.5],
            [0.5, 0.5],
            [0.5, 1.5],
            [0.0, 1.5],
        ])
        .unwrap();
        let tri = Polygon::new(vec![[0.0, 0.0], [0.8, 0.1], [0.3, 0.7]]).unwrap();
        let shapes = [Polygon::rectangle(0.6, 0.3), u, tri];
        for seed in 1..=8u64 {
            let mut rng = Rng(seed * 65_537);
            let world = Pose::new(
                rng.range(-5.0, 5.0),
                rng.range(-5.0, 5.0),
                rng.range(-3.0, 3.0),
            );
            let support = l.transformed(&world);
            let obstacles: Vec<Polygon> = (0..12)
                .map(|i| {
                    let local = Pose::new(
                        rng.range(0.0, 9.0),
                        rng.range(0.0, 9.0),
                        rng.range(-3.0, 3.0),
                    );
                    shapes[i % 3].transformed(&world.compose(&local))
                })
                .collect();
            let r = rng.range(0.05, 0.4);
            let f = tight(&support, r, &obstacles);
            let mut inside = 0;
            for _ in 0..3000 {
                let local = [rng.range(0.0, 10.0), rng.range(0.0, 10.0)];
                let p = world.apply(local);
                if f.component_of(p, 0.0).is_none() {
                    continue;
                }
                inside += 1;
                assert!(support.contains_point(p));
                assert!(
                    support.boundary_distance(p) >= r - 1e-9,
                    "seed {seed} {p:?}"
                );
                for o in &obstacles {
                    assert!(o.distance_to_point(p) >= r - 1e-9, "seed {seed} {p:?}");
                }
            }
            assert!(inside > 100, "seed {seed}: {inside}");
            for c in f.components() {
                for ring in std::iter::once(c.exterior()).chain(c.interiors()) {
                    for v in &ring.0 {
                        let p = [v.x, v.y];
                        assert!(support.boundary_distance(p) >= r - 1e-9);
                        assert!(obstacles.iter().all(|o| o.distance_to_point(p) >= r - 1e-9));
                    }
                }
            }
        }
    }

    #[test]
    fn non_convex_obstacles_and_support() {
        // U-shaped obstacle: the pocket inside it is freespace only if wide enough.
        let u = Polygon::new(vec![
            [2.0, 2.0],
            [8.0, 2.0],
            [8.0, 8.0],
            [6.0, 8.0],
            [6.0, 4.0],
            [4.0, 4.0],
            [4.0, 8.0],
            [2.0, 8.0],
        ])
        .unwrap();
        let support = rect(0.0, 0.0, 10.0, 10.0);
        let f = tight(&support, 0.5, std::slice::from_ref(&u));
        assert_eq!(f.len(), 1);
        assert!(f.same_component([5.0, 6.0], [1.0, 1.0], 0.0));
        assert_eq!(f.component_of([3.0, 5.0], 0.0), None); // inside the obstacle
        let f = tight(&support, 1.1, std::slice::from_ref(&u));
        assert_eq!(f.component_of([5.0, 6.0], 0.0), None); // pocket too narrow
                                                           // L-shaped support: its reflex corner is rounded away conservatively.
        let l = Polygon::new(vec![
            [0.0, 0.0],
            [6.0, 0.0],
            [6.0, 2.0],
            [2.0, 2.0],
            [2.0, 6.0],
            [0.0, 6.0],
        ])
        .unwrap();
        let f = tight(&l, 0.5, &[]);
        assert_eq!(f.len(), 1);
        for c in f.components() {
            for v in &c.exterior().0 {
                assert!(l.boundary_distance([v.x, v.y]) >= 0.5 - 1e-9);
            }
        }
        // A narrow corridor joining two rooms disconnects them for a big disk.
        let dumbbell = Polygon::new(vec![
            [0.0, 0.0],
            [3.0, 0.0],
            [3.0, 1.4],
            [5.0, 1.4],
            [5.0, 0.0],
            [8.0, 0.0],
            [8.0, 3.0],
            [5.0, 3.0],
            [5.0, 1.6],
            [3.0, 1.6],
            [3.0, 3.0],
            [0.0, 3.0],
        ])
        .unwrap();
        assert_eq!(tight(&dumbbell, 0.05, &[]).len(), 1);
        assert_eq!(tight(&dumbbell, 0.2, &[]).len(), 2);
    }

    #[test]
    fn never_panics_on_odd_worlds() {
        let mut rng = Rng(99);
        let support = rect(0.0, 0.0, 10.0, 10.0);
        for _ in 0..40 {
            let obstacles: Vec<Polygon> = (0..rng.range(0.0, 6.0) as usize)
                .map(|_| {
                    let n = rng.range(0.0, 7.0) as usize;
                    Polygon {
                        points: (0..n)
                            .map(|_| [rng.range(-2.0, 12.0), rng.range(-2.0, 12.0)])
                            .collect(),
                    }
                })
                .collect();
            let r = rng.range(0.0, 1.0);
            let f = tight(&support, r, &obstacles);
            let w = crate::sweep::SweepWorld::new(&support, &obstacles);
            for _ in 0..50 {
                let p = [rng.range(0.0, 10.0), rng.range(0.0, 10.0)];
                if f.component_of(p, 0.0).is_some() {
                    // a free point: its disk is clear of every valid obstacle, and of the hull
                    // that stands in for an invalid one
                    for o in &obstacles {
                        let stand_in = match Polygon::new(o.points.clone()) {
                            Ok(v) => v,
                            Err(_) => Polygon {
                                points: crate::hull::convex_hull(&o.points),
                            },
                        };
                        let d = stand_in.distance_to_point(p);
                        assert!(d >= r - 1e-9, "{p:?} {d} {r}");
                    }
                    assert!(w.capsule_free(p, p, r * 0.999) || r < 1e-5);
                }
            }
        }
    }
}
