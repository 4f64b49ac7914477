//! Sampler providers: where continuous action parameters come from.
//!
//! Samples are drawn per body (or per pair of bodies) independently, as the paper's Theorem 1
//! allows, in the frame of the body they are attached to (a support, a grasped object), so the
//! same samples serve every configuration of the other bodies. Each key (sampler, inputs) owns
//! a seeded generator: the i-th sample of a key is the same whatever order the search asks in.
//!
//! Invariant: every pose a sampler returns satisfies the facts it certifies in the
//! configuration it was asked in: candidates are filtered with the certifying contract, so a
//! certificate is never a promise the code does not check.

use crate::builtins::{ContractKind, SamplerKind};
use crate::compile::{Config, Value};
use crate::contracts::{footprint, Providers};
use crate::geometry::{Point, Polygon, Pose};
use crate::model::world::{ObjectKind, World};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use serde::Serialize;
use std::cell::RefCell;
use std::collections::{BTreeMap, HashMap};
use std::f64::consts::PI;
use std::hash::{Hash, Hasher};

/// Gap between the robot's disk and an object's edge at a grasp contact.
pub const GRIP_STANDOFF: f64 = 0.01;
/// Attempts per requested sample before a key is declared exhausted for that count.
pub const ATTEMPTS_PER_SAMPLE: usize = 30;

#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct SamplerCount {
    /// Times the search asked the sampler for samples.
    pub calls: u64,
    /// Calls that returned at least one sample.
    pub successes: u64,
    /// Candidate poses drawn.
    pub drawn: u64,
    /// Samples returned (after the certified facts were checked).
    pub returned: u64,
}

#[derive(Hash, PartialEq, Eq, Clone, Debug)]
struct Key {
    /// The sampler's name, not its index, so that declaration order does not change samples.
    sampler: String,
    /// Which stream of a mixed sampler (placement = uniform + near edges).
    variant: u8,
    inputs: Vec<i64>,
    /// Configuration the samples depend on (empty for samples in a body frame).
    context: Vec<i64>,
}

struct Stream {
    rng: ChaCha8Rng,
    /// Candidates in the stream's frame.
    candidates: Vec<Pose>,
    attempts: usize,
    /// For contact samples: the next edge to place a contact on.
    cursor: usize,
}

pub struct Samplers<'w> {
    world: &'w World,
    seed: u64,
    streams: RefCell<HashMap<Key, Stream>>,
    drawn_total: std::cell::Cell<u64>,
    limit: Option<u64>,
    pub stats: RefCell<BTreeMap<String, SamplerCount>>,
}

/// FNV-1a: a fixed hash, so that `--seed` gives the same samples on every build (the
/// standard library's hasher may change between Rust versions).
struct Fnv1a(u64);

impl Default for Fnv1a {
    fn default() -> Self {
        Fnv1a(0xcbf2_9ce4_8422_2325)
    }
}

impl Hasher for Fnv1a {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.0 ^= u64::from(*b);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }
}

fn q(x: f64) -> i64 {
    (x * 1e9).round() as i64
}

fn pose_key(p: &Pose) -> [i64; 3] {
    [q(p.x), q(p.y), q(crate::geometry::normalize_angle(p.theta))]
}

fn value_key(v: &Value) -> i64 {
    match v {
        Value::Obj(o) => *o as i64,
        Value::Real(r) => q(*r),
        Value::None => -1,
        _ => -2,
    }
}

/// A point chosen uniformly on the boundary of a polygon, with the outward normal there.
fn boundary_point(rng: &mut ChaCha8Rng, poly: &Polygon) -> (Point, Point) {
    let n = poly.points.len();
    let lens: Vec<f64> = (0..n)
        .map(|i| {
            let (a, b) = (poly.points[i], poly.points[(i + 1) % n]);
            ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt()
        })
        .collect();
    let total: f64 = lens.iter().sum();
    let mut t = rng.random::<f64>() * total;
    for (i, len) in lens.iter().enumerate() {
        if t <= *len || i == n - 1 {
            let (a, b) = (poly.points[i], poly.points[(i + 1) % n]);
            let f = if *len > 0.0 {
                (t / len).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let l = len.max(1e-12);
            // Counter-clockwise ring: the outward normal is the edge direction turned clockwise.
            let normal = [(b[1] - a[1]) / l, -(b[0] - a[0]) / l];
            return ([a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])], normal);
        }
        t -= len;
    }
    (poly.points[0], [1.0, 0.0])
}

fn uniform_in(rng: &mut ChaCha8Rng, poly: &Polygon) -> Option<Point> {
    let (lo, hi) = poly.bounding_box();
    for _ in 0..50 {
        let p = [
            lo[0] + rng.random::<f64>() * (hi[0] - lo[0]),
            lo[1] + rng.random::<f64>() * (hi[1] - lo[1]),
        ];
        if poly.contains_point(p) {
            return Some(p);
        }
    }
    None
}

fn angle(rng: &mut ChaCha8Rng) -> f64 {
    rng.random::<f64>() * 2.0 * PI - PI
}

impl<'w> Samplers<'w> {
    pub fn new(world: &'w World, seed: u64) -> Samplers<'w> {
        Samplers {
            world,
            seed,
            streams: RefCell::new(HashMap::new()),
            drawn_total: std::cell::Cell::new(0),
            limit: None,
            stats: RefCell::new(BTreeMap::new()),
        }
    }

    fn body(&self, v: &Value) -> Option<usize> {
        match self.world.object_kind(v.as_obj()?)? {
            ObjectKind::Body(b) => Some(b),
            _ => None,
        }
    }

    /// Up to `n` samples of sampler `id` (a domain sampler, bound to `kind`) for these inputs,
    /// in the world frame of configuration `cfg`, each satisfying what the sampler certifies.
    /// `placement` mixes `n` uniform samples with `n` samples next to edges (of the support and
    /// of the bodies on it), where take-offs, contacts and tight placements are, and `n` samples
    /// inside each region of the problem that lies on the support (goal-directed).
    #[allow(clippy::too_many_arguments)]
    pub fn sample(
        &self,
        id: usize,
        name: &str,
        kind: SamplerKind,
        inputs: &[Value],
        cfg: &Config,
        n: usize,
        providers: &Providers,
    ) -> Vec<Pose> {
        let (mut candidates, mut drawn) = self.stream(id, name, 0, kind, inputs, cfg, n);
        if kind == SamplerKind::Placement {
            let gap = Value::Real(2.0 * self.world.robot.radius);
            let adj_inputs = [inputs[0], inputs[1], gap];
            let (more, d) = self.stream(
                id,
                name,
                1,
                SamplerKind::AdjacentPlacement,
                &adj_inputs,
                cfg,
                n,
            );
            candidates.extend(more);
            drawn += d;
            // Goal-directed: samples inside the regions that lie on this support.
            if let Some(s) = inputs.get(1).and_then(|v| self.body(v)) {
                for (ri, region) in self.world.regions.iter().enumerate() {
                    if region.on == Some(s) {
                        let obj = Value::Obj(1 + self.world.bodies.len() + ri);
                        let (more, d) = self.stream(
                            id,
                            name,
                            2,
                            SamplerKind::RegionPlacement,
                            &[inputs[0], obj],
                            cfg,
                            n,
                        );
                        candidates.extend(more);
                        drawn += d;
                    }
                }
            }
        }
        let certify = match kind {
            SamplerKind::Contact => ContractKind::Touching,
            SamplerKind::RegionPlacement => ContractKind::InRegion,
            _ => ContractKind::Within,
        };
        let mut out = vec![];
        for p in candidates {
            let args: Vec<Value> = match kind {
                SamplerKind::Contact => vec![inputs[0], inputs[1], Value::Pose(p)],
                SamplerKind::RegionPlacement => vec![inputs[0], Value::Pose(p), inputs[1]],
                SamplerKind::Landing => vec![inputs[0], inputs[2], Value::Pose(p)],
                _ => vec![inputs[0], inputs[1], Value::Pose(p)],
            };
            if providers.check(certify, &args, cfg) {
                out.push(p);
            }
        }
        let mut stats = self.stats.borrow_mut();
        let s = stats.entry(name.to_string()).or_default();
        s.calls += 1;
        s.successes += u64::from(!out.is_empty());
        s.drawn += drawn;
        s.returned += out.len() as u64;
        out
    }

    /// The first `n` candidates of one stream, in the world frame, and how many were drawn now.
    #[allow(clippy::too_many_arguments)]
    fn stream(
        &self,
        id: usize,
        name: &str,
        variant: u8,
        kind: SamplerKind,
        inputs: &[Value],
        cfg: &Config,
        n: usize,
    ) -> (Vec<Pose>, u64) {
        let w = self.world;
        // Frame in which candidates are stored, and the context they depend on.
        let (frame, context): (Pose, Vec<i64>) = match kind {
            SamplerKind::Placement => match inputs.get(1).and_then(|v| self.body(v)) {
                Some(s) => (cfg.poses[s], vec![]),
                None => return (vec![], 0),
            },
            SamplerKind::Contact => match inputs.get(1).and_then(|v| self.body(v)) {
                Some(m) => (cfg.poses[m], vec![]),
                None => return (vec![], 0),
            },
            SamplerKind::RegionPlacement => (Pose::identity(), vec![]),
            SamplerKind::Landing | SamplerKind::Takeoff => {
                let mut ctx = vec![];
                for v in &inputs[1..inputs.len().min(3)] {
                    if let Some(b) = self.body(v) {
                        ctx.extend(pose_key(&cfg.poses[b]));
                    }
                }
                (Pose::identity(), ctx)
            }
            SamplerKind::AdjacentPlacement => {
                let mut ctx = vec![];
                if let Some(s) = inputs.get(1).and_then(|v| self.body(v)) {
                    ctx.extend(pose_key(&cfg.poses[s]));
                    let me = inputs.first().and_then(|v| self.body(v));
                    for b in 0..w.bodies.len() {
                        if cfg.on[b] == Some(s) && Some(b) != me {
                            ctx.push(b as i64);
                            ctx.extend(pose_key(&cfg.poses[b]));
                        }
                    }
                }
                (Pose::identity(), ctx)
            }
        };
        let _ = id;
        let key = Key {
            sampler: name.to_string(),
            variant,
            inputs: inputs.iter().map(value_key).collect(),
            context,
        };
        let mut streams = self.streams.borrow_mut();
        let stream = streams.entry(key.clone()).or_insert_with(|| {
            let mut h = Fnv1a::default();
            self.seed.hash(&mut h);
            key.hash(&mut h);
            Stream {
                rng: ChaCha8Rng::seed_from_u64(h.finish()),
                candidates: vec![],
                attempts: 0,
                cursor: 0,
            }
        });
        let mut drawn = 0u64;
        while stream.candidates.len() < n
            && stream.attempts < n * ATTEMPTS_PER_SAMPLE
            && self.limit.is_none_or(|l| self.drawn_total.get() < l)
        {
            stream.attempts += 1;
            drawn += 1;
            self.drawn_total.set(self.drawn_total.get() + 1);
            if let Some(c) = self.candidate(kind, inputs, cfg, stream) {
                stream.candidates.push(c);
            }
        }
        (
            stream
                .candidates
                .iter()
                .take(n)
                .map(|c| frame.compose(c))
                .collect(),
            drawn,
        )
    }

    /// One candidate in the stream's frame, or `None` if this attempt missed.
    fn candidate(
        &self,
        kind: SamplerKind,
        inputs: &[Value],
        cfg: &Config,
        st: &mut Stream,
    ) -> Option<Pose> {
        let w = self.world;
        let rng = &mut st.rng;
        match kind {
            SamplerKind::Placement => {
                let s = self.body(inputs.get(1)?)?;
                let p = uniform_in(rng, &w.bodies[s].polygon)?;
                Some(Pose::new(p[0], p[1], angle(rng)))
            }
            SamplerKind::RegionPlacement => {
                let ObjectKind::Region(r) = w.object_kind(inputs.get(1)?.as_obj()?)? else {
                    return None;
                };
                let p = uniform_in(rng, &w.regions[r].polygon)?;
                Some(Pose::new(p[0], p[1], angle(rng)))
            }
            SamplerKind::Contact => {
                let m = self.body(inputs.get(1)?)?;
                let poly = &w.bodies[m].polygon;
                let n = poly.points.len();
                // First one contact at the middle of every edge, then random points on edges.
                let i = st.cursor % n;
                let f = if st.cursor < n {
                    0.5
                } else {
                    0.2 + 0.6 * rng.random::<f64>()
                };
                st.cursor += 1;
                let (a, b) = (poly.points[i], poly.points[(i + 1) % n]);
                let l = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2))
                    .sqrt()
                    .max(1e-12);
                let normal = [(b[1] - a[1]) / l, -(b[0] - a[0]) / l];
                let e = [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])];
                let d = w.robot.radius + GRIP_STANDOFF;
                let c = [e[0] + d * normal[0], e[1] + d * normal[1]];
                // Facing the edge.
                Some(Pose::new(c[0], c[1], (-normal[1]).atan2(-normal[0])))
            }
            SamplerKind::Landing | SamplerKind::Takeoff => {
                let from = self.body(inputs.get(1)?)?;
                let to = self.body(inputs.get(2)?)?;
                let reach = inputs.get(3)?.as_real()?;
                // Jumps happen across the edge between the two bodies: next to the boundary of
                // the one that stands on the other, or of the one jumped from (landing) or to
                // (take-off) when they stand apart.
                let on = if kind == SamplerKind::Landing {
                    to
                } else {
                    from
                };
                let near = if cfg.on[to] == Some(from) {
                    to
                } else if cfg.on[from] == Some(to) || kind == SamplerKind::Landing {
                    from
                } else {
                    to
                };
                let near_poly = footprint(w, cfg, near);
                let (p, _) = boundary_point(rng, &near_poly);
                let u = rng.random::<f64>() * reach;
                let a = angle(rng);
                let c = [p[0] + u * a.cos(), p[1] + u * a.sin()];
                let on_poly = footprint(w, cfg, on);
                on_poly
                    .contains_point(c)
                    .then(|| Pose::new(c[0], c[1], angle(rng)))
            }
            SamplerKind::AdjacentPlacement => {
                let me = self.body(inputs.first()?);
                let s = self.body(inputs.get(1)?)?;
                let gap = inputs.get(2)?.as_real()?.max(0.0);
                let others: Vec<usize> = (0..w.bodies.len())
                    .filter(|b| cfg.on[*b] == Some(s) && Some(*b) != me)
                    .collect();
                // Next to another body on the support (outside it), or to the support's own
                // edge (inside it).
                let pick = rng.random_range(0..=others.len());
                let (p, dir) = match others.get(pick) {
                    Some(o) => boundary_point(rng, &footprint(w, cfg, *o)),
                    None => {
                        let (p, n) = boundary_point(rng, &footprint(w, cfg, s));
                        (p, [-n[0], -n[1]])
                    }
                };
                let theta = angle(rng);
                // Offset so that the footprint lies beyond the line through p normal to dir.
                let extent = match me {
                    Some(b) => {
                        let shape = w.bodies[b].polygon.transformed(&Pose::new(0.0, 0.0, theta));
                        shape
                            .points
                            .iter()
                            .map(|v| -(v[0] * dir[0] + v[1] * dir[1]))
                            .fold(f64::MIN, f64::max)
                    }
                    None => w.robot.radius,
                };
                let d = extent + GRIP_STANDOFF + rng.random::<f64>() * gap;
                Some(Pose::new(p[0] + d * dir[0], p[1] + d * dir[1], theta))
            }
        }
    }

    /// Total candidates drawn by every sampler.
    pub fn total_drawn(&self) -> u64 {
        self.drawn_total.get()
    }

    /// Stop drawing once `limit` candidates have been drawn in all (`--max-samples`).
    pub fn set_limit(&mut self, limit: Option<u64>) {
        self.limit = limit;
    }
}
