//! Shortest routes inside a freespace component: a visibility graph over the reflex vertices
//! of its rings, searched with Dijkstra. Used to draw walks (`c3c render`) and by the executive
//! to give the reactive layer intermediate targets when it stalls.

use super::Point;

fn cross(o: Point, a: Point, b: Point) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

fn seg_dist(p: Point, a: Point, b: Point) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let l2 = dx * dx + dy * dy;
    let t = if l2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    ((p[0] - a[0] - t * dx).powi(2) + (p[1] - a[1] - t * dy).powi(2)).sqrt()
}

fn dist(a: Point, b: Point) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

/// Most vertices a route is searched over (beyond, walks are drawn straight).
pub const MAX_ROUTE_NODES: usize = 1500;
/// Largest visibility-graph search (segment tests, at worst) for one walk.
pub const ROUTE_BUDGET: f64 = 3e8;

/// A shortest route from `a` to `b` inside one freespace component, bending at its reflex
/// vertices (a visibility graph): the way the reactive layer could walk. `None` if there is none, or if the component is too
/// large to search ([`MAX_ROUTE_NODES`], [`ROUTE_BUDGET`]).
pub fn shortest_route(comp: &geo::Polygon<f64>, a: Point, b: Point) -> Option<Vec<Point>> {
    let ring = |ls: &geo::LineString<f64>, ccw: bool| -> Vec<Point> {
        let mut r: Vec<Point> = ls.coords().map(|c| [c.x, c.y]).collect();
        if r.len() > 1 && r.first() == r.last() {
            r.pop();
        }
        let area: f64 = (0..r.len())
            .map(|i| {
                let (p, q) = (r[i], r[(i + 1) % r.len()]);
                p[0] * q[1] - q[0] * p[1]
            })
            .sum();
        if (area > 0.0) != ccw {
            r.reverse();
        }
        r
    };
    // Free space on the left of every ring: the exterior counter-clockwise, holes clockwise.
    let mut rings = vec![ring(comp.exterior(), true)];
    rings.extend(comp.interiors().iter().map(|h| ring(h, false)));
    rings.retain(|r| r.len() >= 3);
    let edges: Vec<(Point, Point)> = rings
        .iter()
        .flat_map(|r| (0..r.len()).map(move |i| (r[i], r[(i + 1) % r.len()])))
        .collect();
    let mut nodes = vec![a, b];
    for r in &rings {
        let m = r.len();
        for i in 0..m {
            if cross(r[(i + m - 1) % m], r[i], r[(i + 1) % m]) < 0.0 {
                nodes.push(r[i]);
            }
        }
    }
    // About nodes² · edges segment tests at worst.
    if nodes.len() > MAX_ROUTE_NODES
        || (nodes.len() as f64).powi(2) * edges.len() as f64 > ROUTE_BUDGET
    {
        return None;
    }
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for (p, _) in &edges {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let extent = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-9);
    let tol = 1e-7 * extent;
    let inside = |p: Point| {
        let mut odd = false;
        for (u, v) in &edges {
            if (u[1] > p[1]) != (v[1] > p[1]) {
                let x = u[0] + (p[1] - u[1]) / (v[1] - u[1]) * (v[0] - u[0]);
                if x > p[0] {
                    odd = !odd;
                }
            }
        }
        odd || edges.iter().any(|(u, v)| seg_dist(p, *u, *v) <= tol)
    };
    let eps = 1e-12 * extent * extent;
    let visible = |p: Point, q: Point| {
        let (blo, bhi) = (
            [p[0].min(q[0]), p[1].min(q[1])],
            [p[0].max(q[0]), p[1].max(q[1])],
        );
        for (u, v) in &edges {
            if u[0].max(v[0]) < blo[0]
                || u[0].min(v[0]) > bhi[0]
                || u[1].max(v[1]) < blo[1]
                || u[1].min(v[1]) > bhi[1]
            {
                continue;
            }
            let (d1, d2) = (cross(p, q, *u), cross(p, q, *v));
            let (d3, d4) = (cross(*u, *v, p), cross(*u, *v, q));
            if ((d1 > eps && d2 < -eps) || (d1 < -eps && d2 > eps))
                && ((d3 > eps && d4 < -eps) || (d3 < -eps && d4 > eps))
            {
                return false;
            }
        }
        [0.2, 0.5, 0.8]
            .iter()
            .all(|t| inside([p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]))
    };
    if visible(a, b) {
        return Some(vec![a, b]);
    }
    // Dijkstra over the visibility graph, edges checked when their first end is settled.
    let k = nodes.len();
    let mut best = vec![f64::INFINITY; k];
    let mut prev = vec![usize::MAX; k];
    let mut done = vec![false; k];
    best[0] = 0.0;
    loop {
        let i = (0..k)
            .filter(|i| !done[*i] && best[*i].is_finite())
            .min_by(|x, y| best[*x].total_cmp(&best[*y]))?;
        if i == 1 {
            break;
        }
        done[i] = true;
        for j in 0..k {
            if done[j] {
                continue;
            }
            let d = best[i] + dist(nodes[i], nodes[j]);
            if d < best[j] && visible(nodes[i], nodes[j]) {
                best[j] = d;
                prev[j] = i;
            }
        }
    }
    let mut out = vec![b];
    let mut at = 1;
    while at != 0 {
        at = prev[at];
        if at == usize::MAX {
            return None;
        }
        out.push(nodes[at]);
    }
    out.reverse();
    Some(out)
}
