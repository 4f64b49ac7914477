//! Contract providers: the built-in functions that decide action requirements (the paper's
//! g_a) on a configuration. `motion` and `carry` come in two modes, selected at run time:
//!
//! * **global** (the paper's global reactive approach): feasible iff start and target lie in the
//!   same connected component of the freespace of the support; components are cached per
//!   configuration of the obstacles;
//! * **local** (the baseline): feasible iff the straight-line sweep is collision free.
//!
//! Every approximation is conservative: a "feasible" answer is feasible for the exact shapes.

use crate::builtins::ContractKind;
use crate::compile::{Config, Value};
use crate::geometry::{self, Freespace, Point, Polygon, Pose, SweepWorld};
use crate::model::world::{ObjectKind, Role, World};
use geo::{BoundingRect, Distance, Euclidean, Intersects};
use serde::Serialize;
use std::cell::RefCell;
use std::collections::HashMap;
use std::rc::Rc;

/// How `motion` and `carry` are decided.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    /// Same connected component of the freespace (the paper's global reactive approach).
    Global,
    /// Collision-free straight-line sweep (the paper's local reactive baseline).
    Local,
}

impl Mode {
    pub fn name(self) -> &'static str {
        match self {
            Mode::Global => "global",
            Mode::Local => "local",
        }
    }
}

/// Tolerance for locating a point in a freespace component (points on a boundary count).
pub const COMPONENT_TOL: f64 = 1e-6;
/// Largest gap between the robot's disk and an object it grasps.
pub const GRIP_DISTANCE: f64 = 0.05;

/// Calls and successes of one provider.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct Count {
    pub calls: u64,
    pub successes: u64,
}

#[derive(Clone, Debug, Default, Serialize)]
pub struct ContractStats {
    pub per_provider: std::collections::BTreeMap<String, Count>,
    pub freespace_computations: u64,
    pub freespace_cache_hits: u64,
    pub sweep_worlds: u64,
}

type ObstacleKey = (usize, u64, Vec<(usize, [i64; 3])>);

fn pose_key(p: &Pose) -> [i64; 3] {
    let q = |x: f64| (x * 1e9).round() as i64;
    [q(p.x), q(p.y), q(geometry::normalize_angle(p.theta))]
}

/// The contract providers of one planning run, with their caches and counters.
pub struct Providers<'w> {
    pub world: &'w World,
    pub mode: Mode,
    freespace: RefCell<HashMap<ObstacleKey, Rc<Freespace>>>,
    sweeps: RefCell<HashMap<ObstacleKey, Rc<SweepWorld>>>,
    blocker_cache: RefCell<HashMap<Vec<i64>, Option<Vec<usize>>>>,
    pub stats: RefCell<ContractStats>,
}

/// The world footprint of a body in a configuration.
pub fn footprint(world: &World, cfg: &Config, b: usize) -> Polygon {
    world.bodies[b].polygon.transformed(&cfg.poses[b])
}

/// Smallest disk containing the robot's disk and the circumscribed disk of the held body,
/// returned as (centre in the robot frame, radius): rigid with the robot.
pub fn pair_disk(world: &World, robot: &Pose, object: &Polygon) -> (Point, f64) {
    let r = world.robot.radius;
    let c_o = object.centroid();
    let r_o = object.circumradius_about(c_o);
    let c_r = robot.xy();
    let d = ((c_o[0] - c_r[0]).powi(2) + (c_o[1] - c_r[1]).powi(2)).sqrt();
    let (center, radius) = if d + r_o <= r {
        (c_r, r)
    } else if d + r <= r_o {
        (c_o, r_o)
    } else {
        let big = (d + r + r_o) / 2.0;
        let t = (big - r) / d.max(1e-12);
        (
            [
                c_r[0] + t * (c_o[0] - c_r[0]),
                c_r[1] + t * (c_o[1] - c_r[1]),
            ],
            big,
        )
    };
    // Expressed in the robot frame, so that it moves rigidly with the robot.
    let local = robot.inverse().apply(center);
    (local, radius)
}

impl<'w> Providers<'w> {
    pub fn new(world: &'w World, mode: Mode) -> Providers<'w> {
        Providers {
            world,
            mode,
            freespace: RefCell::new(HashMap::new()),
            sweeps: RefCell::new(HashMap::new()),
            blocker_cache: RefCell::new(HashMap::new()),
            stats: RefCell::new(ContractStats::default()),
        }
    }

    fn body(&self, v: &Value) -> Option<usize> {
        match self.world.object_kind(v.as_obj()?)? {
            ObjectKind::Body(b) => Some(b),
            _ => None,
        }
    }

    /// Obstacles on `support` in `cfg`, leaving out the bodies in `except`.
    /// The cache key of the obstacles on `support` in `cfg`, leaving out the bodies in `except`
    /// (the support's own pose included: a cart moves too).
    fn obstacle_key(
        &self,
        cfg: &Config,
        support: usize,
        except: &[usize],
    ) -> Vec<(usize, [i64; 3])> {
        let mut keys = vec![(support, pose_key(&cfg.poses[support]))];
        for b in 0..self.world.bodies.len() {
            if cfg.on[b] == Some(support) && !except.contains(&b) {
                keys.push((b, pose_key(&cfg.poses[b])));
            }
        }
        keys
    }

    /// Footprints of the obstacles named by a key (all but its first entry, the support).
    fn obstacle_polygons(&self, cfg: &Config, key: &[(usize, [i64; 3])]) -> Vec<Polygon> {
        key.iter()
            .skip(1)
            .map(|(b, _)| footprint(self.world, cfg, *b))
            .collect()
    }

    /// The freespace of a disk of `radius` on `support`, cached per obstacle configuration.
    pub fn freespace(
        &self,
        cfg: &Config,
        support: usize,
        radius: f64,
        except: &[usize],
    ) -> Rc<Freespace> {
        let key = (
            support,
            radius.to_bits(),
            self.obstacle_key(cfg, support, except),
        );
        if let Some(f) = self.freespace.borrow().get(&key) {
            self.stats.borrow_mut().freespace_cache_hits += 1;
            return f.clone();
        }
        let polys = self.obstacle_polygons(cfg, &key.2);
        let f = Rc::new(Freespace::compute(
            &footprint(self.world, cfg, support),
            radius,
            &polys,
        ));
        self.stats.borrow_mut().freespace_computations += 1;
        self.freespace.borrow_mut().insert(key, f.clone());
        f
    }

    fn sweep_world(&self, cfg: &Config, support: usize, except: &[usize]) -> Rc<SweepWorld> {
        let key = (support, 0, self.obstacle_key(cfg, support, except));
        if let Some(f) = self.sweeps.borrow().get(&key) {
            return f.clone();
        }
        let polys = self.obstacle_polygons(cfg, &key.2);
        let f = Rc::new(SweepWorld::new(
            &footprint(self.world, cfg, support),
            &polys,
        ));
        self.stats.borrow_mut().sweep_worlds += 1;
        self.sweeps.borrow_mut().insert(key, f.clone());
        f
    }

    /// The movable bodies that must move before the robot can walk from where it is into
    /// `region` on its support (the geometric relaxation of a goal `(in-region robot ...)`):
    /// a 0-1 shortest path from the robot's freespace component to a component meeting the
    /// region, where crossing a movable body costs 1. `None` if the region is not on the robot's
    /// support (nothing to say); `Some(vec![])` if it is already reachable.
    pub fn region_blockers(
        &self,
        cfg: &Config,
        region: &Polygon,
        region_on: Option<usize>,
    ) -> Option<Vec<usize>> {
        let w = self.world;
        let s = cfg.robot_on;
        if region_on.is_some_and(|o| o != s) {
            return None;
        }
        let r = w.robot.radius;
        // A held body still counts: the robot and its load cannot pass where the body blocks,
        // so it must be put somewhere else first.
        let held: Vec<usize> = vec![];
        let free = self.freespace(cfg, s, r, &held);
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
        if let Some(v) = self.blocker_cache.borrow().get(&key) {
            return v.clone();
        }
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
        let result = match best {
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
        };
        self.blocker_cache.borrow_mut().insert(key, result.clone());
        result
    }

    /// Decides a contract on a configuration. Arguments are already evaluated.
    pub fn check(&self, kind: ContractKind, args: &[Value], cfg: &Config) -> bool {
        let ok = self.decide(kind, args, cfg).unwrap_or(false);
        let mut stats = self.stats.borrow_mut();
        let name = crate::builtins::contract_sig(kind).name.to_string();
        let c = stats.per_provider.entry(name).or_default();
        c.calls += 1;
        c.successes += u64::from(ok);
        ok
    }

    fn decide(&self, kind: ContractKind, args: &[Value], cfg: &Config) -> Option<bool> {
        let w = self.world;
        let pose = |i: usize| args.get(i).and_then(Value::as_pose);
        let real = |i: usize| args.get(i).and_then(Value::as_real);
        Some(match kind {
            ContractKind::Motion => {
                let s = self.body(args.get(1)?)?;
                let (from, to) = (pose(2)?, pose(3)?);
                let r = w.robot.radius;
                match self.mode {
                    Mode::Global => self.freespace(cfg, s, r, &[]).same_component(
                        from.xy(),
                        to.xy(),
                        COMPONENT_TOL,
                    ),
                    Mode::Local => {
                        self.sweep_world(cfg, s, &[])
                            .capsule_free(from.xy(), to.xy(), r)
                    }
                }
            }
            ContractKind::Carry => {
                let s = self.body(args.get(1)?)?;
                let m = self.body(args.get(2)?)?;
                // Bodies standing on the object would have to travel with it: not modelled,
                // so such an object is not pushed.
                if cfg.robot_on == m || cfg.on.contains(&Some(m)) {
                    return Some(false);
                }
                let (rfrom, mfrom, mto) = (pose(3)?, pose(4)?, pose(5)?);
                let object = w.bodies[m].polygon.transformed(&mfrom);
                let (local, radius) = pair_disk(w, &rfrom, &object);
                let rto = mto.compose(&mfrom.relative(&rfrom));
                let (a, b) = (rfrom.apply(local), rto.apply(local));
                match self.mode {
                    Mode::Global => {
                        self.freespace(cfg, s, radius, &[m])
                            .same_component(a, b, COMPONENT_TOL)
                    }
                    Mode::Local => self.sweep_world(cfg, s, &[m]).capsule_free(a, b, radius),
                }
            }
            ContractKind::Jump => {
                let (from, to) = (self.body(args.get(1)?)?, self.body(args.get(2)?)?);
                let (t, l) = (pose(3)?, pose(4)?);
                let (h, d) = (real(5)?, real(6)?);
                from != to
                    && (w.bodies[to].z - w.bodies[from].z).abs() <= h + 1e-9
                    && t.distance_xy(&l) <= d + 1e-9
            }
            ContractKind::Clear | ContractKind::Within => {
                let agent = args.first()?.as_obj()?;
                let s = self.body(args.get(1)?)?;
                let p = pose(2)?;
                let support = footprint(w, cfg, s);
                let only_static = kind == ContractKind::Within;
                let me = self.body(&args[0]);
                let shape = match me {
                    Some(b) => Some(w.bodies[b].polygon.transformed(&p)),
                    None if agent == 0 => None,
                    None => return None,
                };
                let inside = match &shape {
                    Some(poly) => geometry::polygon_inside_polygon(poly, &support),
                    None => geometry::disk_inside_polygon(p.xy(), w.robot.radius, &support),
                };
                if !inside {
                    return Some(false);
                }
                for o in 0..w.bodies.len() {
                    if cfg.on[o] != Some(s)
                        || Some(o) == me
                        || (only_static && w.bodies[o].role == Role::Movable)
                    {
                        continue;
                    }
                    // The robot's own load travels with it.
                    if me.is_none() && cfg.holding == Some(o) {
                        continue;
                    }
                    let op = footprint(w, cfg, o);
                    let clear = match &shape {
                        Some(poly) => !geometry::polygons_overlap(poly, &op),
                        None => geometry::disk_clear_of_polygon(p.xy(), w.robot.radius, &op),
                    };
                    if !clear {
                        return Some(false);
                    }
                }
                if let (Some(poly), false) = (&shape, only_static) {
                    if cfg.robot_on == s
                        && cfg.holding != me
                        && !geometry::disk_clear_of_polygon(cfg.robot.xy(), w.robot.radius, poly)
                    {
                        return Some(false);
                    }
                }
                true
            }
            ContractKind::Touching => {
                let m = self.body(args.get(1)?)?;
                let p = pose(2)?;
                let d = footprint(w, cfg, m).distance_to_point(p.xy()) - w.robot.radius;
                (-geometry::TOUCH_TOL..=GRIP_DISTANCE).contains(&d)
            }
            ContractKind::InRegion => {
                let agent = args.first()?.as_obj()?;
                let p = pose(1)?;
                let ObjectKind::Region(ri) = w.object_kind(args.get(2)?.as_obj()?)? else {
                    return None;
                };
                let region = &w.regions[ri].polygon;
                match self.body(&args[0]) {
                    Some(b) => geometry::polygon_inside_polygon(
                        &w.bodies[b].polygon.transformed(&p),
                        region,
                    ),
                    None if agent == 0 => {
                        geometry::disk_inside_polygon(p.xy(), w.robot.radius, region)
                    }
                    None => return None,
                }
            }
            ContractKind::Near => pose(0)?.distance_xy(&pose(1)?) <= real(2)? + 1e-9,
        })
    }
}

/// The objects (robot or movable bodies) that must move before a contract can hold, judged
/// from where they are now (the geometric part of the relaxed heuristic): `Some(objects)` if
/// the contract cannot hold with everything where it is, `None` if it may.
///
/// For `jump`: the robot's disk lies inside both the take-off and the landing body, so the
/// centres are at least `gap + 2r` apart when the footprints are `gap > 0` apart, and at least
/// `dist(take-off, landing body) + r` apart when the take-off is outside the landing body.
/// `gap(a, b)` gives the distance between the footprints of bodies a and b in `cfg`.
pub fn relaxed_blockers(
    kind: ContractKind,
    args: &[Option<Value>],
    world: &World,
    cfg: &Config,
    gap: &dyn Fn(usize, usize) -> f64,
) -> Option<Vec<usize>> {
    if kind != ContractKind::Jump {
        return None;
    }
    let body = |i: usize| -> Option<usize> {
        match world.object_kind(args.get(i)?.as_ref()?.as_obj()?)? {
            ObjectKind::Body(b) => Some(b),
            _ => None,
        }
    };
    let (from, to) = (body(1)?, body(2)?);
    let d = args.get(6)?.as_ref()?.as_real()?;
    let r = world.robot.radius;
    let mut movers = vec![];
    let gap = gap(from, to);
    if gap > 0.0 && gap + 2.0 * r > d + 1e-9 {
        movers.extend(
            [from, to]
                .into_iter()
                .filter(|b| world.bodies[*b].role == Role::Movable)
                .map(|b| world.object_of_body(b)),
        );
    }
    if let Some(t) = args
        .get(3)
        .and_then(|v| v.as_ref())
        .and_then(Value::as_pose)
    {
        // Cheap bound first: the distance to the footprint's circumscribed disk.
        let to_pose = cfg.poses[to];
        let local = to_pose.inverse().apply(t.xy());
        let bound = (local[0].powi(2) + local[1].powi(2)).sqrt()
            - world.bodies[to].polygon.circumradius_about([0.0, 0.0]);
        let dt = if bound + r > d + 1e-9 {
            bound
        } else {
            world.bodies[to].polygon.distance_to_point(local)
        };
        if dt > 0.0 && dt + r > d + 1e-9 {
            movers.push(0);
        }
    }
    (!movers.is_empty()).then_some(movers)
}

/// Proves from static facts alone (heights, footprints of bodies that never move) that a
/// contract can never hold for these arguments (`None` = unknown). Returns the reason.
pub fn relaxed_impossible(
    kind: ContractKind,
    args: &[Option<Value>],
    world: &World,
) -> Option<String> {
    let body = |i: usize| -> Option<usize> {
        match world.object_kind(args.get(i)?.as_ref()?.as_obj()?)? {
            ObjectKind::Body(b) => Some(b),
            _ => None,
        }
    };
    let real = |i: usize| args.get(i)?.as_ref()?.as_real();
    match kind {
        ContractKind::Jump => {
            let (from, to) = (body(1)?, body(2)?);
            let (fb, tb) = (&world.bodies[from], &world.bodies[to]);
            if from == to {
                return Some(format!("`{}` is both take-off and landing", fb.name));
            }
            if let Some(h) = real(5) {
                let dz = (tb.z - fb.z).abs();
                if dz > h + 1e-9 {
                    return Some(format!("height difference {dz:.3} between `{}` (z = {}) and `{}` (z = {}) exceeds max-height {h:.3}", fb.name, fb.z, tb.name, tb.z));
                }
            }
            if let Some(d) = real(6) {
                if fb.role != Role::Movable && tb.role != Role::Movable {
                    // Both disks of the robot (take-off and landing) lie inside the footprints.
                    let gap = geometry::polygon_distance(
                        &fb.polygon.transformed(&fb.pose),
                        &tb.polygon.transformed(&tb.pose),
                    );
                    let r = world.robot.radius;
                    if gap > 0.0 && gap + 2.0 * r > d + 1e-9 {
                        return Some(format!(
                            "`{}` and `{}` are {gap:.3} apart: with the robot's radius {r} the jump spans at least {:.3}, more than max-distance {d:.3}",
                            fb.name,
                            tb.name,
                            gap + 2.0 * r
                        ));
                    }
                }
            }
            supports_robot(world, to)
        }
        ContractKind::Motion | ContractKind::Clear | ContractKind::Within => {
            let s = body(1)?;
            // The robot cannot stand on a body too small for its disk.
            let agent_is_robot = args.first()?.as_ref()?.as_obj()? == 0;
            if agent_is_robot || kind == ContractKind::Motion {
                return supports_robot(world, s);
            }
            None
        }
        _ => None,
    }
}

fn supports_robot(world: &World, s: usize) -> Option<String> {
    let b = &world.bodies[s];
    let f = Freespace::compute(&b.polygon, world.robot.radius, &[]);
    f.components().is_empty().then(|| {
        format!(
            "the robot (radius {}) does not fit on `{}`",
            world.robot.radius, b.name
        )
    })
}
