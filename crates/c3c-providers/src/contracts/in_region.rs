//! `in-region`: a body at a pose lies inside a region (a goal test).

use super::{footprint, pose_key, ContractContext, COMPONENT_TOL};
use c3c_geometry::{self as geometry, Polygon};
use c3c_model::signature::{ContractSig, Cost, AGENT, POSE, REGION};
use c3c_model::world::{ObjectKind, Role};
use c3c_model::ObjectId;
use c3c_task::provider::Contract;
use c3c_task::{Config, Value};
use geo::{BoundingRect, Distance, Euclidean, Intersects};
use petgraph::algo::dijkstra;
use petgraph::graph::{DiGraph, NodeIndex};
use petgraph::visit::EdgeRef;
use petgraph::Direction;

pub static SIG: ContractSig = ContractSig {
    name: "in-region",
    params: &[("body", AGENT), ("pose", POSE), ("region", REGION)],
    cost: Cost::Cheap,
    mode_dependent: false,
    goal_test: true,
    doc: "`body` at `pose` (the robot: its disk) lies inside `region`.",
};

pub struct InRegion;

impl Contract for InRegion {
    fn signature(&self) -> &'static ContractSig {
        &SIG
    }

    fn decide(&self, cx: &ContractContext, args: &[Value], _cfg: &Config) -> Option<bool> {
        let w = cx.world;
        let agent = args.first()?.as_obj()?;
        let p = args.get(1)?.as_pose()?;
        let ObjectKind::Region(ri) = w.object_kind(args.get(2)?.as_obj()?)? else {
            return None;
        };
        let region = &w.regions[ri].polygon;
        Some(match cx.body(&args[0]) {
            Some(b) => {
                geometry::polygon_inside_polygon(&w.bodies[b].polygon.transformed(&p), region)
            }
            None if agent == 0 => geometry::disk_inside_polygon(p.xy(), w.robot.radius, region),
            None => return None,
        })
    }

    /// A goal `(in-region robot P R)` with `P` the robot's current pose: the movable bodies on
    /// the cheapest way from the robot's freespace component to a component meeting `R`.
    fn goal_blockers(
        &self,
        cx: &ContractContext,
        args: &[Value],
        cfg: &Config,
    ) -> Option<Vec<ObjectId>> {
        if args.first()?.as_obj()? != 0 || args.get(1)?.as_pose()? != cfg.robot {
            return None;
        }
        let ObjectKind::Region(ri) = cx.world.object_kind(args.get(2)?.as_obj()?)? else {
            return None;
        };
        let region = &cx.world.regions[ri];
        // Memoised per region and exact configuration first: a warm world asks the same
        // states again, and this skips finding the robot's component.
        let key = vec![ri as i64, i64::from(cx.config_id(cfg))];
        let bodies = cx.memo("in-region/goal", key, || {
            region_blockers(cx, cfg, &region.polygon, region.on)
        })?;
        Some(
            bodies
                .into_iter()
                .map(|b| cx.world.object_of_body(b))
                .collect(),
        )
    }
}

/// The movable bodies that must move before the robot can walk from where it is into
/// `region` on its support (the geometric relaxation of a goal `(in-region robot ...)`):
/// a shortest path (petgraph's Dijkstra, weights 0 and 1) from the robot's freespace component to a component meeting the
/// region, where crossing a movable body costs 1. `None` if the region is not on the robot's
/// support (nothing to say); `Some(vec![])` if it is already reachable.
pub fn region_blockers(
    cx: &ContractContext,
    cfg: &Config,
    region: &Polygon,
    region_on: Option<usize>,
) -> Option<Vec<usize>> {
    let w = cx.world;
    let s = cfg.robot_on;
    if region_on.is_some_and(|o| o != s) {
        return None;
    }
    let r = w.robot.radius;
    // A held body still counts: the robot and its load cannot pass where the body blocks,
    // so it must be put somewhere else first.
    let held: Vec<usize> = vec![];
    let free = cx.freespace(cfg, s, r, &held);
    let comps = free.components();
    let start = free
        .component_of(cfg.robot.xy(), COMPONENT_TOL)
        .or_else(|| {
            (0..comps.len()).min_by(|a, b| {
                free.distance_to_component(*a, cfg.robot.xy())
                    .total_cmp(&free.distance_to_component(*b, cfg.robot.xy()))
            })
        })?;
    let key: Vec<i64> = std::iter::once(start as i64)
        .chain(held.iter().map(|h| *h as i64 + 1_000_000))
        .chain(
            (0..w.bodies.len())
                .filter(|b| cfg.on[*b] == Some(s))
                .flat_map(|b| {
                    let k = pose_key(&cfg.poses[b]);
                    [b as i64, k[0], k[1], k[2]]
                }),
        )
        .chain(
            region
                .points
                .iter()
                .flat_map(|p| [(p[0] * 1e6) as i64, (p[1] * 1e6) as i64]),
        )
        .collect();
    cx.memo(SIG.name, key, || {
        let movables: Vec<usize> = (0..w.bodies.len())
            .filter(|b| {
                cfg.on[*b] == Some(s) && w.bodies[*b].role == Role::Movable && !held.contains(b)
            })
            .collect();
        let region_geo = region.to_geo();
        let fps: Vec<geo::Polygon<f64>> = movables
            .iter()
            .map(|m| footprint(w, cfg, *m).to_geo())
            .collect();
        let touch = r + 0.05;
        let bbox = |p: &geo::Polygon<f64>| p.bounding_rect().map(|b| (b.min(), b.max()));
        let near = |a: &Option<(geo::Coord<f64>, geo::Coord<f64>)>,
                    b: &Option<(geo::Coord<f64>, geo::Coord<f64>)>,
                    d: f64| match (a, b) {
            (Some((alo, ahi)), Some((blo, bhi))) => {
                alo.x - d <= bhi.x && blo.x - d <= ahi.x && alo.y - d <= bhi.y && blo.y - d <= ahi.y
            }
            _ => false,
        };
        let comp_boxes: Vec<_> = comps.iter().map(bbox).collect();
        let fp_boxes: Vec<_> = fps.iter().map(bbox).collect();
        // Nodes: components 0..c, then movables c..c+m. Entering a movable body costs 1
        // (it must move first), leaving it into a component it touches costs 0.
        let c = comps.len();
        let mut graph: DiGraph<(), u32> = DiGraph::with_capacity(c + movables.len(), 0);
        let nodes: Vec<NodeIndex> = (0..c + movables.len())
            .map(|_| graph.add_node(()))
            .collect();
        for (i, comp) in comps.iter().enumerate() {
            for (j, fp) in fps.iter().enumerate() {
                if near(&comp_boxes[i], &fp_boxes[j], touch)
                    && Euclidean.distance(comp, fp) <= touch
                {
                    graph.add_edge(nodes[i], nodes[c + j], 1);
                    graph.add_edge(nodes[c + j], nodes[i], 0);
                }
            }
        }
        for j in 0..fps.len() {
            for k in (j + 1)..fps.len() {
                if near(&fp_boxes[j], &fp_boxes[k], 2.0 * touch)
                    && Euclidean.distance(&fps[j], &fps[k]) <= 2.0 * touch
                {
                    graph.add_edge(nodes[c + j], nodes[c + k], 1);
                    graph.add_edge(nodes[c + k], nodes[c + j], 1);
                }
            }
        }
        let target: Vec<bool> = comps
            .iter()
            .map(|comp| comp.intersects(&region_geo))
            .collect();
        let reached = dijkstra(&graph, nodes[start], None, |e| *e.weight());
        let dist: Vec<Option<u32>> = nodes.iter().map(|v| reached.get(v).copied()).collect();
        let best = (0..c)
            .filter(|i| target[*i])
            .filter_map(|i| dist[i].map(|d| (i, d)))
            .min_by_key(|(_, d)| *d);
        match best {
            Some((t, _)) => {
                let prev = breadth_first_predecessors(&graph, &dist, c);
                let mut out = vec![];
                let mut cur = nodes[t];
                while cur != nodes[start] {
                    let p = prev[cur.index()]?;
                    if p.index() >= c {
                        out.push(movables[p.index() - c]);
                    }
                    cur = p;
                }
                out.reverse();
                Some(out)
            }
            // Unreachable even moving every movable body on this support: say nothing (the
            // robot may still get there another way, by jumping).
            _ => None,
        }
    })
}

/// The predecessor of every reached node on one shortest route, chosen among the tight edges
/// (`dist[u] + w = dist[v]`) the way a breadth-first 0-1 search that scans neighbours in
/// ascending index would: the tight predecessor it reaches first. That order is the
/// lexicographic order of the routes from the start, where a movable body (node `>= c`)
/// sorts by its index and a component by its index descending (a 0-1 search pushes the
/// components a body opens onto the front of its queue, so they come out in reverse). Which
/// route wins among equal costs decides which bodies the relaxation names, so it is fixed
/// here rather than left to the order of a priority queue.
fn breadth_first_predecessors(
    graph: &DiGraph<(), u32>,
    dist: &[Option<u32>],
    c: usize,
) -> Vec<Option<NodeIndex>> {
    let n = graph.node_count();
    let sort_key = |v: usize| if v >= c { v as i64 } else { -(v as i64) - 1 };
    // A component's tight predecessors are bodies at its own distance, a body's are at the
    // distance below: visit by distance, bodies before components.
    let mut order: Vec<(u32, NodeIndex)> = graph
        .node_indices()
        .filter_map(|v| dist[v.index()].map(|d| (d, v)))
        .collect();
    order.sort_by_key(|(d, v)| (*d, v.index() < c, v.index()));
    let mut key: Vec<Option<Vec<i64>>> = vec![None; n];
    let mut prev: Vec<Option<NodeIndex>> = vec![None; n];
    for (d, v) in order {
        let best = graph
            .edges_directed(v, Direction::Incoming)
            .filter(|e| dist[e.source().index()].is_some_and(|du| du + e.weight() == d))
            .filter_map(|e| key[e.source().index()].as_ref().map(|k| (e.source(), k)))
            .min_by(|a, b| a.1.cmp(b.1));
        let mut k = match best {
            Some((u, ku)) => {
                prev[v.index()] = Some(u);
                ku.clone()
            }
            None if d == 0 => vec![],
            None => continue,
        };
        k.push(sort_key(v.index()));
        key[v.index()] = Some(k);
    }
    prev
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A graph of `c` components and bodies `c..`, from (component, body) contacts and
    /// (body, body) contacts, weighted as `region_blockers` weights them.
    fn graph(n: usize, c: usize, touches: &[(usize, usize)]) -> DiGraph<(), u32> {
        let mut g = DiGraph::new();
        let v: Vec<NodeIndex> = (0..n).map(|_| g.add_node(())).collect();
        for &(a, b) in touches {
            if a < c {
                g.add_edge(v[a], v[b], 1);
                g.add_edge(v[b], v[a], 0);
            } else {
                g.add_edge(v[a], v[b], 1);
                g.add_edge(v[b], v[a], 1);
            }
        }
        g
    }

    fn route(g: &DiGraph<(), u32>, c: usize, to: usize) -> Vec<usize> {
        let reached = dijkstra(g, NodeIndex::new(0), None, |e| *e.weight());
        let dist: Vec<Option<u32>> = g.node_indices().map(|v| reached.get(&v).copied()).collect();
        let prev = breadth_first_predecessors(g, &dist, c);
        let mut out = vec![to];
        let mut cur = to;
        while let Some(p) = prev[cur] {
            out.push(p.index());
            cur = p.index();
        }
        out.reverse();
        out
    }

    #[test]
    fn equal_routes_break_ties_as_a_breadth_first_search() {
        // Two routes of two bodies from component 0 to component 3: through bodies 5 and 7
        // (component 1) or 8 and 6 (component 2). The first body the search reaches wins.
        let g = graph(
            11,
            4,
            &[
                (0, 4),
                (0, 5),
                (0, 8),
                (0, 9),
                (1, 5),
                (1, 7),
                (2, 6),
                (2, 8),
                (3, 6),
                (3, 7),
                (3, 10),
            ],
        );
        assert_eq!(route(&g, 4, 3), vec![0, 5, 1, 7, 3]);
        // Three bodies either way from 0 to 4, splitting after component 1: through body 6
        // (the lower index, reached first) rather than 9.
        let g = graph(
            12,
            5,
            &[
                (0, 5),
                (0, 10),
                (1, 5),
                (1, 6),
                (1, 9),
                (2, 6),
                (2, 8),
                (3, 7),
                (3, 9),
                (4, 7),
                (4, 8),
                (4, 11),
            ],
        );
        assert_eq!(route(&g, 5, 4), vec![0, 5, 1, 6, 2, 8, 4]);
        // Two components opened by one body come out of the queue in reverse: body 4 opens
        // components 1 and 2, both touching body 6; the route to 3 goes through 2.
        let g = graph(
            7,
            4,
            &[
                (0, 4),
                (1, 4),
                (2, 4),
                (1, 5),
                (2, 5),
                (1, 6),
                (2, 6),
                (3, 6),
            ],
        );
        assert_eq!(route(&g, 4, 3), vec![0, 4, 2, 6, 3]);
    }
}
