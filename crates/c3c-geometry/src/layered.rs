//! The pushed pair by its own shape: the robot's disk and the held object's polygon, rigid at
//! the grasp, in a configuration space layered by heading.
//!
//! **The pair.** [`PairShape`] is given in the object's frame: the robot's disk (its centre at
//! the grasp's relative position), the object's polygon split into convex pieces, and a
//! *bridge* segment from the disk to the object's nearest point (the grasp leaves a gap of up to
//! the grip distance; the bridge keeps the pair connected, so that a pair whose pieces all miss
//! the support's boundary lies inside the support). The pair's configuration is the object's
//! pose; the robot follows rigidly.
//!
//! **Layers.** Layer `k` is the pair's freespace at the heading `θ_k = base + 2πk/n` (`base`:
//! the heading the pair starts at, so that a pair standing tight against a wall is in layer 0):
//! the support eroded by the pair and the obstacles grown by the reflected pair (Minkowski sums
//! of convex pieces as hulls of vertex differences, the disk's by a circumscribed offset), every
//! cutter grown by the contracts' margin (and the snapping term of
//! [`FreespaceSpec::grown_radius`]) with circumscribed corners: conservative.
//!
//! **Turns.** Between layers `k` and `k + 1`, the turn freespace is where the pair fits at
//! *every* heading of `[θ_k, θ_{k+1}]`: the region swept by a convex piece `P` turning about the
//! frame's origin is covered by `hull(R_a P ∪ R_b P ∪ R_m (P / cos(Δ/2)))` (the arc of every
//! point lies in the triangle of its two ends and the meeting point of their tangents). A turn
//! component lies inside one component of each of the two layers, and joins them. The
//! components of this graph (petgraph) decide the global `carry-shape` contract
//! ([`LayeredFreespace::same_component`]; a pose between two headings counts if it lies in a
//! turn component); a route through it ([`LayeredFreespace::route`]) is a list of poses,
//! translations at a layer's heading and turns in place inside a turn component.
//!
//! **Local mode.** [`pair_sweep_free`] checks the pair moving straight from one pose to another,
//! position and heading interpolated together, in steps of at most 2π/64 of turn, each step's
//! swept region covered by the hull of the step's turn region at both ends.

use super::decompose::convex_pieces;
use super::freespace::{Freespace, FreespaceSpec};
use super::hull::convex_hull;
use super::offset::{grow_convex, FREESPACE_ARC_STEP};
use super::polygon::{polygon_inside_polygon, polygons_overlap, valid_or_hull, Point, Polygon};
use super::pose::Pose;
use super::predicates::ring_edges;
use super::route::shortest_route;
use super::vector::Vec2;
use geo::{Area, InteriorPoint};
use petgraph::graph::{NodeIndex, UnGraph};
use std::collections::VecDeque;
use std::f64::consts::TAU;

/// Headings of a layered space unless declared otherwise.
pub const DEFAULT_HEADINGS: usize = 64;
/// Fewest and most headings a layered space may have.
pub const MIN_HEADINGS: usize = 8;
pub const MAX_HEADINGS: usize = 1024;

/// Overlaps between neighbouring layers smaller than this (m²) are not connections.
const MIN_OVERLAP: f64 = 1e-8;

/// The robot-object pair in the object's frame (see the module documentation): convex pieces,
/// each standing for `piece ⊕ disk(radius)`.
#[derive(Clone, Debug, PartialEq)]
pub struct PairShape {
    /// Convex counter-clockwise rings (or segments, or points) and their disk radii: the robot's
    /// disk is its centre with the robot's radius, the object's pieces and the bridge radius 0.
    pub pieces: Vec<(Vec<Point>, f64)>,
}

fn closest_on_ring(ring: &[Point], p: Point) -> Point {
    let mut best = (f64::INFINITY, p);
    for (a, b) in ring_edges(ring) {
        let ab = b.sub(a);
        let t = if ab.norm2() > 0.0 {
            (p.sub(a).dot(ab) / ab.norm2()).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let q = a.add(ab.scale(t));
        let d = q.dist(p);
        if d < best.0 {
            best = (d, q);
        }
    }
    best.1
}

fn rotate(p: Point, theta: f64) -> Point {
    let (s, c) = theta.sin_cos();
    [c * p[0] - s * p[1], s * p[0] + c * p[1]]
}

impl PairShape {
    /// The pair of `object` (its polygon in its own frame) and the robot's disk of `radius`
    /// centred at `robot` (in the object's frame). An invalid object ring stands in by its hull.
    pub fn new(object: &Polygon, robot: Point, radius: f64) -> PairShape {
        let mut pieces = vec![(vec![robot], radius.abs())];
        if let Some(obj) = valid_or_hull(object) {
            pieces.extend(convex_pieces(&obj).into_iter().map(|p| (p, 0.0)));
            if !obj.contains_point(robot) {
                let near = closest_on_ring(&obj.points, robot);
                let d = near.dist(robot);
                if d > radius.abs() {
                    let on_disk = robot.add(near.sub(robot).scale(0.5 * radius.abs() / d));
                    pieces.push((vec![on_disk, near], 0.0));
                }
            }
        }
        PairShape { pieces }
    }

    /// The pair of a robot of `radius` at `robot` holding the body of polygon `object` (body
    /// frame) at `object_pose` (world poses).
    pub fn of(object: &Polygon, object_pose: &Pose, robot: &Pose, radius: f64) -> PairShape {
        PairShape::new(object, object_pose.inverse().apply(robot.xy()), radius)
    }

    /// Farthest point of the pair from the object frame's origin.
    pub fn reach(&self) -> f64 {
        self.pieces
            .iter()
            .map(|(piece, r)| piece.iter().map(|p| p.norm() + r).fold(0.0, f64::max))
            .fold(0.0, f64::max)
    }

    /// A key of the shape on a 1e-9 grid (for caches).
    pub fn key(&self) -> Vec<i64> {
        let q = |x: f64| (x * 1e9).round() as i64;
        let mut k = vec![];
        for (piece, r) in &self.pieces {
            k.push(piece.len() as i64);
            k.push(q(*r));
            k.extend(piece.iter().flat_map(|p| [q(p[0]), q(p[1])]));
        }
        k
    }

    /// The pieces swept by turning about the frame's origin from heading `a` to `b`
    /// (`|b - a| <= π/2`), each covered by one convex ring (and its radius).
    pub fn swept(&self, a: f64, b: f64) -> Vec<(Vec<Point>, f64)> {
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        let half = 0.5 * (b - a);
        let (m, s) = (a + half, 1.0 / half.cos());
        self.pieces
            .iter()
            .map(|(piece, r)| {
                let mut pts: Vec<Point> = Vec::with_capacity(3 * piece.len());
                for p in piece {
                    pts.push(rotate(*p, a));
                    if half > 0.0 {
                        pts.push(rotate(*p, b));
                        pts.push(rotate(p.scale(s * (1.0 + 1e-12)), m));
                    }
                }
                (convex_hull(&pts), *r)
            })
            .collect()
    }
}

/// `q ⊕ (−h) ⊕ disk(g)`, `h` a convex ring: the hull of the vertex differences, grown by `g`.
fn minkowski_cutter(q: &[Point], h: &[Point], g: f64, arc_step: f64) -> Vec<Point> {
    let mut pts = Vec::with_capacity(q.len() * h.len());
    for a in q {
        for b in h {
            pts.push(a.sub(*b));
        }
    }
    grow_convex(&convex_hull(&pts), g, arc_step)
}

/// One node of the layered graph: a component of the pair's freespace at one heading.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LayerNode {
    pub layer: usize,
    pub component: usize,
}

/// A component of the turn freespace between layers `k` and `k + 1`, with the components of
/// the two layers it lies in and a point inside it.
#[derive(Clone, Copy, Debug)]
struct Turn {
    from: usize,
    to: usize,
    witness: Point,
}

/// The pair's freespace on a support, layered by heading (see the module documentation).
#[derive(Clone, Debug)]
pub struct LayeredFreespace {
    /// The heading of layer 0 (the pair's heading where it starts); layer `k` is at
    /// `base + 2πk/n`.
    base: f64,
    layers: Vec<Freespace>,
    /// Turn freespace `k`: where every heading from layer `k`'s to layer `k + 1`'s fits.
    turns: Vec<Freespace>,
    turn_links: Vec<Vec<Option<Turn>>>,
    graph: UnGraph<LayerNode, Point>,
    first_node: Vec<usize>,
    /// Connected component of every node.
    label: Vec<usize>,
}

/// What is built per heading or heading interval.
struct Builder<'a> {
    support: &'a Polygon,
    spec: FreespaceSpec,
    g: f64,
    clip_box: [Point; 4],
    cutters_of: Vec<Vec<Point>>,
}

impl Builder<'_> {
    fn clip(&self, mut points: Vec<Point>) -> Vec<Point> {
        let b = &self.clip_box;
        for k in 0..4 {
            points = super::clip::clip_half_plane(&points, b[k], b[(k + 1) % 4], 0.0);
        }
        points
    }

    fn freespace(&self, pieces: &[(Vec<Point>, f64)]) -> Freespace {
        let mut cutters = vec![];
        for (h, r) in pieces {
            for q in &self.cutters_of {
                let c = Polygon {
                    points: self.clip(minkowski_cutter(q, h, r + self.g, self.spec.arc_step)),
                };
                if c.points.len() >= 3 && c.area() > 0.0 {
                    cutters.push(c.to_geo());
                }
            }
        }
        Freespace::from_cutters(self.spec, self.support, &cutters)
    }
}

impl LayeredFreespace {
    /// The layered freespace of `pair` on `support` among `obstacles`, with `headings` layers
    /// (clamped to [`MIN_HEADINGS`]..=[`MAX_HEADINGS`]) from heading `base`, with the
    /// contracts' margin.
    pub fn compute(
        support: &Polygon,
        pair: &PairShape,
        obstacles: &[Polygon],
        base: f64,
        headings: usize,
    ) -> LayeredFreespace {
        LayeredFreespace::with_margin(
            support,
            pair,
            obstacles,
            base,
            headings,
            FreespaceSpec::CONTRACT_MARGIN,
        )
    }

    /// As [`LayeredFreespace::compute`] with another margin (non-negative and finite; otherwise
    /// nothing is free).
    pub fn with_margin(
        support: &Polygon,
        pair: &PairShape,
        obstacles: &[Polygon],
        base: f64,
        headings: usize,
        margin: f64,
    ) -> LayeredFreespace {
        let n = headings.clamp(MIN_HEADINGS, MAX_HEADINGS);
        let base = if base.is_finite() { base } else { 0.0 };
        let reach = pair.reach();
        let spec = FreespaceSpec {
            radius: reach,
            margin,
            arc_step: FREESPACE_ARC_STEP,
        };
        let ok = margin.is_finite()
            && margin >= 0.0
            && reach.is_finite()
            && pair
                .pieces
                .iter()
                .all(|(p, r)| r.is_finite() && p.iter().all(|q| q.is_finite()));
        let valid = Polygon::new(support.points.clone()).ok().filter(|_| ok);
        let Some(support) = valid else {
            let none = |_| Freespace::from_cutters(spec, &Polygon { points: vec![] }, &[]);
            return LayeredFreespace::connect(
                base,
                (0..n).map(none).collect(),
                (0..n).map(none).collect(),
            );
        };
        let (lo, hi) = support.bounding_box();
        // The margin plus the snapping term of `FreespaceSpec::grown_radius`, for the reach.
        let g = spec.grown_radius(lo, hi) - reach;
        let pad = 2.0 * (reach + g) + 1e-3;
        let (glo, ghi) = ([lo[0] - pad, lo[1] - pad], [hi[0] + pad, hi[1] + pad]);
        let m = support.points.len();
        let mut cutters_of: Vec<Vec<Point>> = (0..m)
            .map(|i| vec![support.points[i], support.points[(i + 1) % m]])
            .collect();
        for o in obstacles {
            let (olo, ohi) = o.bounding_box();
            let r = reach + g;
            let far = (0..2).any(|k| olo[k] - r > hi[k] || ohi[k] + r < lo[k]);
            if !far {
                cutters_of.extend(convex_pieces(o));
            }
        }
        let b = Builder {
            support: &support,
            spec,
            g,
            clip_box: [glo, [ghi[0], glo[1]], ghi, [glo[0], ghi[1]]],
            cutters_of,
        };
        let heading = |k: usize| base + TAU * k as f64 / n as f64;
        let layers = (0..n)
            .map(|k| b.freespace(&pair.swept(heading(k), heading(k))))
            .collect();
        let turns = (0..n)
            .map(|k| b.freespace(&pair.swept(heading(k), heading(k + 1))))
            .collect();
        LayeredFreespace::connect(base, layers, turns)
    }

    fn connect(base: f64, layers: Vec<Freespace>, turns: Vec<Freespace>) -> LayeredFreespace {
        let n = layers.len();
        let mut graph = UnGraph::new_undirected();
        let mut first_node = Vec::with_capacity(n);
        for (k, layer) in layers.iter().enumerate() {
            first_node.push(graph.node_count());
            for c in 0..layer.len() {
                graph.add_node(LayerNode {
                    layer: k,
                    component: c,
                });
            }
        }
        // Every turn component lies inside one component of each neighbouring layer (a turn's
        // freespace is inside both layers' freespace): found by a point inside it.
        let mut turn_links = vec![];
        for (k, turn) in turns.iter().enumerate() {
            let k1 = (k + 1) % n;
            let links: Vec<Option<Turn>> = turn
                .components()
                .iter()
                .map(|c| {
                    if c.unsigned_area() < MIN_OVERLAP {
                        return None;
                    }
                    let w = c.interior_point()?;
                    let w = [w.x(), w.y()];
                    let from = layers[k].component_of(w, 1e-9)?;
                    let to = layers[k1].component_of(w, 1e-9)?;
                    Some(Turn {
                        from,
                        to,
                        witness: w,
                    })
                })
                .collect();
            for t in links.iter().flatten() {
                graph.add_edge(
                    NodeIndex::new(first_node[k] + t.from),
                    NodeIndex::new(first_node[k1] + t.to),
                    t.witness,
                );
            }
            turn_links.push(links);
        }
        let mut label = vec![usize::MAX; graph.node_count()];
        let mut next = 0;
        for s in 0..graph.node_count() {
            if label[s] != usize::MAX {
                continue;
            }
            let mut queue = VecDeque::from([s]);
            label[s] = next;
            while let Some(u) = queue.pop_front() {
                for v in graph.neighbors(NodeIndex::new(u)) {
                    if label[v.index()] == usize::MAX {
                        label[v.index()] = next;
                        queue.push_back(v.index());
                    }
                }
            }
            next += 1;
        }
        LayeredFreespace {
            base,
            layers,
            turns,
            turn_links,
            graph,
            first_node,
            label,
        }
    }

    /// Number of headings (layers).
    pub fn headings(&self) -> usize {
        self.layers.len()
    }

    /// The heading of layer `k`.
    pub fn heading(&self, k: usize) -> f64 {
        self.base + TAU * k as f64 / self.layers.len().max(1) as f64
    }

    /// The pair's freespace at the heading of layer `k`.
    pub fn layer(&self, k: usize) -> Option<&Freespace> {
        self.layers.get(k)
    }

    /// Number of components of the layered graph.
    pub fn components(&self) -> usize {
        self.label.iter().copied().max().map_or(0, |m| m + 1)
    }

    /// Layer `k` when `theta` is its heading (within 1e-9), else `Err(k)` for the turn
    /// interval from layer `k` to `k + 1` that holds it.
    fn slot(&self, theta: f64) -> Option<Result<usize, usize>> {
        let n = self.layers.len();
        if n == 0 || !theta.is_finite() {
            return None;
        }
        let t = (theta - self.base).rem_euclid(TAU) / TAU * n as f64;
        let k = (t.floor() as usize).min(n - 1);
        let frac = t - k as f64;
        Some(if frac < 1e-9 {
            Ok(k)
        } else if frac > 1.0 - 1e-9 {
            Ok((k + 1) % n)
        } else {
            Err(k)
        })
    }

    /// The node holding the pair at `pose` (the object's pose), with its position within `tol`
    /// of a component: at a layer's heading, that layer's component; between two, the turn
    /// component it lies in, taken as part of the lower layer's component.
    pub fn node_of(&self, pose: &Pose, tol: f64) -> Option<LayerNode> {
        match self.slot(pose.theta)? {
            Ok(k) => Some(LayerNode {
                layer: k,
                component: self.layers[k].component_of(pose.xy(), tol)?,
            }),
            Err(k) => {
                let c = self.turns[k].component_of(pose.xy(), tol)?;
                let t = self.turn_links[k].get(c).copied().flatten()?;
                Some(LayerNode {
                    layer: k,
                    component: t.from,
                })
            }
        }
    }

    fn index(&self, n: LayerNode) -> usize {
        self.first_node[n.layer] + n.component
    }

    /// True iff the pair can go from `a` to `b` (the object's poses) in the layered freespace.
    pub fn same_component(&self, a: &Pose, b: &Pose, tol: f64) -> bool {
        match (self.node_of(a, tol), self.node_of(b, tol)) {
            (Some(x), Some(y)) => self.label[self.index(x)] == self.label[self.index(y)],
            _ => false,
        }
    }

    /// A route of the object's poses from `a` to `b`: consecutive poses differ either in
    /// position (a translation at a layer's heading, inside one of its components) or in
    /// heading (a turn in place about the object frame's origin, inside a turn component).
    /// `None` if `b` cannot be reached.
    pub fn route(&self, a: &Pose, b: &Pose, tol: f64) -> Option<Vec<Pose>> {
        let (start, goal) = (self.node_of(a, tol)?, self.node_of(b, tol)?);
        let (si, gi) = (self.index(start), self.index(goal));
        // Breadth-first over the layers: fewest turns.
        let total = self.graph.node_count();
        let mut prev: Vec<Option<(usize, Point)>> = vec![None; total];
        let mut seen = vec![false; total];
        seen[si] = true;
        let mut queue = VecDeque::from([si]);
        while let Some(u) = queue.pop_front() {
            if u == gi {
                break;
            }
            for e in self.graph.edges(NodeIndex::new(u)) {
                use petgraph::visit::EdgeRef;
                let v = if e.source().index() == u {
                    e.target().index()
                } else {
                    e.source().index()
                };
                if !seen[v] {
                    seen[v] = true;
                    prev[v] = Some((u, *e.weight()));
                    queue.push_back(v);
                }
            }
        }
        if !seen[gi] {
            return None;
        }
        // Nodes from start to goal, each with the witness of the turn that leaves it.
        let mut chain = vec![(gi, None)];
        while let Some((u, w)) = prev[chain.last()?.0] {
            chain.push((u, Some(w)));
        }
        chain.reverse();
        let n = self.layers.len();
        let mut route = vec![*a];
        let mut here = *a;
        let go = |route: &mut Vec<Pose>, here: &mut Pose, node: LayerNode, target: Point| {
            let comp = &self.layers[node.layer].components()[node.component];
            let path =
                shortest_route(comp, here.xy(), target).unwrap_or_else(|| vec![here.xy(), target]);
            for p in path.into_iter().skip(1) {
                if p.dist(here.xy()) > 1e-12 {
                    *here = Pose::new(p[0], p[1], here.theta);
                    route.push(*here);
                }
            }
        };
        let turn_to = |route: &mut Vec<Pose>, here: &mut Pose, heading: f64| {
            let turn = super::pose::normalize_angle(heading - here.theta);
            if turn.abs() > 1e-12 {
                *here = Pose::new(here.x, here.y, here.theta + turn);
                route.push(*here);
            }
        };
        // A start between two headings turns onto its lower layer's heading first (inside the
        // turn component it lies in).
        turn_to(&mut route, &mut here, self.heading(start.layer));
        for i in 0..chain.len() {
            let node = self.graph[NodeIndex::new(chain[i].0)];
            match (chain[i].1, chain.get(i + 1)) {
                (Some(w), Some((v, _))) => {
                    let next = self.graph[NodeIndex::new(*v)];
                    go(&mut route, &mut here, node, w);
                    let _ = n;
                    turn_to(&mut route, &mut here, self.heading(next.layer));
                }
                _ => {
                    go(&mut route, &mut here, node, b.xy());
                    turn_to(&mut route, &mut here, b.theta);
                }
            }
        }
        Some(route)
    }
}

/// True iff the pair moving straight from the object's pose `from` to `to` (position and
/// heading interpolated together, the heading the short way round, the robot rigid with the
/// object) stays inside `support` and clear of `obstacles` (touching allowed up to
/// [`crate::TOUCH_TOL`]).
pub fn pair_sweep_free(
    pair: &PairShape,
    support: &Polygon,
    obstacles: &[Polygon],
    from: &Pose,
    to: &Pose,
) -> bool {
    let finite = [from.x, from.y, from.theta, to.x, to.y, to.theta]
        .iter()
        .all(|v| v.is_finite());
    let Ok(support) = Polygon::new(support.points.clone()) else {
        return false;
    };
    if !finite {
        return false;
    }
    let obstacles: Vec<Polygon> = obstacles.iter().filter_map(valid_or_hull).collect();
    let turn = super::pose::normalize_angle(to.theta - from.theta);
    let steps = ((turn.abs() / (TAU / DEFAULT_HEADINGS as f64)).ceil() as usize).max(1);
    let (a, b) = (from.xy(), to.xy());
    for i in 0..steps {
        let (t0, t1) = (i as f64 / steps as f64, (i + 1) as f64 / steps as f64);
        let (p0, p1) = (a.lerp(b, t0), a.lerp(b, t1));
        let swept = pair.swept(from.theta + turn * t0, from.theta + turn * t1);
        for ((piece, _), (h, r)) in pair.pieces.iter().zip(swept) {
            if piece.len() < 3 && r == 0.0 {
                // The bridge only keeps the pair connected for the erosion: it is no body.
                continue;
            }
            let mut pts: Vec<Point> = h.iter().map(|q| q.add(p0)).collect();
            pts.extend(h.iter().map(|q| q.add(p1)));
            let ring = convex_hull(&pts);
            let poly = if ring.len() >= 3 && r == 0.0 {
                Polygon { points: ring }
            } else {
                // A disk's sweep, or a degenerate piece: grown (circumscribed, so conservative).
                Polygon {
                    points: grow_convex(&ring, r.max(1e-9), FREESPACE_ARC_STEP),
                }
            };
            if !polygon_inside_polygon(&poly, &support)
                || obstacles.iter().any(|o| polygons_overlap(&poly, o))
            {
                return false;
            }
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::freespace::Freespace;
    use crate::polygon::{disk_clear_of_polygon, disk_inside_polygon};
    use rand::{RngExt, SeedableRng};
    use std::f64::consts::{FRAC_PI_2, PI};

    fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Polygon {
        Polygon::new(vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]]).unwrap()
    }

    /// A 0.6 x 1.2 m cart (its frame at its centre, long side along y) held by a robot of
    /// radius 0.25 behind the middle of its long side, 1 cm off.
    fn cart_pair() -> (Polygon, PairShape) {
        let cart = rect(-0.3, -0.6, 0.3, 0.6);
        let pair = PairShape::new(&cart, [-0.56, 0.0], 0.25);
        (cart, pair)
    }

    /// The exact pair (robot disk and cart) with the cart at `pose` is inside and clear.
    fn exact_free(cart: &Polygon, support: &Polygon, obstacles: &[Polygon], pose: &Pose) -> bool {
        let c = pose.apply([-0.56, 0.0]);
        let body = cart.transformed(pose);
        disk_inside_polygon(c, 0.25, support)
            && obstacles.iter().all(|o| disk_clear_of_polygon(c, 0.25, o))
            && polygon_inside_polygon(&body, support)
            && obstacles.iter().all(|o| !polygons_overlap(&body, o))
    }

    #[test]
    fn swept_pieces_cover_the_turn() {
        let (_, pair) = cart_pair();
        let (a, b) = (0.3, 0.3 + TAU / 64.0);
        let swept = pair.swept(a, b);
        for ((piece, _), (hull, _)) in pair.pieces.iter().zip(&swept) {
            for v in piece {
                for i in 0..=50 {
                    let t = a + (b - a) * i as f64 / 50.0;
                    let p = rotate(*v, t);
                    let inside = hull.len() < 3
                        || crate::predicates::locate_in_ring(p, hull)
                            != crate::predicates::Location::Outside;
                    assert!(inside, "{v:?} at {t}");
                }
            }
        }
    }

    /// A 6 x 3 room; the cart's long side 2 cm from the south wall, the robot north of it.
    fn against_the_wall() -> (Polygon, Pose) {
        (rect(0.0, 0.0, 6.0, 3.0), Pose::new(1.5, 0.32, -FRAC_PI_2))
    }

    #[test]
    fn cart_against_a_wall_moves_along_it_only_by_shape() {
        let (support, start) = against_the_wall();
        let (cart, pair) = cart_pair();
        assert!(exact_free(&cart, &support, &[], &start));
        let f = LayeredFreespace::compute(&support, &pair, &[], start.theta, 64);
        assert!(f.node_of(&start, 1e-6).is_some(), "start not free");
        let along = Pose::new(4.5, 0.32, -FRAC_PI_2);
        assert!(f.same_component(&start, &along, 1e-6));
        // Turned, in the room's middle (between two layers' headings).
        let middle = Pose::new(3.0, 1.5, 0.123);
        assert!(f.same_component(&start, &middle, 1e-6));
        // The disk enclosing the pair (radius 0.74, its centre 0.07 m north of the cart's
        // centre) does not fit at the start at all.
        let disk = Freespace::compute(&support, 0.74, &[]);
        assert!(disk.component_of([1.5, 0.39], 1e-6).is_none());
        // The route: translations at fixed headings and turns in place, each step swept free.
        let route = f.route(&start, &middle, 1e-6).unwrap();
        assert!(route.len() >= 3, "{route:?}");
        for w in route.windows(2) {
            let moved = w[0].xy().dist(w[1].xy()) > 1e-12;
            let turned = (w[0].theta - w[1].theta).abs() > 1e-12;
            assert!(!(moved && turned), "{w:?}");
            assert!(pair_sweep_free(&pair, &support, &[], &w[0], &w[1]), "{w:?}");
        }
        let last = route.last().unwrap();
        assert!(last.xy().dist(middle.xy()) < 1e-9);
        assert!(crate::normalize_angle(last.theta - middle.theta).abs() < 1e-9);
    }

    #[test]
    fn l_bend_is_passed_by_turning() {
        let (_, pair) = cart_pair();
        // Arms 1.3 m wide: the cart (1.2 m across the arm) passes the bend by turning in it,
        // while even the cart's own circumscribed disk (radius 0.67) fits nowhere in the arms
        // (only in the bend's diagonal).
        let w = 1.3;
        let l = Polygon::new(vec![
            [0.0, 0.0],
            [8.0, 0.0],
            [8.0, w],
            [w, w],
            [w, 8.0],
            [0.0, 8.0],
        ])
        .unwrap();
        let a = Pose::new(6.0, 0.5 * w, 0.0);
        let b = Pose::new(0.5 * w, 6.0, FRAC_PI_2);
        let disk = Freespace::compute(&l, 0.67, &[]);
        assert!(disk.component_of(a.xy(), 1e-6).is_none());
        assert!(disk.component_of(b.xy(), 1e-6).is_none());
        let f = LayeredFreespace::compute(&l, &pair, &[], a.theta, 64);
        assert!(f.same_component(&a, &b, 1e-6));
        let route = f.route(&a, &b, 1e-6).unwrap();
        for s in route.windows(2) {
            assert!(pair_sweep_free(&pair, &l, &[], &s[0], &s[1]), "{s:?}");
        }
        // 1.2 m: the cart no longer fits across the arm.
        let narrow = Polygon::new(vec![
            [0.0, 0.0],
            [8.0, 0.0],
            [8.0, 1.2],
            [1.2, 1.2],
            [1.2, 8.0],
            [0.0, 8.0],
        ])
        .unwrap();
        let f = LayeredFreespace::compute(&narrow, &pair, &[], 0.0, 64);
        assert!(f.node_of(&Pose::new(6.0, 0.6, 0.0), 1e-6).is_none());
    }

    #[test]
    fn conservative_on_random_worlds() {
        let (cart, pair) = cart_pair();
        for seed in 1..=4u64 {
            let mut rng = rand::rngs::ChaCha8Rng::seed_from_u64(seed * 7919);
            let support = rect(0.0, 0.0, 8.0, 6.0);
            let obstacles: Vec<Polygon> = (0..6)
                .map(|_| {
                    let (x, y) = (rng.random_range(0.0..7.5), rng.random_range(0.0..5.5));
                    rect(x, y, x + 0.5, y + 0.4)
                })
                .collect();
            let base = rng.random_range(-PI..PI);
            let f = LayeredFreespace::compute(&support, &pair, &obstacles, base, 32);
            let mut inside = 0;
            for i in 0..3000 {
                let k = i % 32;
                let theta = if i % 2 == 0 {
                    f.heading(k)
                } else {
                    f.heading(k) + rng.random::<f64>() * TAU / 32.0
                };
                let pose = Pose::new(
                    rng.random_range(0.0..8.0),
                    rng.random_range(0.0..6.0),
                    theta,
                );
                let Some(node) = f.node_of(&pose, 0.0) else {
                    continue;
                };
                inside += 1;
                assert!(
                    exact_free(&cart, &support, &obstacles, &pose),
                    "seed {seed} {pose:?}"
                );
                if i % 2 == 1 {
                    // Any heading of its turn interval fits too.
                    assert_eq!(node.layer, k);
                    for j in 0..=8 {
                        let th = f.heading(k) + TAU / 32.0 * j as f64 / 8.0;
                        let turned = Pose::new(pose.x, pose.y, th);
                        assert!(
                            exact_free(&cart, &support, &obstacles, &turned),
                            "{turned:?}"
                        );
                    }
                }
            }
            assert!(inside > 50, "seed {seed}: {inside}");
        }
    }

    #[test]
    fn degenerate_input_gives_nothing_free() {
        let (_, pair) = cart_pair();
        let bow = Polygon {
            points: vec![[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]],
        };
        let f = LayeredFreespace::compute(&bow, &pair, &[], 0.0, 64);
        assert_eq!(f.components(), 0);
        let p = Pose::new(0.5, 0.5, 0.0);
        assert!(!f.same_component(&p, &p, 1e-6));
        let sq = rect(0.0, 0.0, 5.0, 5.0);
        let f = LayeredFreespace::with_margin(&sq, &pair, &[], 0.0, 64, f64::NAN);
        assert_eq!(f.components(), 0);
        let nan = Pose::new(f64::NAN, 1.0, 0.0);
        assert!(f.node_of(&nan, 1e-6).is_none());
        assert!(!pair_sweep_free(&pair, &sq, &[], &nan, &nan));
        assert_eq!(f.headings(), 64);
        assert_eq!(
            LayeredFreespace::compute(&bow, &pair, &[], f64::NAN, 0).headings(),
            MIN_HEADINGS
        );
    }

    #[test]
    fn local_sweep_of_the_real_shape() {
        let (support, a) = against_the_wall();
        let (_, pair) = cart_pair();
        let b = Pose::new(4.5, a.y, a.theta);
        assert!(pair_sweep_free(&pair, &support, &[], &a, &b));
        // A post on the way stops it.
        let post = rect(3.0, 0.1, 3.2, 0.3);
        assert!(!pair_sweep_free(&pair, &support, &[post], &a, &b));
        // Turning in place swings the cart into the wall.
        let c = Pose::new(a.x, a.y, 0.0);
        assert!(!pair_sweep_free(&pair, &support, &[], &a, &c));
        // Away from the wall first, then turning, is free.
        let d = Pose::new(a.x, 1.5, a.theta);
        let e = Pose::new(a.x, 1.5, 0.0);
        assert!(pair_sweep_free(&pair, &support, &[], &a, &d));
        assert!(pair_sweep_free(&pair, &support, &[], &d, &e));
    }
}
