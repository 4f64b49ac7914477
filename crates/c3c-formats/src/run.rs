//! `c3c-run/1`: the trace of `c3c run --output FILE` (see `docs/formats.md` and
//! `docs/execution.md`): every plan of the run, the events, what was sensed, the outcome, the
//! run's settings and the recorded samples of the robot.
//!
//! These types are the execution layer's own records too (it re-exports them), so what is
//! written is exactly what the executive recorded. Clearances that are infinite (nothing on the
//! robot's way) are written as `null`, as JSON has no infinity, and read back as infinity.

use crate::unknown::UnknownObstacle;
use crate::Format;
use schemars::JsonSchema;
use serde::{Deserialize, Deserializer, Serialize};
use std::collections::BTreeMap;

/// The format tag.
pub const FORMAT: &str = "c3c-run/1";

/// A `c3c-run/1` document.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct RunTrace {
    /// Always `"c3c-run/1"`.
    #[serde(deserialize_with = "crate::check_format::<_, RunTrace>")]
    #[schemars(extend("const" = "c3c-run/1"))]
    pub format: String,
    pub plans: Vec<PlanRecord>,
    pub events: Vec<Event>,
    /// The unknown obstacles as sensed (localised from the readings), in the order sensed.
    pub sensed: Vec<SensedObstacle>,
    pub outcome: RunOutcome,
    pub run: RunInfo,
    /// The robot, once per control period.
    pub samples: Vec<Sample>,
}

/// One plan of the run (the first, or a replan).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct PlanRecord {
    pub time: f64,
    pub reason: String,
    /// Why this plan was made: `null` for the first plan, else the replan's cause.
    #[serde(default)]
    pub cause: Option<ReplanCause>,
    pub planning_time_s: f64,
    pub node_expansions: u64,
    pub steps: usize,
    /// The `c3c-plan/1` document.
    pub plan: crate::plan::Plan,
    /// The problem text planned (replans only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub problem: Option<String>,
}

/// Why the executive replanned.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize, JsonSchema,
)]
#[serde(rename_all = "kebab-case")]
pub enum ReplanCause {
    /// A newly sensed obstacle broke the running step's contract (or, with local contracts, a
    /// later step's straight line).
    ContractBroken,
    /// A step ended away from its planned effect (the robot's pose, support or grasp, or a moved
    /// body's pose, beyond the declared tolerances), or the plan ended without the goal holding.
    EffectNotReached,
    /// The backend refused a transitional behaviour (Mount, a jump).
    BehaviourRefused,
    /// A motion made no progress.
    Stall,
}

impl ReplanCause {
    pub const ALL: [ReplanCause; 4] = [
        ReplanCause::ContractBroken,
        ReplanCause::EffectNotReached,
        ReplanCause::BehaviourRefused,
        ReplanCause::Stall,
    ];

    pub fn name(self) -> &'static str {
        match self {
            ReplanCause::ContractBroken => "contract-broken",
            ReplanCause::EffectNotReached => "effect-not-reached",
            ReplanCause::BehaviourRefused => "behaviour-refused",
            ReplanCause::Stall => "stall",
        }
    }
}

/// Replans per cause.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
pub struct ReplanCauses {
    pub contract_broken: usize,
    pub effect_not_reached: usize,
    pub behaviour_refused: usize,
    pub stall: usize,
}

impl ReplanCauses {
    pub fn count(&mut self, cause: ReplanCause) {
        *self.get_mut(cause) += 1;
    }

    fn get_mut(&mut self, cause: ReplanCause) -> &mut usize {
        match cause {
            ReplanCause::ContractBroken => &mut self.contract_broken,
            ReplanCause::EffectNotReached => &mut self.effect_not_reached,
            ReplanCause::BehaviourRefused => &mut self.behaviour_refused,
            ReplanCause::Stall => &mut self.stall,
        }
    }

    pub fn get(&self, cause: ReplanCause) -> usize {
        match cause {
            ReplanCause::ContractBroken => self.contract_broken,
            ReplanCause::EffectNotReached => self.effect_not_reached,
            ReplanCause::BehaviourRefused => self.behaviour_refused,
            ReplanCause::Stall => self.stall,
        }
    }

    /// The sum of two counts.
    pub fn add(&mut self, other: &ReplanCauses) {
        for c in ReplanCause::ALL {
            *self.get_mut(c) += other.get(c);
        }
    }

    pub fn total(&self) -> usize {
        ReplanCause::ALL.iter().map(|c| self.get(*c)).sum()
    }
}

/// Where a pushed body ended against its planned pose, at the end of the push step that moved
/// it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct PushError {
    pub body: String,
    /// Distance of the body's actual position from the planned one, metres.
    pub position_m: f64,
    /// The body's heading error, degrees (absolute).
    pub heading_deg: f64,
}

/// Something that happened, at simulated time `t`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Event {
    pub t: f64,
    pub kind: String,
    pub detail: String,
}

/// A sensed obstacle, as the robot's map holds it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct SensedObstacle {
    pub x: f64,
    pub y: f64,
    pub radius: f64,
}

/// How the run ended, and its figures.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct RunOutcome {
    pub reached_goal: bool,
    pub collisions: usize,
    pub replans: usize,
    /// The replans, per cause.
    #[serde(default)]
    pub replan_causes: ReplanCauses,
    /// Contract breaks detected by the monitor (each led to a replan or the end).
    pub contract_breaks: usize,
    /// `null` when nothing was ever in range (infinite clearance).
    #[serde(deserialize_with = "null_as_infinity")]
    #[schemars(with = "Option<f64>")]
    pub min_clearance: f64,
    /// `null` when nothing was ever in range (infinite clearance).
    #[serde(deserialize_with = "null_as_infinity")]
    #[schemars(with = "Option<f64>")]
    pub min_clearance_known: f64,
    /// `null` when nothing was ever in range (infinite clearance).
    #[serde(deserialize_with = "null_as_infinity")]
    #[schemars(with = "Option<f64>")]
    pub min_clearance_unknown: f64,
    pub sim_time_s: f64,
    pub distance: f64,
    pub steps_executed: usize,
    pub planning_time_s: f64,
    pub unknown_obstacles: usize,
    pub sensed_obstacles: usize,
    /// Reactive control steps, and the mean and largest wall-clock time of one, microseconds.
    pub control_steps: u64,
    pub control_step_mean_us: f64,
    pub control_step_max_us: f64,
    /// Control steps where the safety filter held the robot back (the reactive layer's command
    /// would have entered an obstacle of the map).
    pub safety_stops: u64,
    /// Motions the reactive layer could not finish, completed along a shortest route of the
    /// map's component with straight segments.
    pub route_fallbacks: u64,
    /// Every push step's pushed body: how far from its planned pose it ended.
    #[serde(default)]
    pub push_errors: Vec<PushError>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
    /// Why the run ended, typed (absent in traces written before it existed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub end: Option<RunEnd>,
}

/// Why a run ended. `replan-infeasible` and `replan-unsolved` tell a replanning problem that
/// is proved to have no plan (the proof's reason, as `c3c plan` gives it) from one whose
/// budget (the replan time limit or the sample budget) ran out without an answer.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum RunEnd {
    /// The original problem's goal holds in the actual state.
    GoalReached,
    /// The first plan was proved infeasible.
    PlanInfeasible { reason: String },
    /// The first plan found nothing within its budget.
    PlanUnsolved { reason: String },
    /// A replan was proved infeasible: the sensed obstacles (or the state reached) leave no
    /// plan.
    ReplanInfeasible { replan: usize, reason: String },
    /// A replan found nothing within its budget (time limit or samples).
    ReplanUnsolved { replan: usize, reason: String },
    /// Another replan was needed, but the replanning budget (`--max-replans`) is spent.
    ReplansSpent { reason: String },
    /// A behaviour failed, the replanning problem did not compile, or the plan was executed
    /// and the goal does not hold.
    Failed { reason: String },
}

/// The run's settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct RunInfo {
    pub domain: String,
    pub problem: String,
    /// `global` or `local`.
    pub contracts: String,
    pub seed: u64,
    pub sensor: SensorInfo,
    /// The backend's limits and execution profile, by name (each backend has its own).
    pub limits: BTreeMap<String, f64>,
    pub control_period_s: f64,
    /// The unknown obstacles of the run (the simulator's ground truth).
    pub unknown: Vec<UnknownObstacle>,
    #[serde(default)]
    pub first_collision: Option<String>,
}

/// The range sensor's settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct SensorInfo {
    pub rays: usize,
    pub range: f64,
    pub noise_sd: f64,
}

/// The gait layer's behaviours (the paper's section 6, after Topping et al. 2019).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum Behaviour {
    Stand,
    Walk,
    PushWalk,
    /// The end of a Push-Walk: the robot and the held body turning rigidly about the centre of
    /// their enclosing disk (a rotation about a point, so not a unicycle motion; `v` is the
    /// forward part of the robot's velocity).
    PushTurn,
    Mount,
    Dismount,
    JumpUp,
    JumpAcross,
}

impl Behaviour {
    pub fn name(self) -> &'static str {
        match self {
            Behaviour::Stand => "stand",
            Behaviour::Walk => "walk",
            Behaviour::PushWalk => "push-walk",
            Behaviour::PushTurn => "push-turn",
            Behaviour::Mount => "mount",
            Behaviour::Dismount => "dismount",
            Behaviour::JumpUp => "jump-up",
            Behaviour::JumpAcross => "jump-across",
        }
    }
}

/// One recorded moment of a run: the robot's pose, command, behaviour and support (by name).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Sample {
    pub t: f64,
    pub x: f64,
    pub y: f64,
    pub theta: f64,
    pub v: f64,
    pub w: f64,
    pub behaviour: Behaviour,
    pub support: String,
}

fn null_as_infinity<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::INFINITY))
}

impl RunTrace {
    /// Reads a document: JSON of this shape with the format tag [`FORMAT`].
    pub fn from_json(text: &str) -> Result<Self, String> {
        let t: RunTrace =
            serde_json::from_str(text).map_err(|e| format!("not a {FORMAT} document: {e}"))?;
        if t.format != FORMAT {
            return Err(format!(
                "the format is `{}`, but c3c reads `{FORMAT}`",
                t.format
            ));
        }
        Ok(t)
    }

    /// The document as pretty-printed JSON.
    pub fn to_json(&self) -> Result<String, serde_json::Error> {
        serde_json::to_string_pretty(self)
    }
}

impl Format for RunTrace {
    const FORMAT: &'static str = FORMAT;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips_with_infinite_clearance() {
        let t = RunTrace {
            format: FORMAT.into(),
            plans: vec![],
            events: vec![Event {
                t: 0.5,
                kind: "plan".into(),
                detail: "2 steps".into(),
            }],
            sensed: vec![],
            outcome: RunOutcome {
                min_clearance_unknown: f64::INFINITY,
                ..RunOutcome::default()
            },
            run: RunInfo {
                domain: "d".into(),
                problem: "p".into(),
                contracts: "global".into(),
                seed: 3,
                sensor: SensorInfo {
                    rays: 90,
                    range: 3.0,
                    noise_sd: 0.0,
                },
                limits: BTreeMap::from([("walk_v".to_string(), 0.5)]),
                control_period_s: 0.01,
                unknown: vec![],
                first_collision: None,
            },
            samples: vec![Sample {
                t: 0.0,
                x: 1.0,
                y: 2.0,
                theta: 0.0,
                v: 0.0,
                w: 0.0,
                behaviour: Behaviour::PushWalk,
                support: "ground".into(),
            }],
        };
        let text = t.to_json().expect("serialises");
        assert!(text.contains("\"min_clearance_unknown\": null"));
        assert!(text.contains("\"push-walk\""));
        assert_eq!(RunTrace::from_json(&text), Ok(t));
    }
}
