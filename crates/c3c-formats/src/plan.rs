//! `c3c-plan/1`: the outcome of `c3c plan` (a plan, or why there is none), with statistics.

use super::world::Pose;
use super::Format;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A planning outcome: status, the plan's steps with the state after each, and statistics.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Plan {
    /// The contract mode of `motion` and `carry`.
    pub contracts: Contracts,
    /// The domain's name.
    pub domain: String,
    /// Why there is no plan, in structure: present exactly when the status is `unsolved`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub explanation: Option<Explanation>,
    /// Always `"c3c-plan/1"`.
    #[serde(deserialize_with = "super::check_format::<_, Plan>")]
    #[schemars(extend("const" = "c3c-plan/1"))]
    pub format: String,
    /// The initial state.
    pub initial: State,
    /// The problem's name.
    pub problem: String,
    /// When the status is `infeasible` because a proof made before search says so: what was
    /// proved (absent otherwise).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub proof: Option<Proof>,
    /// Why the status is not `solved` (`null` when solved).
    pub reason: Option<String>,
    /// The planner's seed.
    pub seed: u64,
    pub stats: Stats,
    pub status: Status,
    /// The plan, in order; empty when there is none.
    pub steps: Vec<Step>,
    /// True only when solved and the plan was re-validated before it was written.
    pub validated: bool,
}

impl Format for Plan {
    const FORMAT: &'static str = "c3c-plan/1";
}

/// How `motion` and `carry` are decided.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum Contracts {
    /// Same connected component of the freespace.
    Global,
    /// Collision-free straight-line sweep.
    Local,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// A plan was found and re-validated.
    Solved,
    /// Not solved within the budget.
    Unsolved,
    /// Proven unsolvable by relaxed reachability.
    Infeasible,
}

/// A proof that no plan exists, made before search (see `docs/infeasibility.md`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Proof {
    /// The contract providers the proof is about (`motion`, `jump`, `carry`, ...).
    pub contracts: Vec<String>,
    /// The goal proved unreachable, as written.
    pub goal: String,
    pub kind: ProofKind,
    /// The contract modes in which the proof holds.
    pub modes: Vec<Contracts>,
    /// What the proof names: a body, a region, a component, an action or a variable.
    pub subject: String,
}

/// What kind of proof.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum ProofKind {
    /// No freespace component the robot can walk and jump to meets the goal.
    Component,
    /// The goal region is too small for the body that must stand in it.
    Footprint,
    /// The goal needs a movable body that can never be pushed.
    Immovable,
    /// Relaxed reachability over the discrete variables (including never-set ones).
    Relaxed,
}

/// A value of an action argument or a state variable: an object's name, a pose `[x, y,
/// theta]` or a real; `none` and unset are `null` (an `Option` around it).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(untagged)]
pub enum Value {
    Object(String),
    Pose(Pose),
    Real(f64),
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Step {
    /// The action's name.
    pub action: String,
    /// One entry per parameter, keyed by its name without the `?`.
    pub args: BTreeMap<String, Option<Value>>,
    /// This step's cost.
    pub cost: f64,
    /// The state after the step.
    pub state: State,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct State {
    /// One entry per movable body, keyed by name.
    pub bodies: BTreeMap<String, BodyState>,
    pub robot: RobotState,
    /// Every grounded state variable not bound to the world, keyed by its label `(NAME arg ...)`.
    pub variables: BTreeMap<String, Option<Value>>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct BodyState {
    /// The body it stands on.
    pub on: Option<String>,
    /// World frame, rounded to 1e-9.
    pub pose: Pose,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct RobotState {
    /// The movable body it holds.
    pub holding: Option<String>,
    /// The body it stands on.
    pub on: String,
    /// World frame, rounded to 1e-9.
    pub pose: Pose,
}

/// Search statistics.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Stats {
    pub contracts: ContractStats,
    /// Successors generated.
    pub generated: u64,
    /// Edges dropped when their expensive contracts failed the lazy check.
    pub lazy_rejections: u64,
    /// States expanded.
    pub node_expansions: u64,
    /// Sum of the step costs.
    pub plan_cost: f64,
    /// Number of steps.
    pub plan_length: usize,
    /// Wall-clock time of the search, s.
    pub planning_time_s: f64,
    /// Search rounds (samples per key double between rounds).
    pub rounds: u32,
    /// Per domain sampler name.
    pub samplers: BTreeMap<String, SamplerCount>,
    /// Candidate poses drawn by all samplers.
    pub samples: u64,
    /// Samples per sampler key in the last round.
    pub samples_per_key: usize,
    /// `planning_time_s / node_expansions` (0 without expansions).
    pub time_per_expansion_s: f64,
}

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct ContractStats {
    /// Freespace lookups served from the cache.
    pub freespace_cache_hits: u64,
    /// Freespaces computed (global mode).
    pub freespace_computations: u64,
    /// Per contract provider name.
    pub per_provider: BTreeMap<String, Count>,
    /// Collision worlds built for sweeps (local mode).
    pub sweep_worlds: u64,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
pub struct Count {
    pub calls: u64,
    pub successes: u64,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
pub struct SamplerCount {
    /// Times the search asked the sampler for samples.
    pub calls: u64,
    /// Candidate poses drawn.
    pub drawn: u64,
    /// Samples returned (after the certified facts were checked).
    pub returned: u64,
    /// Calls that returned at least one sample.
    pub successes: u64,
}

/// Why an `unsolved` run found no plan: what the search tried, what refused it, how close it
/// came and which budget stopped it.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Explanation {
    /// Per action schema, in the order of action names.
    pub actions: Vec<ActionExplanation>,
    /// The best partial plan reached: the expanded state of lowest heuristic (the first one
    /// reached on ties), `null` when nothing was expanded.
    pub best: Option<PartialPlan>,
    /// The budgets that stopped the search (empty when the search ended for another reason).
    pub budgets: Vec<Budget>,
    /// Per goal condition, in the problem's order.
    pub goals: Vec<GoalStatus>,
    /// Groundings not made because the deadline passed while grounding (the search did not
    /// run then).
    pub groundings_skipped: usize,
    /// Whether the relaxation was built; `false` when the budget was spent before the search,
    /// and then the goals' relaxed estimates are `null` and say nothing.
    pub relaxed: bool,
    /// Sampler keys (a sampler and its inputs) the search asked that never returned a valid
    /// sample, sorted by sampler name then inputs; at most 50.
    pub samplers: Vec<EmptySamplerKey>,
    /// Sampler keys that never returned a sample beyond the 50 listed.
    pub samplers_omitted: usize,
}

/// What the search did with one action schema.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct ActionExplanation {
    /// The action's name.
    pub action: String,
    /// Its groundings kept by grounding (discrete parameters fixed).
    pub groundings: usize,
    /// Its groundings removed by grounding (provably never applicable).
    pub pruned: usize,
    /// Times a grounding was tried on an expanded state (its discrete preconditions held).
    pub tried: u64,
    /// Successors it produced that passed every requirement checked at generation.
    pub generated: u64,
    /// Successors dropped by the lazy check of an expensive contract.
    pub lazy_rejected: u64,
    /// Per reason (a contract name, `condition` for a discrete or numeric condition,
    /// `no-sample` for a sampler that returned nothing, `effect` for effects that did not
    /// apply): how many tries or successors it refused.
    pub rejected_by: BTreeMap<String, u64>,
    /// The reason that refused the most (ties: the first in name order), `null` if none did.
    pub most_rejected_by: Option<String>,
}

/// A sampler key that produced no valid sample.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct EmptySamplerKey {
    /// The domain sampler's name.
    pub sampler: String,
    /// Its inputs, as written in the text form of plans.
    pub inputs: Vec<String>,
    /// Times the search asked.
    pub calls: u64,
    /// Candidates drawn.
    pub drawn: u64,
    /// Candidates that reached the certificate check.
    pub candidates: u64,
    /// The certified contract that rejected the most candidates (`null` when no candidate was
    /// drawn: the sampler's own geometry had none).
    pub certifying_contract: Option<String>,
    /// Per certified contract: the candidates it rejected.
    pub rejected_by: BTreeMap<String, u64>,
}

/// The relaxed status of one goal condition.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct GoalStatus {
    /// The condition as written, arguments substituted.
    pub goal: String,
    /// Whether it holds in the initial state.
    pub initially: bool,
    /// Whether it holds in the best partial plan's state.
    pub in_best: bool,
    /// The relaxed estimate of reaching it alone from the initial state (the FF heuristic: a
    /// relaxed plan's length over discrete reachability, heights and fixed footprints; 0 when
    /// it holds), `null` when the relaxation proves it unreachable.
    pub relaxed_initial: Option<f64>,
    /// The same from the best partial plan's state.
    pub relaxed_best: Option<f64>,
}

/// The best partial plan: the steps from the initial state to the expanded state of lowest
/// heuristic, and that state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct PartialPlan {
    /// The heuristic estimate of its state.
    pub h: f64,
    /// The cost of its steps.
    pub cost: f64,
    /// Its steps, in order (empty: the initial state itself).
    pub steps: Vec<Step>,
    /// The state it reaches.
    pub state: State,
}

/// A budget that stopped the search.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "budget", rename_all = "kebab-case")]
pub enum Budget {
    /// `--timeout`: seconds allowed and seconds used (from the start of the run's clock).
    Timeout { limit_s: f64, elapsed_s: f64 },
    /// `--max-samples`: candidates drawn in all.
    Samples { limit: u64 },
    /// The samples-per-key cap: a further round would pass it.
    SamplesPerKey { limit: usize },
    /// `--max-expansions`: states expanded in all.
    Expansions { limit: u64 },
}
