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
