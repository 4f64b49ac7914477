//! The deliberative layer's search (the paper's section 3.D): a lazy weighted A* over the
//! implicit graph that the sampled action parameters define.
//!
//! * Successors are generated lazily on expansion, one per grounding of an action and choice
//!   of samples; cheap requirements are checked then.
//! * Expensive contracts (`motion`, `carry` in local mode) are checked only when the search
//!   first pops a state through that edge (a candidate plan reaches it); a failed edge is
//!   dropped and the search goes on. In global mode they are a point location in the freespace
//!   decomposition and are checked when the successor is generated.
//! * When the graph is exhausted without a plan, every sampler key gets twice as many samples
//!   and the search restarts (contract caches are kept): probabilistic completeness.
//! * The heuristic is behind the [`Heuristic`] trait; the default is FF over the relaxation of
//!   [`c3c_task::relaxed`] ([`heuristic::Ff`]).

pub mod heuristic;

use c3c_model::signature::{Cost, Slot};
use c3c_model::{Cond, Term};
pub use c3c_task::eval::DISTANCE_WEIGHT;
use c3c_task::relaxed::Relaxation;
use c3c_task::sampling::Samplers;
use c3c_task::FastMap as HashMap;
use c3c_task::{ContractContext, Deadline, Instance, Mode, State, Value};
pub use heuristic::{Ff, Heuristic};
use serde::Serialize;
use std::cell::RefCell;
use std::cmp::Ordering;
use std::collections::{BTreeMap, BinaryHeap};
use std::time::{Duration, Instant};

#[derive(Clone, Debug)]
pub struct Options {
    pub mode: Mode,
    pub seed: u64,
    pub timeout: Option<Duration>,
    /// When the run's clock started (`--timeout` counts from it: a caller that compiled the
    /// instance first passes the instant it started that); `None`: when `solve` starts.
    pub clock: Option<Instant>,
    pub max_samples: Option<u64>,
    /// Stop after expanding this many states in all (`--max-expansions`).
    pub max_expansions: Option<u64>,
    /// Samples per sampler key in the first round.
    pub initial_samples: usize,
    /// f = g + weight * h.
    pub weight: f64,
    /// Largest number of samples per key before the planner gives up.
    pub max_samples_per_key: usize,
    /// Print every expansion to standard error (`--trace`).
    pub trace: bool,
    /// Set from another thread to stop the search (status unsolved, reason "cancelled"); an
    /// embedder's interrupt (the Python package's `KeyboardInterrupt`).
    pub cancel: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
    /// Asked at every expansion whether to stop (as `cancel`): for an embedder whose
    /// interrupts are only seen by the thread that runs the search (the Python package checks
    /// for signals with it, at most every 50 ms).
    pub interrupt: Option<Interrupt>,
}

/// A check the search makes at every expansion: `true` stops it ([`Options::interrupt`]).
#[derive(Clone)]
pub struct Interrupt(pub std::sync::Arc<dyn Fn() -> bool + Send + Sync>);

impl std::fmt::Debug for Interrupt {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Interrupt")
    }
}

impl Options {
    /// Whether the embedder asked the search to stop ([`Options::cancel`], then
    /// [`Options::interrupt`], which sets `cancel` when it says stop).
    pub fn cancelled(&self) -> bool {
        use std::sync::atomic::Ordering::Relaxed;
        if self.cancel.as_ref().is_some_and(|c| c.load(Relaxed)) {
            return true;
        }
        let stop = self.interrupt.as_ref().is_some_and(|i| (i.0)());
        if stop {
            if let Some(c) = &self.cancel {
                c.store(true, Relaxed);
            }
        }
        stop
    }
}

impl Default for Options {
    fn default() -> Self {
        Options {
            mode: Mode::Global,
            seed: 0,
            timeout: Some(Duration::from_secs(60)),
            clock: None,
            max_samples: None,
            max_expansions: None,
            initial_samples: 16,
            weight: 2.0,
            max_samples_per_key: 1024,
            trace: false,
            cancel: None,
            interrupt: None,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    Solved,
    Unsolved,
    Infeasible,
}

#[derive(Clone, Debug)]
pub struct Step {
    pub action: usize,
    /// All parameters: objects and sampled values.
    pub params: Vec<Value>,
    pub cost: f64,
    pub state: State,
}

#[derive(Clone, Debug, Default, Serialize)]
pub struct Stats {
    pub planning_time_s: f64,
    pub node_expansions: u64,
    pub time_per_expansion_s: f64,
    pub samples: u64,
    pub generated: u64,
    pub lazy_rejections: u64,
    pub rounds: u32,
    pub samples_per_key: usize,
    pub plan_cost: f64,
    pub contracts: c3c_task::context::ContractStats,
    pub samplers: std::collections::BTreeMap<String, c3c_task::sampling::SamplerCount>,
}

#[derive(Clone, Debug)]
pub struct Outcome {
    pub status: Status,
    pub steps: Vec<Step>,
    pub reason: Option<String>,
    pub stats: Stats,
    /// The proof behind an `infeasible` status, when one was made (`crate::proofs`).
    pub proof: Option<c3c_formats::plan::Proof>,
    /// Why there is no plan: present exactly when the status is `Unsolved`.
    pub explanation: Option<Explanation>,
}

impl Options {
    /// The run's deadline: `timeout` after the clock's start (`start` when there is none).
    pub fn deadline(&self, start: Instant) -> Deadline {
        match self.timeout {
            Some(t) => Deadline::after(self.clock.unwrap_or(start), t),
            None => Deadline::none(),
        }
    }
}

/// The relaxed status of one goal condition.
#[derive(Clone, Debug)]
pub struct GoalStatus {
    pub goal: String,
    pub initially: bool,
    pub in_best: bool,
    /// The heuristic of this goal alone from the initial state (0: holds; `None`: the
    /// relaxation proves it unreachable).
    pub relaxed_initial: Option<f64>,
    /// The same from the best partial plan's state.
    pub relaxed_best: Option<f64>,
}

/// Why a run found no plan, as the planner recorded it.
#[derive(Clone, Debug)]
pub struct Explanation {
    /// Per domain action (indexed as `Domain::actions`).
    pub actions: Vec<ActionTally>,
    pub best: Option<Best>,
    pub budgets: Vec<Budget>,
    pub goals: Vec<GoalStatus>,
    /// Sampler keys that never returned a sample, sorted.
    pub empty_keys: Vec<c3c_task::sampling::KeyRecord>,
    pub groundings_skipped: usize,
    /// Whether the relaxation was built (not when grounding spent the budget).
    pub relaxed: bool,
}

/// A budget that stopped the search.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Budget {
    /// `--timeout` (seconds allowed, seconds used from the clock's start).
    Timeout { limit_s: f64, elapsed_s: f64 },
    /// `--max-samples`.
    Samples(u64),
    /// The samples-per-key cap.
    SamplesPerKey(usize),
    /// `--max-expansions`.
    Expansions(u64),
}

impl Budget {
    /// The reason line of an outcome stopped by this budget.
    pub fn reason(&self) -> String {
        match self {
            Budget::Timeout { limit_s, .. } => format!("timeout after {limit_s:.1} s"),
            Budget::Samples(m) => format!("sample budget of {m} spent"),
            Budget::SamplesPerKey(m) => {
                format!("no further round: it would pass the cap of {m} samples per sampler key")
            }
            Budget::Expansions(m) => format!("expansion budget of {m} spent"),
        }
    }
}

/// Why a search round stopped without a plan or exhausting its graph.
enum Stop {
    Budget(Budget),
    /// An error of the domain (a cost without a value).
    Error(String),
    /// The refinement proved that no plan exists (reason, proof).
    Proved(Box<(String, c3c_formats::plan::Proof)>),
}

/// What the search learned that the proofs of "no plan" can use ([`Refine`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Evidence {
    /// Movable bodies (world body indices) that no state expanded so far held (a successor
    /// whose lazy check failed does not count), nor the initial state.
    pub never_held: Vec<usize>,
}

/// The proofs of "no plan" refined during search (`crate::proofs::Refiner`): given what the
/// search learned, a proof (reason, proof) that no plan exists, or `None`. It is asked at the
/// end of every round and when the expansions reach a power of two (from 16), each time the
/// evidence changed; it must give up once `deadline` passes.
pub trait Refine {
    fn refine(
        &self,
        inst: &Instance,
        evidence: &Evidence,
        deadline: Deadline,
    ) -> Option<(String, c3c_formats::plan::Proof)>;
}

/// What the search did with one action schema (indexed by domain action).
#[derive(Clone, Debug, Default)]
pub struct ActionTally {
    /// Groundings tried on an expanded state (their discrete preconditions held).
    pub tried: u64,
    /// Successors that passed every requirement checked at generation.
    pub generated: u64,
    /// Successors dropped by the lazy check of an expensive contract.
    pub lazy_rejected: u64,
    /// Per reason (contract name, `condition`, `no-sample`, `effect`, `world`, `step-kind`):
    /// refusals.
    pub rejected_by: BTreeMap<String, u64>,
}

/// The best partial plan reached: the expanded state of lowest heuristic.
#[derive(Clone, Debug)]
pub struct Best {
    pub h: f64,
    pub g: f64,
    pub steps: Vec<Step>,
    pub state: State,
}

struct Node {
    state: State,
    parent: Option<usize>,
    step: Option<(usize, Vec<Value>, f64)>,
    g: f64,
    h: f64,
}

struct Pending {
    state: State,
    parent: usize,
    action: usize,
    params: Vec<Value>,
    cost: f64,
    g: f64,
    h: f64,
}

#[derive(PartialEq)]
struct Entry {
    f: f64,
    h: f64,
    seq: u64,
    pending: usize,
}
impl Eq for Entry {}
impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        // Max-heap: reverse, lowest f first, then lowest h, then first generated.
        other
            .f
            .total_cmp(&self.f)
            .then(other.h.total_cmp(&self.h))
            .then(other.seq.cmp(&self.seq))
    }
}
impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// Per action: which requirement conditions are certified by its samplers, and which are
/// expensive (checked lazily).
struct ActionInfo {
    certified: Vec<bool>,
    expensive: Vec<bool>,
    /// Whether a condition reads a continuous parameter.
    continuous: Vec<bool>,
}

/// A successor: (grounded action, parameters, cost, next state).
/// A successor: (ground action, parameters, cost, next state, its configuration).
type Successor = (usize, Vec<Value>, f64, State, c3c_task::Config);

/// Where the generation of a state's successors stands ([`Planner::next_successor`]).
struct Successors {
    /// The configuration of the state expanded.
    cfg: c3c_task::Config,
    /// The next ground action to try.
    next_action: usize,
    /// The ground action whose sample choices `envs` are being turned into successors.
    current: Option<usize>,
    envs: std::vec::IntoIter<Vec<Value>>,
}

pub struct Planner<'i, H: Heuristic = Ff<'i>> {
    pub inst: &'i Instance,
    pub providers: ContractContext<'i>,
    pub samplers: Samplers<'i>,
    heuristic: H,
    info: Vec<ActionInfo>,
    deadline: Deadline,
    /// Per domain action: what the search did with it.
    tally: RefCell<Vec<ActionTally>>,
    best: Option<Best>,
    /// Whether the heuristic stands for the relaxation (false for [`NotBuilt`]).
    relaxed: bool,
    /// The heuristic of the initial state, once computed.
    h_init: Option<f64>,
    /// The proofs refined during search; `None`: not refined.
    pub refiner: Option<&'i dyn Refine>,
    /// Per world body: whether an expanded state (or the initial state) held it.
    held: RefCell<Vec<bool>>,
    /// The evidence the refiner was last asked about.
    asked: Option<Evidence>,
}

/// The heuristic of a planner built after its deadline passed (grounding spent the budget):
/// the relaxation is not built, and the search stops at its first check.
pub struct NotBuilt;

impl Heuristic for NotBuilt {
    fn estimate(&mut self, _: &ContractContext, _: &State, _: &[bool]) -> Option<f64> {
        None
    }
    fn per_goal(&mut self, _: &ContractContext, _: &State, g: &[bool]) -> Vec<Option<f64>> {
        vec![None; g.len()]
    }
}

impl<'i> Planner<'i, NotBuilt> {
    /// A planner whose deadline has already passed: it answers `unsolved` (timeout) with an
    /// explanation, without building the relaxation.
    pub fn out_of_time(inst: &'i Instance, opts: &Options) -> Planner<'i, NotBuilt> {
        let mut p = Planner::with_heuristic(inst, opts, NotBuilt);
        p.relaxed = false;
        p
    }
}

impl<'i> Planner<'i> {
    /// A planner with the default heuristic ([`Ff`]).
    pub fn new(inst: &'i Instance, opts: &Options) -> Planner<'i> {
        Planner::with_heuristic(inst, opts, Ff::new(inst))
    }
}

impl<'i, H: Heuristic> Planner<'i, H> {
    pub fn with_heuristic(inst: &'i Instance, opts: &Options, heuristic: H) -> Planner<'i, H> {
        let info = inst
            .domain
            .actions
            .iter()
            .map(|a| {
                let mut certified = vec![];
                let mut expensive = vec![];
                let mut continuous = vec![];
                for c in &a.requirement {
                    let mut cert = false;
                    let mut exp = false;
                    if let Cond::Contract(k, args) = &c.cond {
                        // In global mode a motion check is a point location in the freespace
                        // decomposition, computed once per configuration: cheap, so it is
                        // checked eagerly. Straight-line sweeps (local mode) stay lazy.
                        let sig = inst.domain.contracts[*k].sig;
                        exp = sig.cost == Cost::Expensive
                            && !(sig.mode_dependent && opts.mode == Mode::Global);
                        for s in &a.samples {
                            for f in &inst.domain.samplers[s.sampler].certified {
                                if f.contract != *k || f.args.len() != args.len() {
                                    continue;
                                }
                                let matches = f.args.iter().zip(args).all(|(slot, t)| match slot {
                                    Slot::In(i) => s.args.get(*i) == Some(t),
                                    Slot::Out(j) => {
                                        s.outputs.get(*j).map(|p| Term::Param(*p)).as_ref()
                                            == Some(t)
                                    }
                                });
                                cert |= matches;
                            }
                        }
                    }
                    let mut cont = false;
                    for t in c.cond.terms() {
                        t.visit_params(&mut |i| cont |= a.params[i].continuous);
                    }
                    certified.push(cert);
                    expensive.push(exp);
                    continuous.push(cont);
                }
                ActionInfo {
                    certified,
                    expensive,
                    continuous,
                }
            })
            .collect();
        Planner {
            inst,
            providers: ContractContext::new(&inst.problem.world, opts.mode),
            samplers: {
                let mut s = Samplers::new(&inst.problem.world, inst.registry, opts.seed);
                s.set_limit(opts.max_samples);
                s
            },
            heuristic,
            info,
            deadline: Deadline::none(),
            tally: RefCell::new(vec![ActionTally::default(); inst.domain.actions.len()]),
            best: None,
            relaxed: true,
            h_init: None,
            refiner: None,
            held: RefCell::new({
                let mut held = vec![false; inst.problem.world.bodies.len()];
                if let Some(b) = inst.config(&inst.init).holding {
                    if let Some(h) = held.get_mut(b) {
                        *h = true;
                    }
                }
                held
            }),
            asked: None,
        }
    }

    /// Asks the refiner, when there is one and the evidence changed since it was last asked.
    fn refine(&mut self) -> Option<Stop> {
        let refiner = self.refiner?;
        let w = &self.inst.problem.world;
        let held = self.held.borrow();
        let evidence = Evidence {
            never_held: (0..w.bodies.len())
                .filter(|b| {
                    w.bodies[*b].role == c3c_model::world::Role::Movable
                        && !held.get(*b).copied().unwrap_or(true)
                })
                .collect(),
        };
        drop(held);
        if self.asked.as_ref() == Some(&evidence) {
            return None;
        }
        let found = refiner.refine(self.inst, &evidence, self.deadline);
        self.asked = Some(evidence);
        found.map(|found| Stop::Proved(Box::new(found)))
    }

    /// The run's contract context and heuristic, for the next run of the same instance.
    pub fn into_parts(self) -> (ContractContext<'i>, H) {
        (self.providers, self.heuristic)
    }

    /// Counts a refusal of one of `action`'s tries or successors.
    fn refuse(&self, action: usize, reason: &str) {
        let mut t = self.tally.borrow_mut();
        *t[action].rejected_by.entry(reason.to_string()).or_default() += 1;
    }

    /// What a requirement condition is called in the tallies: its contract's provider name,
    /// or `condition`.
    fn cond_reason(&self, action: usize, ci: usize) -> &'static str {
        match &self.inst.domain.actions[action].requirement[ci].cond {
            Cond::Contract(k, _) => self.inst.domain.contracts[*k].sig.name,
            _ => "condition",
        }
    }

    fn timeout(&self, start: Instant, opts: &Options) -> Stop {
        let limit_s = opts.timeout.map_or(0.0, |t| t.as_secs_f64());
        Stop::Budget(Budget::Timeout {
            limit_s,
            elapsed_s: opts.clock.unwrap_or(start).elapsed().as_secs_f64(),
        })
    }

    /// Whether condition `c` holds in state `s` under `env`.
    pub fn holds(&self, c: &Cond, env: &[Value], s: &State, cfg: &c3c_task::Config) -> bool {
        self.inst.holds(&self.providers, c, env, s, cfg)
    }

    pub fn goal_holds(&self, s: &State) -> Vec<bool> {
        self.inst.goal_holds(&self.providers, s)
    }

    fn h(&mut self, s: &State, goal: &[bool]) -> Option<f64> {
        self.heuristic.estimate(&self.providers, s, goal)
    }

    /// The successors of state `s`, generated one at a time by [`Planner::next_successor`] (in
    /// the order of the ground actions, then of their samples), so that the search can stop at
    /// the first one that reaches the goal without building the rest.
    fn successors_of(&self, s: &State) -> Successors {
        Successors {
            cfg: self.inst.config(s),
            next_action: 0,
            current: None,
            envs: vec![].into_iter(),
        }
    }

    /// The next successor of `s` from `it` ([`Planner::successors_of`]): (action, params, cost,
    /// next state), `Ok(None)` when there are no more. Cheap conditions are checked; expensive
    /// ones are left for [`Planner::edge_ok`]. The samples of an action are drawn when its turn
    /// comes. An action whose cost has no value is an error of the domain, not a cost of 1.
    /// `Err(None)`: the deadline passed.
    fn next_successor(
        &self,
        it: &mut Successors,
        s: &State,
        n: usize,
    ) -> Result<Option<Successor>, Option<String>> {
        let inst = self.inst;
        let cfg = &it.cfg;
        loop {
            if let Some(gi) = it.current {
                let ga = &inst.actions[gi];
                let a = &inst.domain.actions[ga.action];
                let info = &self.info[ga.action];
                for env in it.envs.by_ref() {
                    if self.deadline.passed() {
                        return Err(None);
                    }
                    let failed = ga.dynamic.iter().find(|ci| {
                        !(!info.continuous[**ci]
                            || info.expensive[**ci]
                            || info.certified[**ci]
                            || self.holds(&a.requirement[**ci].cond, &env, s, cfg))
                    });
                    if let Some(ci) = failed {
                        self.refuse(ga.action, self.cond_reason(ga.action, *ci));
                        continue;
                    }
                    let Some(next) = inst.apply(ga.action, &env, s) else {
                        self.refuse(ga.action, "effect");
                        continue;
                    };
                    // The world invariants the validator checks after every step: a successor
                    // that breaks one (e.g. an action that changes the support with no
                    // requirement on where the robot lands) is not a state of the world.
                    let after = inst.config(&next);
                    let (world, statics) = (&inst.problem.world, inst.statics());
                    if !c3c_task::steps::world_problems_after(world, statics, cfg, &after)
                        .is_empty()
                    {
                        self.refuse(ga.action, "world");
                        continue;
                    }
                    // Every step is one kind of step (walk, jump, grasp, push, release): a
                    // conflict (a jump while holding a body, a body moved that is not held) is
                    // no step the robot can execute, and the validator rejects it.
                    if c3c_task::steps::classify_step(cfg, &after).is_err() {
                        self.refuse(ga.action, "step-kind");
                        continue;
                    }
                    let cost = inst
                        .step_cost(ga.action, &env, s, &next)
                        .map_err(|e| Some(e.to_string()))?;
                    self.tally.borrow_mut()[ga.action].generated += 1;
                    return Ok(Some((gi, env, cost, next, after)));
                }
                it.current = None;
            }
            let Some(ga) = inst.actions.get(it.next_action) else {
                return Ok(None);
            };
            let gi = it.next_action;
            it.next_action += 1;
            if !ga
                .pre
                .iter()
                .all(|(g, v)| s.0.get(*g).is_some_and(|x| c3c_task::same(x, v)))
            {
                continue;
            }
            if self.deadline.passed() {
                return Err(None);
            }
            let a = &inst.domain.actions[ga.action];
            let info = &self.info[ga.action];
            self.tally.borrow_mut()[ga.action].tried += 1;
            // Conditions without sampled parameters, cheap ones first.
            let failed = ga.dynamic.iter().find(|ci| {
                !(info.continuous[**ci]
                    || info.expensive[**ci]
                    || self.holds(&a.requirement[**ci].cond, &ga.binding, s, cfg))
            });
            if let Some(ci) = failed {
                self.refuse(ga.action, self.cond_reason(ga.action, *ci));
                continue;
            }
            // Choices of samples.
            let mut envs: Vec<Vec<Value>> = vec![ga.binding.clone()];
            for smp in &a.samples {
                let sampler = &inst.domain.samplers[smp.sampler];
                let provider = inst.sampler_of[smp.sampler];
                let mut next = vec![];
                for env in &envs {
                    let inputs: Option<Vec<Value>> =
                        smp.args.iter().map(|t| inst.eval(t, env, s)).collect();
                    let Some(inputs) = inputs else { continue };
                    let samples = self.samplers.sample(
                        &sampler.name,
                        provider,
                        &inputs,
                        cfg,
                        n,
                        &self.providers,
                    );
                    for sample in samples {
                        // Every output goes to its parameter (the checker matched the counts).
                        let mut e = env.clone();
                        for (out_param, v) in smp.outputs.iter().zip(sample) {
                            e[*out_param] = v;
                        }
                        next.push(e);
                    }
                }
                envs = next;
            }
            if self.deadline.passed() {
                // The samples of this try may be cut short: nothing is generated from them.
                return Err(None);
            }
            if envs.is_empty() {
                self.refuse(ga.action, "no-sample");
            }
            it.current = Some(gi);
            it.envs = envs.into_iter();
        }
    }

    /// The expensive requirement conditions of an edge, checked on its source state.
    pub fn edge_ok(&self, ground: usize, env: &[Value], s: &State) -> bool {
        self.edge_failure(ground, env, s).is_none()
    }

    /// The first expensive requirement condition of an edge that fails on its source state.
    fn edge_failure(&self, ground: usize, env: &[Value], s: &State) -> Option<usize> {
        let ga = &self.inst.actions[ground];
        let a = &self.inst.domain.actions[ga.action];
        let info = &self.info[ga.action];
        let cfg = self.inst.config(s);
        ga.dynamic
            .iter()
            .filter(|ci| info.expensive[**ci])
            .find(|ci| !self.holds(&a.requirement[**ci].cond, env, s, &cfg))
            .copied()
    }

    pub fn solve(&mut self, opts: &Options) -> Outcome {
        let start = Instant::now();
        self.deadline = opts.deadline(start);
        self.samplers.set_deadline(self.deadline);
        let mut stats = Stats::default();
        let init = self.inst.init.clone();
        if self.deadline.passed() || self.inst.ungrounded_at_deadline > 0 {
            // The budget was spent before the search (grounding, analysis); an incomplete
            // instance is never searched.
            let stop = self.timeout(start, opts);
            return self.stopped(stop, stats, start, opts);
        }
        let goal0 = self.goal_holds(&init);
        let Some(h0) = self.h(&init, &goal0) else {
            let why = Relaxation::new(self.inst).explain_unreachable(self.inst, &goal0);
            let reason = why
                .into_iter()
                .map(|(_, s)| s)
                .collect::<Vec<_>>()
                .join("\n");
            return self.finish(Status::Infeasible, vec![], Some(reason), stats, start);
        };
        self.h_init = Some(h0);
        let mut n = opts.initial_samples.max(1);
        loop {
            stats.rounds += 1;
            stats.samples_per_key = n;
            match self.search(&init, h0, n, opts, &mut stats, start) {
                Ok(Some(steps)) => return self.finish(Status::Solved, steps, None, stats, start),
                Ok(None) => {}
                Err(stop) => return self.stopped(stop, stats, start, opts),
            }
            // The round exhausted its graph: what it learned may prove that none is enough.
            if let Some(stop) = self.refine() {
                return self.stopped(stop, stats, start, opts);
            }
            if n * 2 > opts.max_samples_per_key {
                let reason = format!(
                    "no plan with up to {n} samples per sampler key (the limit is {})",
                    opts.max_samples_per_key
                );
                let budgets = vec![Budget::SamplesPerKey(opts.max_samples_per_key)];
                let mut o = self.finish(Status::Unsolved, vec![], Some(reason), stats, start);
                o.explanation = Some(self.explanation(budgets));
                return o;
            }
            n *= 2;
        }
    }

    /// The outcome of a search stopped by a budget or an error.
    fn stopped(&mut self, stop: Stop, stats: Stats, start: Instant, _opts: &Options) -> Outcome {
        let (reason, budgets) = match stop {
            Stop::Budget(b) => (b.reason(), vec![b]),
            Stop::Error(e) => (e, vec![]),
            Stop::Proved(found) => {
                let (reason, proof) = *found;
                let mut o = self.finish(Status::Infeasible, vec![], Some(reason), stats, start);
                o.proof = Some(proof);
                return o;
            }
        };
        let mut o = self.finish(Status::Unsolved, vec![], Some(reason), stats, start);
        o.explanation = Some(self.explanation(budgets));
        o
    }

    /// The explanation of an unsolved run stopped by `budgets`, from what the search recorded
    /// (the pipeline's, when the deadline cut the re-validation of a plan short).
    pub fn explain(&mut self, budgets: Vec<Budget>) -> Explanation {
        self.explanation(budgets)
    }

    /// The explanation of an unsolved run, from what the search recorded.
    fn explanation(&mut self, budgets: Vec<Budget>) -> Explanation {
        let inst = self.inst;
        let goal0 = self.goal_holds(&inst.init);
        let from_initial = self.per_goal(&inst.init.clone(), &goal0, self.h_init);
        let (best_holds, from_best) = match &self.best {
            Some(b) => {
                let (state, h) = (b.state.clone(), b.h);
                let holds = self.goal_holds(&state);
                let per = self.per_goal(&state, &holds, Some(h));
                (holds, per)
            }
            None => (goal0.clone(), from_initial.clone()),
        };
        Explanation {
            actions: self.tally.borrow().clone(),
            best: self.best.clone(),
            budgets,
            goals: (0..goal0.len())
                .map(|i| GoalStatus {
                    goal: inst.cond_text(&inst.goal()[i].cond, &[]),
                    initially: goal0[i],
                    in_best: best_holds.get(i).copied().unwrap_or(false),
                    relaxed_initial: from_initial.get(i).copied().flatten(),
                    relaxed_best: from_best.get(i).copied().flatten(),
                })
                .collect(),
            empty_keys: self.samplers.empty_keys(),
            groundings_skipped: inst.ungrounded_at_deadline,
            relaxed: self.relaxed,
        }
    }

    /// Per goal condition, the heuristic of reaching it alone from `s`; with one open goal,
    /// it is the state's own estimate `h` when known (nothing more is computed).
    fn per_goal(&mut self, s: &State, holds: &[bool], h: Option<f64>) -> Vec<Option<f64>> {
        let open = holds.iter().filter(|b| !**b).count();
        match h {
            Some(h) if open == 1 && h.is_finite() => holds
                .iter()
                .map(|b| Some(if *b { 0.0 } else { h }))
                .collect(),
            _ => self.heuristic.per_goal(&self.providers, s, holds),
        }
    }

    fn finish(
        &self,
        status: Status,
        steps: Vec<Step>,
        reason: Option<String>,
        mut stats: Stats,
        start: Instant,
    ) -> Outcome {
        stats.planning_time_s = start.elapsed().as_secs_f64();
        stats.time_per_expansion_s = if stats.node_expansions > 0 {
            stats.planning_time_s / stats.node_expansions as f64
        } else {
            0.0
        };
        stats.samples = self.samplers.total_drawn();
        stats.contracts = self.providers.stats.borrow().clone();
        stats.samplers = self.samplers.stats.borrow().clone();
        stats.plan_cost = steps.iter().fold(0.0, |c, s| c + s.cost);
        Outcome {
            status,
            steps,
            reason,
            stats,
            proof: None,
            explanation: None,
        }
    }

    /// One round of lazy weighted A* with `n` samples per key. `Ok(None)`: graph exhausted.
    fn search(
        &mut self,
        init: &State,
        h0: f64,
        n: usize,
        opts: &Options,
        stats: &mut Stats,
        start: Instant,
    ) -> Result<Option<Vec<Step>>, Stop> {
        let mut nodes: Vec<Node> = vec![];
        let mut closed: HashMap<State, usize> = HashMap::default();
        let mut pending: Vec<Pending> = vec![];
        let mut open = BinaryHeap::new();
        let mut seq = 0u64;
        nodes.push(Node {
            state: init.clone(),
            parent: None,
            step: None,
            g: 0.0,
            h: h0,
        });
        closed.insert(init.clone(), 0);
        let mut frontier = vec![0usize];
        loop {
            // Expand newly closed nodes.
            while let Some(id) = frontier.pop() {
                if self.deadline.passed() {
                    return Err(self.timeout(start, opts));
                }
                if opts.cancelled() {
                    return Err(Stop::Error("cancelled".into()));
                }
                if let Some(m) = opts.max_samples {
                    if self.samplers.total_drawn() >= m {
                        return Err(Stop::Budget(Budget::Samples(m)));
                    }
                }
                let state = nodes[id].state.clone();
                if self.goal_holds(&state).iter().all(|b| *b) {
                    return Ok(Some(self.extract(&nodes, id)));
                }
                if let Some(m) = opts.max_expansions {
                    if stats.node_expansions >= m {
                        return Err(Stop::Budget(Budget::Expansions(m)));
                    }
                }
                stats.node_expansions += 1;
                if let Some(b) = self.inst.config(&state).holding {
                    if let Some(h) = self.held.borrow_mut().get_mut(b) {
                        *h = true;
                    }
                }
                if stats.node_expansions >= 16 && stats.node_expansions.is_power_of_two() {
                    if let Some(stop) = self.refine() {
                        return Err(stop);
                    }
                }
                if self.best.as_ref().is_none_or(|b| nodes[id].h < b.h) {
                    self.best = Some(Best {
                        h: nodes[id].h,
                        g: nodes[id].g,
                        steps: self.extract(&nodes, id),
                        state: state.clone(),
                    });
                }
                let g = nodes[id].g;
                if opts.trace {
                    let goal = self.goal_holds(&state);
                    let h = self.h(&state, &goal);
                    let via = match &nodes[id].step {
                        Some((a, params, _)) => {
                            let ga = &self.inst.actions[*a];
                            let args: Vec<String> =
                                params.iter().map(|v| self.inst.value_text(v)).collect();
                            format!(
                                "({} {})",
                                self.inst.domain.actions[ga.action].name,
                                args.join(" ")
                            )
                        }
                        None => "the initial state".to_string(),
                    };
                    eprintln!(
                        "; expansion {} (round {}, {n} samples per key): g = {g:.3}, h = {}, reached by {via}",
                        stats.node_expansions,
                        stats.rounds,
                        h.map_or("unreachable".to_string(), |h| format!("{h}"))
                    );
                }
                // Successors one at a time: the first that reaches the goal ends the search
                // before the others are built (or their actions sampled).
                let mut successors = self.successors_of(&state);
                loop {
                    let (action, params, cost, next, after) =
                        match self.next_successor(&mut successors, &state, n) {
                            Ok(Some(succ)) => succ,
                            Ok(None) => break,
                            Err(None) => return Err(self.timeout(start, opts)),
                            Err(Some(e)) => return Err(Stop::Error(e)),
                        };
                    stats.generated += 1;
                    if closed.contains_key(&next) {
                        continue;
                    }
                    let g2 = g + cost;
                    let goal = self.inst.goal_holds_in(&self.providers, &next, &after);
                    // Goal test on generation: a successor that reaches the goal through an
                    // edge that holds ends the search (the plan is not optimal, and weighted
                    // A* never promised it).
                    if goal.iter().all(|b| *b) && self.edge_ok(action, &params, &state) {
                        let goal_id = nodes.len();
                        nodes.push(Node {
                            state: next,
                            parent: Some(id),
                            step: Some((action, params, cost)),
                            g: g2,
                            h: 0.0,
                        });
                        return Ok(Some(self.extract(&nodes, goal_id)));
                    }
                    let Some(h) = self
                        .heuristic
                        .estimate_in(&self.providers, &next, &after, &goal)
                    else {
                        continue;
                    };
                    pending.push(Pending {
                        state: next,
                        parent: id,
                        action,
                        params,
                        cost,
                        g: g2,
                        h,
                    });
                    open.push(Entry {
                        f: g2 + opts.weight * h,
                        h,
                        seq,
                        pending: pending.len() - 1,
                    });
                    seq += 1;
                }
            }
            // Pop the best candidate and check its edge lazily.
            loop {
                let Some(e) = open.pop() else { return Ok(None) };
                let p = &pending[e.pending];
                if closed.contains_key(&p.state) {
                    continue;
                }
                if self.deadline.passed() {
                    return Err(self.timeout(start, opts));
                }
                if let Some(ci) = self.edge_failure(p.action, &p.params, &nodes[p.parent].state) {
                    // Dropped; another edge may still reach this state.
                    stats.lazy_rejections += 1;
                    let action = self.inst.actions[p.action].action;
                    self.tally.borrow_mut()[action].lazy_rejected += 1;
                    self.refuse(action, self.cond_reason(action, ci));
                    continue;
                }
                let p = &pending[e.pending];
                let id = nodes.len();
                nodes.push(Node {
                    state: p.state.clone(),
                    parent: Some(p.parent),
                    step: Some((p.action, p.params.clone(), p.cost)),
                    g: p.g,
                    h: p.h,
                });
                closed.insert(p.state.clone(), id);
                frontier.push(id);
                break;
            }
        }
    }

    fn extract(&self, nodes: &[Node], mut id: usize) -> Vec<Step> {
        let mut steps = vec![];
        while let (Some(parent), Some((action, params, cost))) = (nodes[id].parent, &nodes[id].step)
        {
            steps.push(Step {
                action: *action,
                params: params.clone(),
                cost: *cost,
                state: nodes[id].state.clone(),
            });
            id = parent;
        }
        steps.reverse();
        steps
    }
}
