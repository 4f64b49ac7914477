//! The executive's one door to the deliberative layer: plan an instance, and evaluate its goal
//! in a state. Everything the execution layer takes from the planning pipeline passes here, so
//! the pipeline can sit in a crate below execution behind these two functions.

use c3c_search::planning::Options;
pub use c3c_search::planning::{Outcome, Status};
use c3c_task::{ContractContext, Instance, Mode, State};
use std::time::{Duration, Instant};

/// A plan of the run: the planner's outcome and its `c3c-plan/1` document.
pub struct Planned {
    pub outcome: Outcome,
    pub document: c3c_formats::plan::Plan,
}

/// How to plan: contracts, planner seed, time limit and sample budget.
pub struct PlanRequest {
    pub mode: Mode,
    pub seed: u64,
    pub timeout: Duration,
    pub max_samples: Option<u64>,
    /// When the plan's clock started (a replan: before its problem was compiled); `None`:
    /// when the search starts.
    pub clock: Option<Instant>,
}

/// Plans `inst` as `request` says, validated as `c3c plan` does.
pub fn plan(inst: &Instance, request: &PlanRequest) -> Planned {
    let popts = Options {
        mode: request.mode,
        seed: request.seed,
        timeout: Some(request.timeout),
        clock: request.clock,
        max_samples: request.max_samples,
        ..Options::default()
    };
    let (outcome, validation) = c3c_search::driver::plan(inst, &popts);
    let document = c3c_search::driver::plan_document(&c3c_search::driver::PlanRun {
        inst,
        opts: &popts,
        outcome: &outcome,
        validation: &validation,
    });
    Planned { outcome, document }
}

/// Whether every goal condition of `inst` holds in `state` (contracts decided in `mode`).
pub fn goal_holds(inst: &Instance, state: &State, mode: Mode) -> bool {
    let cx = ContractContext::new(&inst.problem.world, mode);
    inst.goal_holds(&cx, state).iter().all(|x| *x)
}
