//! The `c3c` command line: clap definitions and dispatch. Each subcommand is a module of
//! `cli/`; the work is in the library.

mod cli;

use clap::{Parser, Subcommand};
use cli::EXIT_HELP;
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "c3c", version, about = "Compiler and planner for C3 (continuous constraint contract) domains", after_help = EXIT_HELP)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Compile a domain and a problem, plan, re-validate and print the plan.
    #[command(after_help = EXIT_HELP)]
    Plan(cli::plan::Args),
    /// Check a domain (and a problem) and report errors and lint findings.
    #[command(after_help = EXIT_HELP)]
    Lint(cli::lint::Args),
    /// Sweep an experiment of the paper (known, doorways) over its complexity axis and seeds in both contract modes, with figures; or plan problem files over many seeds (`c3c bench DOMAIN PROBLEM...`). Runs in parallel and reports medians.
    #[command(
        after_help = EXIT_HELP,
        args_conflicts_with_subcommands = true,
        subcommand_negates_reqs = true
    )]
    Bench(cli::bench::Args),
    /// Generate a scenario of the paper's experiments as a .c3 problem file.
    #[command(after_help = EXIT_HELP)]
    Gen {
        #[command(subcommand)]
        scenario: cli::gen::Scenario,
    },
    /// Plan, then execute the plan on the simulated Minitaur (reactive and gait layers, range sensor, unknown obstacles, replanning) and report the outcome.
    #[command(after_help = cli::run::RUN_EXIT_HELP)]
    Run(cli::run::Args),
    /// Replay a plan (c3c-plan/1 JSON or the text `c3c plan` prints) and report the first failing step with the condition that failed, the values involved and how to repair it.
    #[command(after_help = cli::validate::VALIDATE_EXIT_HELP)]
    Validate(cli::validate::Args),
    /// Format .c3 files in place (`--check`: exit 1 with a diff when a file is not formatted).
    Fmt(cli::fmt::Args),
    /// Run the language server over standard input and output (for editors).
    Lsp(cli::lsp::Args),
    /// Print the world of a problem as compiled (c3c-world/1 JSON).
    #[command(after_help = EXIT_HELP)]
    World(cli::world::Args),
    /// Draw the world of a problem from above (and a plan as numbered steps), as SVG or PNG.
    #[command(after_help = EXIT_HELP)]
    Render(cli::render::Args),
}

fn run(cli: Cli) -> ExitCode {
    // A deliberate crash, so that tests can check how a bug is reported.
    if std::env::var_os("C3C_INTERNAL_PANIC").is_some() {
        panic!("C3C_INTERNAL_PANIC is set: deliberate crash to test the crash report");
    }
    match cli.command {
        Command::Plan(a) => cli::plan::run(a),
        Command::Lint(a) => cli::lint::run(a),
        Command::Bench(a) => cli::bench::run(a),
        Command::Gen { scenario } => cli::gen::run(scenario),
        Command::Run(a) => cli::run::run(a),
        Command::Validate(a) => cli::validate::run(a),
        Command::World(a) => cli::world::run(a),
        Command::Fmt(a) => cli::fmt::run(a),
        Command::Lsp(a) => cli::lsp::run(a),
        Command::Render(a) => cli::render::run(a),
    }
}

fn main() -> ExitCode {
    std::panic::set_hook(Box::new(|info| {
        eprintln!(
            "error: internal error: this is a bug in c3c {}, please report it",
            env!("CARGO_PKG_VERSION")
        );
        eprintln!("  {info}");
    }));
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() {
                ExitCode::from(2)
            } else {
                ExitCode::SUCCESS
            };
        }
    };
    // Deep recursion is bounded by the reader; a bigger stack is a second line of defence.
    let worker = std::thread::Builder::new()
        .stack_size(64 * 1024 * 1024)
        .spawn(move || run(cli));
    match worker.map(|h| h.join()) {
        Ok(Ok(code)) => code,
        // No memory for the worker's stack (a `c3c bench` run under `--memory-limit`).
        Err(e) => {
            eprintln!("error: cannot start c3c's worker thread: {e}");
            cli::internal_error()
        }
        Ok(Err(_)) => cli::internal_error(),
    }
}
