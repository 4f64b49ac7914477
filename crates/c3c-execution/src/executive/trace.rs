//! The trace of a run as a `c3c-run/1` document ([`c3c_formats::run`]).

use super::Run;
use c3c_formats::run::{RunInfo, RunTrace, Sample, SensedObstacle, FORMAT};

/// The `c3c-run/1` document of `run` (its outcome already filled in by the backend's
/// accounting), with the run's settings and the recorded samples.
pub fn trace(run: &Run, info: RunInfo, samples: Vec<Sample>) -> RunTrace {
    RunTrace {
        format: FORMAT.into(),
        plans: run.plans.clone(),
        events: run.events.clone(),
        sensed: run
            .sensed
            .iter()
            .map(|c| SensedObstacle {
                x: c.x,
                y: c.y,
                radius: c.radius,
            })
            .collect(),
        outcome: run.outcome.clone(),
        run: info,
        samples,
    }
}
