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
    pub planning_time_s: f64,
    pub node_expansions: u64,
    pub steps: usize,
    /// The `c3c-plan/1` document.
    pub plan: crate::plan::Plan,
    /// The problem text planned (replans only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub problem: Option<String>,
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
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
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
