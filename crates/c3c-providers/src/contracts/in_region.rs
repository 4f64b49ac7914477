//! `in-region`: a body at a pose lies inside a region (a goal test).

use super::{footprint, pose_key, ContractContext, COMPONENT_TOL};
use c3c_geometry::{self as geometry, Polygon};
use c3c_model::signature::{ContractSig, Cost, AGENT, POSE, REGION};
use c3c_model::world::{ObjectKind, Role};
use c3c_model::ObjectId;
use c3c_task::provider::Contract;
use c3c_task::{Config, Value};
use geo::{BoundingRect, Distance, Euclidean, Intersects};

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
        let bodies = region_blockers(cx, cfg, &region.polygon, region.on)?;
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
/// a 0-1 shortest path from the robot's freespace component to a component meeting the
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
        // Nodes: components 0..c, then movables c..c+m.
        let c = comps.len();
        let n = c + movables.len();
        let mut adj: Vec<Vec<(usize, u32)>> = vec![vec![]; n];
        for (i, comp) in comps.iter().enumerate() {
            for (j, fp) in fps.iter().enumerate() {
                if near(&comp_boxes[i], &fp_boxes[j], touch)
                    && Euclidean.distance(comp, fp) <= touch
                {
                    adj[i].push((c + j, 1));
                    adj[c + j].push((i, 0));
                }
            }
        }
        for j in 0..fps.len() {
            for k in (j + 1)..fps.len() {
                if near(&fp_boxes[j], &fp_boxes[k], 2.0 * touch)
                    && Euclidean.distance(&fps[j], &fps[k]) <= 2.0 * touch
                {
                    adj[c + j].push((c + k, 1));
                    adj[c + k].push((c + j, 1));
                }
            }
        }
        let target: Vec<bool> = comps
            .iter()
            .map(|comp| comp.intersects(&region_geo))
            .collect();
        // 0-1 BFS.
        let mut dist = vec![u32::MAX; n];
        let mut prev = vec![usize::MAX; n];
        let mut dq = std::collections::VecDeque::new();
        dist[start] = 0;
        dq.push_back(start);
        while let Some(u) = dq.pop_front() {
            for &(v, wgt) in &adj[u] {
                let d = dist[u] + wgt;
                if d < dist[v] {
                    dist[v] = d;
                    prev[v] = u;
                    if wgt == 0 {
                        dq.push_front(v);
                    } else {
                        dq.push_back(v);
                    }
                }
            }
        }
        let best = (0..c).filter(|i| target[*i]).min_by_key(|i| dist[*i]);
        match best {
            Some(t) if dist[t] != u32::MAX => {
                let mut out = vec![];
                let mut cur = t;
                while cur != start && cur != usize::MAX {
                    if cur >= c {
                        out.push(movables[cur - c]);
                    }
                    cur = prev[cur];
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
