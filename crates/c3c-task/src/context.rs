//! The per-run context contract providers decide in: the world, the contract mode, the caches
//! of freespace decompositions and sweep worlds (per configuration of the obstacles), a memo
//! for per-state relaxations, and the counters of provider calls.

use super::provider::{Contract, Mode};
use super::Config;
use crate::FastMap as HashMap;
use c3c_geometry::layered::{LayeredFreespace, PairShape};
use c3c_geometry::{
    self as geometry, Freespace, FreespaceBase, FreespaceSpec, Polygon, Pose, SweepWorld,
};
use c3c_model::world::{Role, World};
use serde::Serialize;
use std::cell::RefCell;
use std::sync::Arc;

/// Tolerance for locating a point in a freespace component (points on a boundary count).
pub const COMPONENT_TOL: f64 = 1e-6;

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
/// The support, the pair's shape with its base heading and resolution, and the obstacles.
type LayeredKey = (usize, Vec<i64>, Vec<(usize, [i64; 3])>);
/// A contract, its arguments (on the 1e-9 grid) and the configuration's id ([`ConfigIds`]).
type DecisionKey = (&'static str, ArgsKey, u32);
/// A decision's arguments on the 1e-9 grid (most fit on the stack).
type ArgsKey = smallvec::SmallVec<[i64; 16]>;
/// A support, a radius, the bodies left out, and the configuration's id: the freespace of an
/// exact configuration, found without building its obstacle key.
type FreespaceByConfig = (usize, u64, Vec<usize>, u32);
/// A per-state relaxation's answer, per (provider, what the answer depends on).
type Memo = HashMap<(&'static str, Vec<i64>), Option<Vec<usize>>>;

/// A pose on the 1e-9 grid the caches key on.
pub fn pose_key(p: &Pose) -> [i64; 3] {
    let q = |x: f64| (x * 1e9).round() as i64;
    [q(p.x), q(p.y), q(geometry::normalize_angle(p.theta))]
}

/// The world footprint of a body in a configuration.
pub fn footprint(world: &World, cfg: &Config, b: usize) -> Polygon {
    world.bodies[b].polygon.transformed(&cfg.poses[b])
}

/// Configurations by id: each distinct configuration (the robot's pose, support and grasp,
/// every movable body's pose and support, on the caches' 1e-9 grid) gets a number the first
/// time it is seen, so that decisions and memos name a configuration by its id instead of
/// hashing it again. The bodies that are not movable are left out: in one world they stand
/// where the world puts them in every configuration, and a world whose fixed bodies change
/// drops every entry keyed by an id ([`Caches::forget`]). An id is only meaningful with the map
/// that gave it (a [`Caches`] carries both).
#[derive(Clone)]
pub struct ConfigIds {
    ids: HashMap<Vec<i64>, u32>,
    /// Which map this is: a number no other map of the process has, so that what is keyed by
    /// its ids elsewhere (the samplers' certificate verdicts) can tell them apart.
    token: u64,
}

impl Default for ConfigIds {
    fn default() -> Self {
        static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);
        ConfigIds {
            ids: HashMap::default(),
            token: NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
        }
    }
}

impl ConfigIds {
    fn id(&mut self, movables: &[usize], cfg: &Config) -> u32 {
        let n = u32::try_from(self.ids.len()).unwrap_or(u32::MAX);
        *self.ids.entry(config_key(movables, cfg)).or_insert(n)
    }
}

/// What tells configurations of one world apart ([`ConfigIds`]): the robot, and the pose and
/// support of each movable body (`movables`, in order).
#[derive(Clone, Debug, PartialEq)]
struct Fingerprint {
    robot: Pose,
    robot_on: usize,
    holding: Option<usize>,
    bodies: usize,
    movables: Vec<(Pose, Option<usize>)>,
}

impl Fingerprint {
    fn of(movables: &[usize], cfg: &Config) -> Fingerprint {
        Fingerprint {
            robot: cfg.robot,
            robot_on: cfg.robot_on,
            holding: cfg.holding,
            bodies: cfg.poses.len(),
            movables: movables
                .iter()
                .filter_map(|&b| Some((*cfg.poses.get(b)?, *cfg.on.get(b)?)))
                .collect(),
        }
    }

    /// `cfg` has this fingerprint.
    fn matches(&self, movables: &[usize], cfg: &Config) -> bool {
        self.robot == cfg.robot
            && self.robot_on == cfg.robot_on
            && self.holding == cfg.holding
            && self.bodies == cfg.poses.len()
            && self.movables.len() == movables.len()
            && movables
                .iter()
                .zip(&self.movables)
                .all(|(&b, (p, on))| cfg.poses.get(b) == Some(p) && cfg.on.get(b) == Some(on))
    }
}

/// The geometric caches of a context (freespace decompositions and sweep worlds, per obstacle
/// configuration), taken out of one context and handed to the next by a caller that keeps a
/// world warm across queries (`c3c_search::query`). They stay valid while every body keeps its
/// index and its geometry (polygon, support): poses are part of the keys.
#[derive(Default)]
pub struct Caches {
    freespace: HashMap<ObstacleKey, Arc<Freespace>>,
    sweeps: HashMap<ObstacleKey, Arc<SweepWorld>>,
    layered: HashMap<LayeredKey, Arc<LayeredFreespace>>,
    /// Contract decisions per (contract, arguments, configuration), when remembered.
    decisions: Option<HashMap<DecisionKey, bool>>,
    /// The ids the keys of `decisions`, `by_config` and `memo` use.
    configs: ConfigIds,
    by_config: HashMap<FreespaceByConfig, Arc<Freespace>>,
    /// The per-state relaxations' answers (with remembered decisions only: they hold while the
    /// geometry does).
    memo: Option<Memo>,
}

impl Caches {
    /// Caches that also remember every contract decision (a decision is a function of the
    /// contract, its arguments, the configuration, the mode and the world's geometry, so it
    /// stays valid while the geometry does). For a planner kept warm across queries; a
    /// validator decides afresh and never uses them.
    pub fn remembering_decisions() -> Caches {
        Caches {
            decisions: Some(HashMap::default()),
            memo: Some(HashMap::default()),
            ..Caches::default()
        }
    }

    /// Freespace decompositions and sweep worlds held.
    pub fn len(&self) -> usize {
        self.freespace.len() + self.sweeps.len() + self.layered.len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Forgets the remembered contract decisions (the objects or the regions changed).
    pub fn forget_decisions(&mut self) {
        if let Some(d) = &mut self.decisions {
            d.clear();
        }
        if let Some(m) = &mut self.memo {
            m.clear();
        }
        // A new map of ids, with a new token: nothing keyed by the old ids applies any more.
        self.configs = ConfigIds::default();
        self.by_config.clear();
    }

    /// Drops every entry that involves a body in `changed` (as the support or as an obstacle),
    /// and, when something changed, every entry keyed by a configuration's id. A body that is
    /// not movable counts as changed when its pose changes too ([`ConfigIds`]).
    pub fn forget(&mut self, changed: &[usize]) {
        let keep = |k: &ObstacleKey| !k.2.iter().any(|(b, _)| changed.contains(b));
        self.freespace.retain(|k, _| keep(k));
        self.sweeps.retain(|k, _| keep(k));
        self.layered
            .retain(|k, _| !k.2.iter().any(|(b, _)| changed.contains(b)));
        if !changed.is_empty() {
            self.forget_decisions();
        }
    }
}

/// The context of one planning run (or one validation, or one view), with its caches and
/// counters.
pub struct ContractContext<'w> {
    pub world: &'w World,
    pub mode: Mode,
    freespace: RefCell<HashMap<ObstacleKey, Arc<Freespace>>>,
    sweeps: RefCell<HashMap<ObstacleKey, Arc<SweepWorld>>>,
    /// The free area among the fixed bodies of a support (its key lists the support and those
    /// bodies), from which each configuration of the movable ones is one difference away.
    bases: RefCell<HashMap<ObstacleKey, Arc<FreespaceBase>>>,
    layered: RefCell<HashMap<LayeredKey, Arc<LayeredFreespace>>>,
    memo: RefCell<Memo>,
    decisions: RefCell<Option<HashMap<DecisionKey, bool>>>,
    configs: RefCell<ConfigIds>,
    /// The world's movable bodies (what tells configurations apart, with the robot).
    movables: Vec<usize>,
    /// The last two configurations given an id, with their ids (the search alternates between
    /// a state and its successor).
    recent: RefCell<[Option<(Fingerprint, u32)>; 2]>,
    by_config: RefCell<HashMap<FreespaceByConfig, Arc<Freespace>>>,
    pub stats: RefCell<ContractStats>,
}

impl<'w> ContractContext<'w> {
    pub fn new(world: &'w World, mode: Mode) -> ContractContext<'w> {
        ContractContext {
            world,
            mode,
            freespace: RefCell::new(HashMap::default()),
            sweeps: RefCell::new(HashMap::default()),
            bases: RefCell::new(HashMap::default()),
            layered: RefCell::new(HashMap::default()),
            memo: RefCell::new(HashMap::default()),
            decisions: RefCell::new(None),
            configs: RefCell::new(ConfigIds::default()),
            movables: (0..world.bodies.len())
                .filter(|b| world.bodies[*b].role == Role::Movable)
                .collect(),
            recent: RefCell::new([None, None]),
            by_config: RefCell::new(HashMap::default()),
            stats: RefCell::new(ContractStats::default()),
        }
    }

    /// A context that starts from the geometric caches of an earlier one (see [`Caches`]).
    pub fn with_caches(world: &'w World, mode: Mode, caches: Caches) -> ContractContext<'w> {
        let cx = ContractContext::new(world, mode);
        *cx.freespace.borrow_mut() = caches.freespace;
        *cx.sweeps.borrow_mut() = caches.sweeps;
        *cx.layered.borrow_mut() = caches.layered;
        *cx.decisions.borrow_mut() = caches.decisions;
        *cx.configs.borrow_mut() = caches.configs;
        *cx.by_config.borrow_mut() = caches.by_config;
        if let Some(m) = caches.memo {
            *cx.memo.borrow_mut() = m;
        }
        cx
    }

    /// A copy of the geometric caches (the entries are shared, not recomputed), without the
    /// remembered decisions: for a validator of the plan this context planned, which then
    /// finds every freespace the search computed and still decides every contract afresh.
    pub fn geometry_caches(&self) -> Caches {
        Caches {
            freespace: self.freespace.borrow().clone(),
            sweeps: self.sweeps.borrow().clone(),
            layered: self.layered.borrow().clone(),
            decisions: None,
            configs: self.configs.borrow().clone(),
            by_config: self.by_config.borrow().clone(),
            memo: None,
        }
    }

    /// The geometric caches, for the next context of the same world.
    pub fn into_caches(self) -> Caches {
        let decisions = self.decisions.into_inner();
        // The memo is kept only where decisions are (a warm planner's caches).
        let memo = decisions.is_some().then(|| self.memo.into_inner());
        Caches {
            freespace: self.freespace.into_inner(),
            sweeps: self.sweeps.into_inner(),
            layered: self.layered.into_inner(),
            decisions,
            configs: self.configs.into_inner(),
            by_config: self.by_config.into_inner(),
            memo,
        }
    }

    /// The id of a configuration ([`ConfigIds`]): the same for configurations equal on the
    /// caches' 1e-9 grid.
    pub fn config_id(&self, cfg: &Config) -> u32 {
        {
            let recent = self.recent.borrow();
            let seen = recent
                .iter()
                .flatten()
                .find(|(f, _)| f.matches(&self.movables, cfg));
            if let Some((_, id)) = seen {
                return *id;
            }
        }
        let id = self.configs.borrow_mut().id(&self.movables, cfg);
        let mut recent = self.recent.borrow_mut();
        recent[1] = recent[0].take();
        recent[0] = Some((Fingerprint::of(&self.movables, cfg), id));
        id
    }

    /// The token of the map that gives this context's configuration ids ([`ConfigIds`]): two
    /// ids are comparable only under the same token. A token changes with the map, so it is
    /// also a change of everything the caches hold (a new `Caches`, or one whose geometry was
    /// forgotten since is the same map).
    pub fn config_token(&self) -> u64 {
        self.configs.borrow().token
    }

    /// Counts a decision of `contract` as [`ContractContext::check`] does, for a caller that
    /// remembered the answer itself (the samplers' certificate verdicts), so that the counts
    /// are those of a run that asked.
    pub fn count(&self, contract: &'static str, ok: bool) {
        self.count_many(contract, 1, u64::from(ok));
    }

    /// Counts `calls` decisions of `contract`, `successes` of which held (as
    /// [`ContractContext::count`] that many times).
    pub fn count_many(&self, contract: &'static str, calls: u64, successes: u64) {
        let mut stats = self.stats.borrow_mut();
        let c = match stats.per_provider.get_mut(contract) {
            Some(c) => c,
            None => stats.per_provider.entry(contract.to_string()).or_default(),
        };
        c.calls += calls;
        c.successes += successes;
    }

    /// Decides a contract on a configuration (arguments evaluated) and counts the call.
    pub fn check(&self, contract: &dyn Contract, args: &[Value], cfg: &Config) -> bool {
        let key = self.decisions.borrow().is_some().then(|| {
            (
                contract.signature().name,
                args_key(args),
                self.config_id(cfg),
            )
        });
        let known = key
            .as_ref()
            .and_then(|k| self.decisions.borrow().as_ref()?.get(k).copied());
        let ok = match known {
            Some(ok) => ok,
            None => {
                let ok = contract.decide(self, args, cfg).unwrap_or(false);
                if let (Some(k), Some(d)) = (key, self.decisions.borrow_mut().as_mut()) {
                    d.insert(k, ok);
                }
                ok
            }
        };
        self.count(contract.signature().name, ok);
        ok
    }

    /// The body an object value names, if it names one.
    pub fn body(&self, v: &Value) -> Option<usize> {
        body_of(self.world, v)
    }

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
    ) -> Arc<Freespace> {
        let exact = (
            support,
            radius.to_bits(),
            except.to_vec(),
            self.config_id(cfg),
        );
        if let Some(f) = self.by_config.borrow().get(&exact) {
            self.stats.borrow_mut().freespace_cache_hits += 1;
            return f.clone();
        }
        let key = (
            support,
            radius.to_bits(),
            self.obstacle_key(cfg, support, except),
        );
        if let Some(f) = self.freespace.borrow().get(&key).cloned() {
            self.stats.borrow_mut().freespace_cache_hits += 1;
            self.by_config.borrow_mut().insert(exact, f.clone());
            return f;
        }
        // The fixed bodies' part is computed once per support and radius; only the movable
        // bodies are cut from it for each configuration (incremental when one of them moves).
        let (fixed, movable): (Vec<_>, Vec<_>) = key.2[1..]
            .iter()
            .copied()
            .partition(|(b, _)| self.world.bodies[*b].role != Role::Movable);
        let base_key = (
            support,
            radius.to_bits(),
            std::iter::once(key.2[0]).chain(fixed).collect::<Vec<_>>(),
        );
        let base = self.bases.borrow().get(&base_key).cloned();
        let base = base.unwrap_or_else(|| {
            let polys = self.obstacle_polygons(cfg, &base_key.2);
            let b = Arc::new(FreespaceBase::new(
                &FreespaceSpec::contract(radius),
                &footprint(self.world, cfg, support),
                &polys,
            ));
            self.bases.borrow_mut().insert(base_key, b.clone());
            b
        });
        let polys: Vec<Polygon> = movable
            .iter()
            .map(|(b, _)| footprint(self.world, cfg, *b))
            .collect();
        let f = Arc::new(base.with_obstacles(&polys));
        self.stats.borrow_mut().freespace_computations += 1;
        self.freespace.borrow_mut().insert(key, f.clone());
        self.by_config.borrow_mut().insert(exact, f.clone());
        f
    }

    /// The layered freespace of `pair` on `support` from heading `base` with `headings` layers
    /// ([`LayeredFreespace`]), cached per obstacle configuration (and pair, base and
    /// resolution); a computation counts as one in `freespace_computations`.
    pub fn layered(
        &self,
        cfg: &Config,
        support: usize,
        except: &[usize],
        pair: &PairShape,
        base: f64,
        headings: usize,
    ) -> Arc<LayeredFreespace> {
        let mut shape = pair.key();
        shape.push((geometry::normalize_angle(base) * 1e9).round() as i64);
        shape.push(headings as i64);
        let key = (support, shape, self.obstacle_key(cfg, support, except));
        if let Some(f) = self.layered.borrow().get(&key) {
            self.stats.borrow_mut().freespace_cache_hits += 1;
            return f.clone();
        }
        let polys = self.obstacle_polygons(cfg, &key.2);
        let f = Arc::new(LayeredFreespace::compute(
            &footprint(self.world, cfg, support),
            pair,
            &polys,
            base,
            headings,
        ));
        self.stats.borrow_mut().freespace_computations += 1;
        self.layered.borrow_mut().insert(key, f.clone());
        f
    }

    /// The footprints of the bodies on `support` in `cfg`, except those in `except`.
    pub fn obstacles(&self, cfg: &Config, support: usize, except: &[usize]) -> Vec<Polygon> {
        let key = self.obstacle_key(cfg, support, except);
        self.obstacle_polygons(cfg, &key)
    }

    /// The swept-collision world of `support` (its obstacles as convex pieces), cached per
    /// obstacle configuration.
    pub fn sweep_world(&self, cfg: &Config, support: usize, except: &[usize]) -> Arc<SweepWorld> {
        let key = (support, 0, self.obstacle_key(cfg, support, except));
        if let Some(f) = self.sweeps.borrow().get(&key) {
            return f.clone();
        }
        let polys = self.obstacle_polygons(cfg, &key.2);
        let f = Arc::new(SweepWorld::new(
            &footprint(self.world, cfg, support),
            &polys,
        ));
        self.stats.borrow_mut().sweep_worlds += 1;
        self.sweeps.borrow_mut().insert(key, f.clone());
        f
    }

    /// A memo for per-state relaxations: the answer of `provider` for `key` (everything the
    /// answer depends on), computed by `f` once.
    pub fn memo(
        &self,
        provider: &'static str,
        key: Vec<i64>,
        f: impl FnOnce() -> Option<Vec<usize>>,
    ) -> Option<Vec<usize>> {
        let key = (provider, key);
        if let Some(v) = self.memo.borrow().get(&key) {
            return v.clone();
        }
        let v = f();
        self.memo.borrow_mut().insert(key, v.clone());
        v
    }
}

use super::Value;

/// A contract decision's arguments on the caches' 1e-9 grid (with the configuration's id, what
/// the decision depends on besides the world).
fn args_key(args: &[Value]) -> ArgsKey {
    let mut k = ArgsKey::new();
    for a in args {
        match a {
            Value::Unset => k.push(0),
            Value::None => k.push(1),
            Value::Obj(o) => k.extend([2, *o as i64]),
            Value::Pose(p) => {
                k.push(3);
                k.extend(pose_key(p));
            }
            Value::Real(r) => k.extend([4, r.to_bits() as i64]),
        }
    }
    k
}

/// A configuration on the caches' 1e-9 grid: the robot's pose, support and grasp, every
/// movable body's pose and support ([`ConfigIds`]).
fn config_key(movables: &[usize], cfg: &Config) -> Vec<i64> {
    let mut k = Vec::with_capacity(6 + 5 * movables.len());
    k.extend(pose_key(&cfg.robot));
    k.push(cfg.robot_on as i64);
    k.push(cfg.holding.map_or(-1, |h| h as i64));
    k.push(cfg.poses.len() as i64);
    for &b in movables {
        if let (Some(p), Some(on)) = (cfg.poses.get(b), cfg.on.get(b)) {
            k.push(b as i64);
            k.extend(pose_key(p));
            k.push(on.map_or(-1, |s| s as i64));
        }
    }
    k
}

/// The body an object value names, if it names one.
pub fn body_of(world: &World, v: &Value) -> Option<usize> {
    match world.object_kind(v.as_obj()?)? {
        c3c_model::world::ObjectKind::Body(b) => Some(b),
        _ => None,
    }
}
