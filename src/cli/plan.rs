//! `c3c plan`: compile, plan, re-validate and print the plan (text or `c3c-plan/1`).

use super::{
    internal_error, json_text, load_instance_within, ranges, usage_error, write_output, Contracts,
};
use c3c::driver;
use c3c::planning::{Options, Status};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};

/// The largest `--timeout`, seconds (about 11.6 days).
pub const MAX_TIMEOUT_S: f64 = ranges::MAX_TIMEOUT_S;

#[derive(Clone, Copy, clap::ValueEnum, PartialEq)]
pub enum PlanFormat {
    Text,
    Json,
}

#[derive(clap::Args)]
pub struct Args {
    domain: PathBuf,
    problem: PathBuf,
    /// Contract provider for motion and pushing: global (freespace components) or local (straight-line sweeps).
    #[arg(long, value_enum, default_value = "global")]
    contracts: Contracts,
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Time limit in seconds, from the start of the command: reading, grounding, search and re-validation (above 0, at most 1e6).
    #[arg(long, default_value_t = 60.0, value_parser = ranges::timeout)]
    timeout: f64,
    /// Stop after drawing this many samples in all.
    #[arg(long)]
    max_samples: Option<u64>,
    /// Stop after expanding this many states in all.
    #[arg(long)]
    max_expansions: Option<u64>,
    /// Samples per sampler key in the first round (doubled each time the graph is exhausted; 1 to 1024, the samples-per-key cap).
    #[arg(long, default_value_t = 16, value_parser = ranges::initial_samples)]
    initial_samples: usize,
    /// When there is no plan, print its explanation in full (the default text has a short summary).
    #[arg(long)]
    explain: bool,
    /// Print every node expansion to standard error.
    #[arg(long)]
    trace: bool,
    /// Heuristic weight w in f = g + w h.
    #[arg(long, default_value_t = 2.0, value_parser = ranges::weight)]
    weight: f64,
    #[arg(long, value_enum, default_value = "text")]
    format: PlanFormat,
    /// Write the plan to this file instead of standard output.
    #[arg(short, long)]
    output: Option<PathBuf>,
}

pub fn run(a: Args) -> ExitCode {
    // The budget's clock starts with the command.
    let clock = Instant::now();
    let timeout_ok = a.timeout.is_finite() && a.timeout > 0.0;
    let weight_ok = a.weight.is_finite() && a.weight >= 0.0;
    if !timeout_ok || !weight_ok || a.initial_samples == 0 {
        eprintln!("error: --timeout must be positive, --weight non-negative and --initial-samples at least 1");
        return usage_error();
    }
    if let Err(e) = check_budgets(a.timeout, a.initial_samples) {
        eprintln!("error: {e}");
        return usage_error();
    }
    let timeout = Duration::from_secs_f64(a.timeout);
    let deadline = c3c::compile::Deadline::after(clock, timeout);
    let inst = match load_instance_within(&a.domain, &a.problem, deadline) {
        Ok(inst) => inst,
        Err(code) => return code,
    };
    let opts = Options {
        mode: a.contracts.into(),
        seed: a.seed,
        timeout: Some(timeout),
        clock: Some(clock),
        max_samples: a.max_samples,
        max_expansions: a.max_expansions,
        initial_samples: a.initial_samples,
        weight: a.weight,
        trace: a.trace,
        ..Options::default()
    };
    let (outcome, validation) = driver::plan(&inst, &opts);
    let run = driver::PlanRun {
        inst: &inst,
        opts: &opts,
        outcome: &outcome,
        validation: &validation,
    };
    let text = match a.format {
        PlanFormat::Text => driver::plan_text_explained(&run, a.explain),
        PlanFormat::Json => match json_text(&driver::plan_document(&run)) {
            Ok(t) => t,
            Err(code) => return code,
        },
    };
    if let Err(code) = write_output(a.output.as_deref(), &text) {
        return code;
    }
    if !validation.is_empty() {
        // The plan found failed re-validation: written as unsolved, and a bug in c3c.
        eprintln!(
            "error: internal error: the plan found failed re-validation (this is a bug in c3c): {}",
            validation.join("; ")
        );
        return internal_error();
    }
    if outcome.status == Status::Solved {
        return ExitCode::SUCCESS;
    }
    if a.output.is_some() || a.format == PlanFormat::Json {
        eprintln!(
            "{}: {}",
            match outcome.status {
                Status::Infeasible => "infeasible",
                _ => "unsolved",
            },
            outcome.reason.clone().unwrap_or_default()
        );
    }
    ExitCode::from(1)
}

/// The caps of the budget flags (exit 2 past them): `--timeout` at most [`MAX_TIMEOUT_S`],
/// `--initial-samples` at most the samples-per-key cap.
pub fn check_budgets(timeout: f64, initial_samples: usize) -> Result<(), String> {
    if timeout > MAX_TIMEOUT_S {
        return Err(format!(
            "--timeout {timeout} is above its cap of {MAX_TIMEOUT_S} s"
        ));
    }
    let cap = Options::default().max_samples_per_key;
    if initial_samples > cap {
        return Err(format!(
            "--initial-samples {initial_samples} is above its cap of {cap} (the samples-per-key cap: a key never holds more samples)"
        ));
    }
    Ok(())
}
