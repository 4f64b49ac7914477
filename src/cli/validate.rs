//! `c3c validate`: replay a plan (`c3c-plan/1` JSON or the text `c3c plan` prints) against a
//! domain and a problem and report the first failing step (exit 0 valid, 1 invalid, 2 input
//! error).

use super::{instance_failure, load_files, usage_error, Contracts, MAX_FILE_SIZE};
use c3c::diagnostics::render_human;
use c3c::validate::{self, read::ReadError};
use std::io::IsTerminal as _;
use std::path::PathBuf;
use std::process::ExitCode;

pub const VALIDATE_EXIT_HELP: &str = "\
Exit codes:
  0  the plan is valid: every requirement holds, the effects give the recorded states, the world invariants hold on every state and the goal holds at the end
  1  the plan is invalid: the first failing step is reported with the condition that failed
  2  usage or input error: bad arguments, unreadable or invalid files, a plan for another problem
  3  internal error: a bug in c3c";

#[derive(clap::Args)]
pub struct Args {
    domain: PathBuf,
    problem: PathBuf,
    /// The plan: a `c3c-plan/1` JSON document (`c3c plan --format json`) or the text `c3c plan` prints.
    plan: PathBuf,
    /// Contract mode to check motion and pushing in (default: the mode the plan says it was made in, else global).
    #[arg(long, value_enum)]
    contracts: Option<Contracts>,
}

pub fn run(a: Args) -> ExitCode {
    let loaded = load_files(&a.domain, Some(&a.problem));
    let inst = match loaded.instance() {
        Ok(inst) => inst,
        Err(e) => return instance_failure(&loaded, &e),
    };
    let name = a.plan.display().to_string();
    let too_big = std::fs::metadata(&a.plan).is_ok_and(|m| m.len() > MAX_FILE_SIZE);
    if too_big {
        eprintln!("error: plan `{name}` is larger than {MAX_FILE_SIZE} bytes");
        return usage_error();
    }
    let text = match std::fs::read_to_string(&a.plan) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: cannot read plan `{name}`: {e}");
            return usage_error();
        }
    };
    let color = std::io::stdout().is_terminal();
    let show = |failures: &[validate::Failure]| {
        let diags: Vec<_> = failures
            .iter()
            .filter_map(validate::report::diagnostic)
            .collect();
        print!("{}", render_human(&diags, &loaded.sources, color));
    };
    let plan = match validate::read::read_plan(&inst, &name, &text) {
        Ok(p) => p,
        Err(ReadError::Input(m)) => {
            eprintln!("error: {m}");
            return usage_error();
        }
        Err(ReadError::Invalid(f)) => {
            println!("invalid: {f}");
            show(std::slice::from_ref(&f));
            return ExitCode::from(1);
        }
    };
    let mode = a
        .contracts
        .map(Into::into)
        .or(plan.mode)
        .unwrap_or(c3c::contracts::Mode::Global);
    let recorded = |i: usize, s: &c3c::compile::State| {
        plan.recorded
            .get(i)
            .and_then(|doc| validate::read::state_difference(&inst, doc, s))
    };
    let replay = validate::replay(&inst, mode, &plan.steps, &recorded);
    if replay.is_valid() {
        println!(
            "valid: {} step{} replayed with contracts {}; every requirement, effect and world invariant holds, and the goal holds at the end",
            plan.steps.len(),
            if plan.steps.len() == 1 { "" } else { "s" },
            mode.name()
        );
        return ExitCode::SUCCESS;
    }
    let first = &replay.failures[0];
    println!(
        "invalid (contracts {}): {} ({} step{} before it valid)",
        mode.name(),
        first,
        replay.steps_ok,
        if replay.steps_ok == 1 { "" } else { "s" }
    );
    show(&replay.failures);
    ExitCode::from(1)
}
