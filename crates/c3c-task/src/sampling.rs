//! The sampling engine: seeded candidate streams per key, companion streams, and the generic
//! certificate check.
//!
//! Samples are drawn per body (or per pair of bodies) independently, as the paper's Theorem 1
//! allows, in the frame of the body they are attached to (a support, a grasped object), so the
//! same samples serve every configuration of the other bodies. Each key (sampler, stream,
//! inputs, context) owns a seeded generator: the i-th sample of a key is the same whatever
//! order the search asks in.
//!
//! Invariant: every sample returned satisfies, in the configuration it was asked in, exactly
//! the facts its provider's signature certifies: the engine evaluates each of them with its
//! contract provider, so a certificate is never a promise the code does not check.

use super::context::ContractContext;
use super::deadline::Deadline;
use super::provider::{Draw, Registry, Sampler};
use super::{Config, Value};
use crate::FastMap as HashMap;
use c3c_geometry::Pose;
use c3c_model::signature::Slot;
use c3c_model::world::World;
use rand::rngs::ChaCha8Rng;
use rand::SeedableRng;
use serde::Serialize;
use std::cell::RefCell;
use std::collections::hash_map::Entry;
use std::collections::BTreeMap;
use std::hash::{Hash, Hasher};

/// Attempts per requested sample before a key is declared exhausted for that count.
pub const ATTEMPTS_PER_SAMPLE: usize = 30;

#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct SamplerCount {
    /// Times the search asked the sampler for samples.
    pub calls: u64,
    /// Calls that returned at least one sample.
    pub successes: u64,
    /// Candidates drawn.
    pub drawn: u64,
    /// Samples returned (after the certified facts were checked).
    pub returned: u64,
}

#[derive(Hash, PartialEq, Eq, Clone, Debug)]
struct Key {
    /// The domain sampler's name, not its index, so that declaration order does not change
    /// samples.
    sampler: String,
    /// Which stream: 0 for the sampler's own, a companion's variant otherwise.
    variant: u8,
    inputs: Vec<i64>,
    /// Configuration the samples depend on (empty for samples in a body frame).
    context: Vec<i64>,
}

struct Stream {
    rng: ChaCha8Rng,
    /// Candidates in the stream's frame, one value per output.
    candidates: Vec<Vec<Value>>,
    /// Attempts made (the generator's position).
    attempts: usize,
    /// The attempt each candidate came from.
    found: Vec<usize>,
    /// This run's attempts and candidates: the first `run_attempts` attempts of the stream,
    /// replayed from an earlier run where it made them.
    run_attempts: usize,
    run_found: usize,
}

/// The candidate streams of a run, kept by a caller that plans one instance again with the
/// same seed (`c3c_search::query`, per compiled problem). In the next run a stream replays the
/// attempts made before, counting each as drawn (so the run's samples, statistics and
/// `--max-samples` budget are those of a fresh run), and draws on from where it stopped.
#[derive(Default)]
pub struct Streams {
    seed: u64,
    map: HashMap<Key, Stream>,
    verdicts: Verdicts,
}

/// Per (domain sampler, its inputs, stream variant, configuration id), the verdict of the
/// sampler's certified facts on each candidate of the stream, in order: `None` when every fact
/// holds, else the index of the first that fails. The ids are those of the contract context's
/// [`crate::context::ConfigIds`] whose token is `token`; under another token they mean nothing,
/// and the verdicts are dropped.
#[derive(Default)]
struct Verdicts {
    token: u64,
    map: HashMap<VerdictKey, Vec<Option<usize>>>,
}

/// A domain sampler's name, a stream variant, the sampler's inputs and a configuration id.
type VerdictKey = (String, u8, Vec<i64>, u32);

/// What one sampler key (a domain sampler and its inputs) gave over a run, for the explanation
/// of an unsolved run.
#[derive(Clone, Debug, Default)]
pub struct KeyRecord {
    /// The domain sampler's name.
    pub sampler: String,
    /// Its inputs.
    pub inputs: Vec<Value>,
    /// Times the search asked.
    pub calls: u64,
    /// Candidates drawn.
    pub drawn: u64,
    /// Candidates offered to the certificate check.
    pub candidates: u64,
    /// Samples returned.
    pub returned: u64,
    /// Per certified contract (provider name): candidates it rejected (the first failing fact
    /// of each candidate).
    pub rejected_by: BTreeMap<String, u64>,
}

/// One sample: a value per output of the sampler, in the world frame.
pub type Sample = Vec<Value>;

/// The sample streams of one planning run.
pub struct Samplers<'w> {
    world: &'w World,
    registry: Registry,
    seed: u64,
    streams: RefCell<HashMap<Key, Stream>>,
    verdicts: RefCell<Verdicts>,
    drawn_total: std::cell::Cell<u64>,
    limit: Option<u64>,
    deadline: Deadline,
    pub stats: RefCell<BTreeMap<String, SamplerCount>>,
    /// Per (sampler, inputs): what the key gave.
    keys: RefCell<HashMap<String, HashMap<Vec<i64>, KeyRecord>>>,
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

fn value_key(v: &Value) -> i64 {
    match v {
        Value::Obj(o) => *o as i64,
        Value::Real(r) => q(*r),
        Value::None => -1,
        _ => -2,
    }
}

/// A candidate stored in `frame`, in the world frame.
fn in_world(frame: &Pose, c: &[Value]) -> Sample {
    c.iter()
        .map(|v| match v {
            Value::Pose(p) => Value::Pose(frame.compose(p)),
            other => *other,
        })
        .collect()
}

impl<'w> Samplers<'w> {
    pub fn new(world: &'w World, registry: Registry, seed: u64) -> Samplers<'w> {
        Samplers {
            world,
            registry,
            seed,
            streams: RefCell::new(HashMap::default()),
            verdicts: RefCell::new(Verdicts::default()),
            drawn_total: std::cell::Cell::new(0),
            limit: None,
            deadline: Deadline::none(),
            stats: RefCell::new(BTreeMap::new()),
            keys: RefCell::new(HashMap::default()),
        }
    }

    /// Samplers that start from the streams of an earlier run of the same instance (see
    /// [`Streams`]; streams of another seed are dropped).
    pub fn with_streams(
        world: &'w World,
        registry: Registry,
        seed: u64,
        streams: Streams,
    ) -> Samplers<'w> {
        let mut s = Samplers::new(world, registry, seed);
        if streams.seed == seed {
            let mut map = streams.map;
            for stream in map.values_mut() {
                stream.run_attempts = 0;
                stream.run_found = 0;
            }
            *s.streams.get_mut() = map;
            *s.verdicts.get_mut() = streams.verdicts;
        }
        s
    }

    /// The streams of this run, for the next run of the same instance.
    pub fn take_streams(&mut self) -> Streams {
        Streams {
            seed: self.seed,
            map: std::mem::take(self.streams.get_mut()),
            verdicts: std::mem::take(self.verdicts.get_mut()),
        }
    }

    /// Up to `n` samples of the domain sampler `name` (bound to `sampler`) for these inputs per
    /// stream (its own, then each companion's), in the world frame of configuration `cfg`,
    /// each satisfying every fact the provider certifies.
    #[allow(clippy::too_many_arguments)]
    pub fn sample(
        &self,
        name: &str,
        sampler: &dyn Sampler,
        inputs: &[Value],
        cfg: &Config,
        n: usize,
        cx: &ContractContext,
    ) -> Vec<Sample> {
        let (own, mut drawn) = self.stream(name, 0, sampler, inputs, cfg, n);
        let mut streams = vec![(0u8, own)];
        for c in sampler.companions(self.world, inputs, cfg) {
            let (more, d) = self.stream(name, c.variant, c.sampler, &c.inputs, cfg, n);
            streams.push((c.variant, more));
            drawn += d;
        }
        let offered: u64 = streams.iter().map(|(_, c)| c.len() as u64).sum();
        let mut rejected: BTreeMap<String, u64> = BTreeMap::new();
        let facts = sampler.signature().certifies;
        // The verdicts of candidates already checked under this configuration are replayed
        // (their decisions counted as if asked again); the others are checked and kept.
        let inputs_key: Vec<i64> = inputs.iter().map(value_key).collect();
        let cfg_id = cx.config_id(cfg);
        let mut verdicts = self.verdicts.borrow_mut();
        if verdicts.token != cx.config_token() {
            verdicts.token = cx.config_token();
            verdicts.map.clear();
        }
        let mut out: Vec<Sample> = vec![];
        // Per certified fact: the replayed decisions (calls, successes), counted at the end.
        let mut replayed = vec![(0u64, 0u64); facts.len()];
        for (variant, candidates) in streams {
            let known = verdicts
                .map
                .entry((name.to_string(), variant, inputs_key.clone(), cfg_id))
                .or_default();
            for (i, c) in candidates.into_iter().enumerate() {
                let failed = match known.get(i) {
                    Some(v) => {
                        let upto = v.map_or(facts.len(), |f| f + 1);
                        for (k, r) in replayed.iter_mut().enumerate().take(upto) {
                            r.0 += 1;
                            r.1 += u64::from(Some(k) != *v);
                        }
                        *v
                    }
                    None => {
                        let v = self.first_uncertified(sampler, inputs, &c, cfg, cx);
                        if known.len() == i {
                            known.push(v);
                        }
                        v
                    }
                };
                match failed {
                    None => out.push(c),
                    Some(f) => {
                        let contract = facts.get(f).map_or("?", |fact| fact.contract.name);
                        *rejected.entry(contract.to_string()).or_default() += 1;
                    }
                }
            }
        }
        drop(verdicts);
        for (fact, (calls, successes)) in facts.iter().zip(replayed) {
            if calls > 0 {
                cx.count_many(fact.contract.name, calls, successes);
            }
        }
        {
            let mut keys = self.keys.borrow_mut();
            let of_sampler = match keys.get_mut(name) {
                Some(m) => m,
                None => keys.entry(name.to_string()).or_default(),
            };
            let k = of_sampler
                .entry(inputs.iter().map(value_key).collect())
                .or_insert_with(|| KeyRecord {
                    sampler: name.to_string(),
                    inputs: inputs.to_vec(),
                    ..KeyRecord::default()
                });
            k.calls += 1;
            k.drawn += drawn;
            k.candidates += offered;
            k.returned += out.len() as u64;
            for (c, n) in rejected {
                *k.rejected_by.entry(c).or_default() += n;
            }
        }
        let mut stats = self.stats.borrow_mut();
        let s = match stats.get_mut(name) {
            Some(s) => s,
            None => stats.entry(name.to_string()).or_default(),
        };
        s.calls += 1;
        s.successes += u64::from(!out.is_empty());
        s.drawn += drawn;
        s.returned += out.len() as u64;
        out
    }

    /// The index of the first fact the sampler's signature certifies that a candidate does
    /// not satisfy, or `None` when it satisfies them all (a fact whose contract or slot is
    /// missing fails: the check never passes by default).
    fn first_uncertified(
        &self,
        sampler: &dyn Sampler,
        inputs: &[Value],
        outputs: &[Value],
        cfg: &Config,
        cx: &ContractContext,
    ) -> Option<usize> {
        sampler.signature().certifies.iter().position(|fact| {
            let Some(contract) = self.registry.contract_for(fact.contract) else {
                return true;
            };
            let args: Option<Vec<Value>> = fact
                .args
                .iter()
                .map(|slot| match slot {
                    Slot::In(i) => inputs.get(*i).copied(),
                    Slot::Out(j) => outputs.get(*j).copied(),
                })
                .collect();
            !args.is_some_and(|a| cx.check(contract, &a, cfg))
        })
    }

    /// The first `n` candidates of one stream, in the world frame, and how many were drawn now.
    fn stream(
        &self,
        name: &str,
        variant: u8,
        sampler: &dyn Sampler,
        inputs: &[Value],
        cfg: &Config,
        n: usize,
    ) -> (Vec<Sample>, u64) {
        let Some(frame) = sampler.frame(self.world, inputs, cfg) else {
            return (vec![], 0);
        };
        let key = Key {
            sampler: name.to_string(),
            variant,
            inputs: inputs.iter().map(value_key).collect(),
            context: frame.context,
        };
        let mut streams = self.streams.borrow_mut();
        let stream = match streams.entry(key) {
            Entry::Occupied(o) => o.into_mut(),
            Entry::Vacant(v) => {
                let mut h = Fnv1a::default();
                self.seed.hash(&mut h);
                v.key().hash(&mut h);
                v.insert(Stream {
                    rng: ChaCha8Rng::seed_from_u64(h.finish()),
                    candidates: vec![],
                    attempts: 0,
                    found: vec![],
                    run_attempts: 0,
                    run_found: 0,
                })
            }
        };
        let mut drawn = 0u64;
        while stream.run_found < n
            && stream.run_attempts < n * ATTEMPTS_PER_SAMPLE
            && self.limit.is_none_or(|l| self.drawn_total.get() < l)
            && !self.deadline.passed()
        {
            let attempt = stream.run_attempts;
            stream.run_attempts += 1;
            drawn += 1;
            self.drawn_total.set(self.drawn_total.get() + 1);
            if attempt < stream.attempts {
                // Made in an earlier run: replayed.
                if stream.found.get(stream.run_found) == Some(&attempt) {
                    stream.run_found += 1;
                }
                continue;
            }
            stream.attempts += 1;
            let draw = Draw {
                rng: &mut stream.rng,
                attempt,
            };
            if let Some(c) = sampler.candidate(self.world, inputs, cfg, draw) {
                stream.candidates.push(c);
                stream.found.push(attempt);
                stream.run_found += 1;
            }
        }
        (
            stream
                .candidates
                .iter()
                .take(stream.run_found.min(n))
                .map(|c| in_world(&frame.pose, c))
                .collect(),
            drawn,
        )
    }

    /// Total candidates drawn by every sampler.
    pub fn total_drawn(&self) -> u64 {
        self.drawn_total.get()
    }

    /// Stop drawing once `deadline` has passed (checked before every draw).
    pub fn set_deadline(&mut self, deadline: Deadline) {
        self.deadline = deadline;
    }

    /// The keys that never returned a sample although the search asked, in a fixed order
    /// (sampler name, then inputs).
    pub fn empty_keys(&self) -> Vec<KeyRecord> {
        let mut out: Vec<(Vec<i64>, KeyRecord)> = self
            .keys
            .borrow()
            .values()
            .flatten()
            .filter(|(_, k)| k.returned == 0)
            .map(|(inputs, k)| (inputs.clone(), k.clone()))
            .collect();
        out.sort_by(|a, b| a.1.sampler.cmp(&b.1.sampler).then(a.0.cmp(&b.0)));
        out.into_iter().map(|(_, k)| k).collect()
    }

    /// Stop drawing once `limit` candidates have been drawn in all (`--max-samples`).
    pub fn set_limit(&mut self, limit: Option<u64>) {
        self.limit = limit;
    }
}
