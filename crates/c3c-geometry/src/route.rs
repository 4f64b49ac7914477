//! Shortest routes inside a freespace component: the tangent visibility graph over the reflex
//! vertices of its rings (a petgraph graph), searched with A* (Euclidean heuristic). Edges are
//! tested against the component's boundary through an R-tree of its edges (rstar). Used to draw
//! walks (`c3c render`) and by the executive to give the reactive layer intermediate targets
//! when it stalls.
//!
//! Only *tangent* edges enter the graph: a shortest route bends at a reflex vertex `v` only
//! when both of `v`'s boundary neighbours lie on one side of the segment through `v` (it wraps
//! around the corner); any other edge can be shortened. This keeps the graph small without
//! changing the shortest route.

use super::vector::{Point, Vec2};
use petgraph::graph::{NodeIndex, UnGraph};
use rstar::primitives::{GeomWithData, Line};
use rstar::{PointDistance, RTree, AABB};

type Edge = GeomWithData<Line<Point>, ()>;

/// `(a - o) × (b - o)`.
fn turn(o: Point, a: Point, b: Point) -> f64 {
    a.sub(o).cross(b.sub(o))
}

/// The boundary of a component: its rings (free space on the left of each) in an R-tree.
struct Boundary {
    tree: RTree<Edge>,
    /// Tolerance of the boundary tests (relative to the component's extent).
    tol: f64,
    /// Tolerance of the crossing test (area units).
    eps: f64,
}

impl Boundary {
    fn edges_near(&self, lo: Point, hi: Point) -> impl Iterator<Item = &Edge> {
        self.tree
            .locate_in_envelope_intersecting(&AABB::from_corners(lo, hi))
    }

    /// `p` is inside the component or within `tol` of its boundary.
    fn inside(&self, p: Point) -> bool {
        let t = self.tol;
        if self
            .edges_near([p[0] - t, p[1] - t], [p[0] + t, p[1] + t])
            .any(|e| e.geom().distance_2(&p) <= t * t)
        {
            return true;
        }
        // Crossings of the ray to the right (even-odd over all rings).
        let mut odd = false;
        for e in self.edges_near(p, [f64::MAX, p[1]]) {
            let (u, v) = (e.geom().from, e.geom().to);
            if (u[1] > p[1]) != (v[1] > p[1]) {
                let x = u[0] + (p[1] - u[1]) / (v[1] - u[1]) * (v[0] - u[0]);
                if x > p[0] {
                    odd = !odd;
                }
            }
        }
        odd
    }

    /// The segment `p q` crosses no boundary edge properly and its sample points lie inside.
    fn visible(&self, p: Point, q: Point) -> bool {
        let lo = [p[0].min(q[0]), p[1].min(q[1])];
        let hi = [p[0].max(q[0]), p[1].max(q[1])];
        let eps = self.eps;
        for e in self.edges_near(lo, hi) {
            let (u, v) = (e.geom().from, e.geom().to);
            let (d1, d2) = (turn(p, q, u), turn(p, q, v));
            let (d3, d4) = (turn(u, v, p), turn(u, v, q));
            if ((d1 > eps && d2 < -eps) || (d1 < -eps && d2 > eps))
                && ((d3 > eps && d4 < -eps) || (d3 < -eps && d4 > eps))
            {
                return false;
            }
        }
        [0.2, 0.5, 0.8].iter().all(|&t| self.inside(p.lerp(q, t)))
    }
}

/// A ring of a geo polygon, open, oriented counter-clockwise if `ccw` (else clockwise).
fn ring(ls: &geo::LineString<f64>, ccw: bool) -> Vec<Point> {
    let mut r: Vec<Point> = ls.coords().map(|c| [c.x, c.y]).collect();
    if r.len() > 1 && r.first() == r.last() {
        r.pop();
    }
    let area: f64 = (0..r.len()).map(|i| r[i].cross(r[(i + 1) % r.len()])).sum();
    if (area > 0.0) != ccw {
        r.reverse();
    }
    r
}

/// A reflex vertex of the free space, with its boundary neighbours.
#[derive(Clone, Copy)]
struct Corner {
    at: Point,
    prev: Point,
    next: Point,
}

impl Corner {
    /// A route through this corner along the line to `u` wraps around it.
    fn tangent_toward(&self, u: Point) -> bool {
        turn(u, self.at, self.prev) * turn(u, self.at, self.next) >= 0.0
    }
}

/// A shortest route from `a` to `b` inside one freespace component, bending at its reflex
/// vertices: the way the reactive layer could walk. `None` if there is none (the points are in
/// different parts, or outside the component).
pub fn shortest_route(comp: &geo::Polygon<f64>, a: Point, b: Point) -> Option<Vec<Point>> {
    if !(a.is_finite() && b.is_finite()) {
        return None;
    }
    // Free space on the left of every ring: the exterior counter-clockwise, holes clockwise.
    let mut rings = vec![ring(comp.exterior(), true)];
    rings.extend(comp.interiors().iter().map(|h| ring(h, false)));
    rings.retain(|r| r.len() >= 3);
    let mut edges: Vec<Edge> = vec![];
    let mut corners: Vec<Corner> = vec![];
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for r in &rings {
        let m = r.len();
        for i in 0..m {
            let (prev, at, next) = (r[(i + m - 1) % m], r[i], r[(i + 1) % m]);
            edges.push(GeomWithData::new(Line::new(at, next), ()));
            if turn(prev, at, next) < 0.0 {
                corners.push(Corner { at, prev, next });
            }
            for k in 0..2 {
                lo[k] = lo[k].min(at[k]);
                hi[k] = hi[k].max(at[k]);
            }
        }
    }
    if edges.is_empty() {
        return None;
    }
    let extent = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-9);
    let boundary = Boundary {
        tree: RTree::bulk_load(edges),
        tol: 1e-7 * extent,
        eps: 1e-12 * extent * extent,
    };
    if boundary.visible(a, b) {
        return Some(vec![a, b]);
    }
    // Nodes: 0 = a, 1 = b, then the corners.
    let mut g: UnGraph<Point, f64> = UnGraph::with_capacity(corners.len() + 2, 0);
    let (na, nb) = (g.add_node(a), g.add_node(b));
    let nodes: Vec<NodeIndex> = corners.iter().map(|c| g.add_node(c.at)).collect();
    for (i, c) in corners.iter().enumerate() {
        for end in [a, b] {
            let n = if end == a { na } else { nb };
            if c.tangent_toward(end) && boundary.visible(end, c.at) {
                g.add_edge(n, nodes[i], end.dist(c.at));
            }
        }
        for (j, d) in corners.iter().enumerate().skip(i + 1) {
            if c.tangent_toward(d.at) && d.tangent_toward(c.at) && boundary.visible(c.at, d.at) {
                g.add_edge(nodes[i], nodes[j], c.at.dist(d.at));
            }
        }
    }
    let (_, path) = petgraph::algo::astar(&g, na, |n| n == nb, |e| *e.weight(), |n| g[n].dist(b))?;
    Some(path.into_iter().map(|n| g[n]).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn poly(ext: &[(f64, f64)], holes: &[&[(f64, f64)]]) -> geo::Polygon<f64> {
        geo::Polygon::new(
            geo::LineString::from(ext.to_vec()),
            holes
                .iter()
                .map(|h| geo::LineString::from(h.to_vec()))
                .collect(),
        )
    }

    fn length(r: &[Point]) -> f64 {
        r.windows(2).map(|w| w[0].dist(w[1])).sum()
    }

    #[test]
    fn straight_when_visible_and_around_a_hole() {
        let sq = [(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)];
        let open = poly(&sq, &[]);
        assert_eq!(
            shortest_route(&open, [1.0, 1.0], [9.0, 9.0]),
            Some(vec![[1.0, 1.0], [9.0, 9.0]])
        );
        let hole = [(4.0, 2.0), (6.0, 2.0), (6.0, 8.0), (4.0, 8.0)];
        let with_hole = poly(&sq, &[&hole]);
        let r = shortest_route(&with_hole, [2.0, 5.0], [8.0, 5.0]).expect("route");
        // around a corner pair of the hole: 2 * (hypot(2, 3) + 2 / 2)
        let want = 2.0 * (2.0f64.hypot(3.0)) + 2.0;
        assert!((length(&r) - want).abs() < 1e-9, "{}", length(&r));
        assert_eq!(r.len(), 4);
    }

    #[test]
    fn a_u_turn_bends_at_both_inner_corners() {
        // a U: down the left arm, along the bottom, up the right arm
        let u = poly(
            &[
                (0.0, 0.0),
                (3.0, 0.0),
                (3.0, 3.0),
                (2.0, 3.0),
                (2.0, 1.0),
                (1.0, 1.0),
                (1.0, 3.0),
                (0.0, 3.0),
            ],
            &[],
        );
        let r = shortest_route(&u, [0.5, 2.5], [2.5, 2.5]).expect("route");
        assert_eq!(r[1..r.len() - 1], [[1.0, 1.0], [2.0, 1.0]]);
        assert!(shortest_route(&u, [0.5, 2.5], [f64::NAN, 2.5]).is_none());
    }
}
