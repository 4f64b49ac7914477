//! `c3c bench`: the paper's sweeps (`known`, `doorways`), the executed scenario (`unknown`),
//! reactive timing (`reactive`), and planning statistics of problem files.

use super::{
    instance_failure, internal_error, json_text, load_files, ranges, usage_error, Contracts,
    ExecutorArg,
};
use c3c::bench::{self as lib, parse_axis, Axis, FilesConfig, SweepRequest};
use std::path::PathBuf;
use std::process::ExitCode;

/// `c3c bench`: a sweep, or the form `c3c bench DOMAIN PROBLEM...`.
#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    sweep: Option<Sweep>,
    /// The domain, for the form `c3c bench DOMAIN PROBLEM...`.
    #[arg(required = true)]
    domain: Option<PathBuf>,
    /// The problems, for the form `c3c bench DOMAIN PROBLEM...`.
    #[arg(required = true)]
    problems: Vec<PathBuf>,
    /// Seeds 0..N.
    #[arg(long, default_value_t = 20, value_parser = ranges::seeds)]
    seeds: u64,
    /// Contract modes to run (both by default).
    #[arg(long, value_enum)]
    contracts: Option<Contracts>,
    /// Time limit per run, in seconds.
    #[arg(long, default_value_t = 60.0, value_parser = ranges::timeout)]
    timeout: f64,
    /// Parallel runs (all cores by default).
    #[arg(long, value_parser = ranges::jobs)]
    jobs: Option<usize>,
    /// Write one CSV row per run to this file.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Write the summary as JSON to this file.
    #[arg(long)]
    json: Option<PathBuf>,
    /// No progress bar (it is also hidden when standard error is not a terminal).
    #[arg(short, long)]
    quiet: bool,
}

/// Options shared by the sweeps.
#[derive(Clone, Debug, clap::Args)]
pub struct SweepArgs {
    /// Worlds per point: seeds 0..N (world and planner seed) [default: 20; --quick: 3 for known, 2 for doorways]
    #[arg(long, value_name = "N", value_parser = ranges::seeds)]
    pub seeds: Option<u64>,
    /// Time limit per run, in seconds [default: 60; --quick: 5]
    #[arg(long, value_name = "S", value_parser = ranges::timeout)]
    pub timeout: Option<f64>,
    /// A small configuration that finishes in about a minute on 2 cores (a subset of the axis, few seeds, a short limit); explicit options still win.
    #[arg(long)]
    pub quick: bool,
    /// Output directory [default: bench-out/SCENARIO, or bench-out/SCENARIO-quick with --quick]
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Parallel runs [default: all cores]
    #[arg(long, value_name = "N", value_parser = ranges::jobs)]
    pub jobs: Option<usize>,
    /// No progress bar (it is also hidden when standard error is not a terminal).
    #[arg(short, long)]
    pub quiet: bool,
    /// Run only the K-th of N deterministic slices of the sweep's worlds (merge the N outputs with `c3c bench merge`).
    #[arg(long, value_name = "K/N", value_parser = lib::parse_shard)]
    pub shard: Option<(usize, usize)>,
    /// The seed of the (random) order the worlds run in; the outputs do not depend on it.
    #[arg(long, value_name = "S", default_value_t = 0)]
    pub order_seed: u64,
    /// Per-run memory limit in MB: the address space of each run's process (setrlimit); a run that runs out is classed `out-of-memory`.
    #[arg(long, value_name = "MB", value_parser = ranges::memory_limit)]
    pub memory_limit: Option<f64>,
    /// Write a Slurm job-array script running the sweep as --shards shards, then exit.
    #[arg(long, value_name = "FILE")]
    pub emit_slurm: Option<PathBuf>,
    /// Shards of the --emit-slurm script.
    #[arg(long, value_name = "N", default_value_t = 4, value_parser = ranges::shards)]
    pub shards: usize,
}

impl From<&SweepArgs> for SweepRequest {
    fn from(a: &SweepArgs) -> Self {
        SweepRequest {
            seeds: a.seeds,
            timeout: a.timeout,
            quick: a.quick,
            out: a.out.clone(),
            jobs: a.jobs,
            quiet: a.quiet,
            shard: a.shard,
            order_seed: a.order_seed,
            memory_limit_mb: a.memory_limit,
            // Every run in a child process of this binary (peak memory, memory limit).
            isolate: if c3c::isolate::SUPPORTED {
                std::env::current_exe().ok()
            } else {
                None
            },
        }
    }
}

pub const SWEEP_HELP: &str = "\
Outputs (in --out DIR):
  runs.csv       one row per run: scenario, problem, obstacles, doorways, objects, seed, draw,
                 planner_seed, mode, protocol (main | retry | redraw), status, planning_time_s,
                 node_expansions, time_per_expansion_s, samples, plan_length, plan_cost, valid,
                 error (timeout | out-of-memory | crash), peak_memory_bytes, c3c_version,
                 commit, host, options
  summary.json   c3c-bench/1: configuration, medians and 5th/95th percentiles per point and
                 mode over the solved main runs, the local mode's success rate (known)
  *.png, *.svg   the figures
  worlds/        every generated problem, to replay a run with `c3c plan`

Exit codes:
  0  the sweep ran (unsolved runs are data, not errors)
  2  usage or output error
  3  internal error: a plan failed re-validation, or a bug in c3c";

/// `c3c bench known`, `doorways`, `unknown` and `reactive`.
#[derive(Clone, Debug, clap::Subcommand)]
pub enum Sweep {
    /// The known-environment experiment (paper, section 5.A): move a block among 0-20 random obstacles.
    ///
    /// Every (obstacle count, seed) world is planned in both contract modes. World `n`, `s` is
    /// the first draw of `c3c gen known --obstacles n --seed s` that the global mode solves
    /// within the time limit (planner seed `s`; draws it does not solve are `redraw` rows).
    /// For every world the global mode solved, the local mode plans --retries more times with
    /// planner seeds 1000000 * k + s: the local success rate is successes / attempts over those.
    ///
    /// Figures: known-time-per-expansion, known-expansions, known-planning-time (median and
    /// 5th-95th percentile band per mode, over solved runs) and known-success-rate.
    #[command(after_help = SWEEP_HELP)]
    Known(KnownArgs),
    /// The doorways experiment (paper, section 5.B): 1, 3 or 5 doorways, 0-7 movable objects.
    ///
    /// Every (doorways, objects, seed) world (`c3c gen doorways --doorways d --objects o --seed
    /// s`) is planned in both contract modes with planner seed s.
    ///
    /// Figure: doorways-planning-time (median planning time over solved runs, one line per
    /// doorway count and mode).
    #[command(after_help = SWEEP_HELP)]
    Doorways(DoorwaysArgs),
    /// The unknown-environment scenario executed on the simulated Minitaur (paper, section 6.B):
    /// seeded runs in both contract modes over the cases of Fig. 6 (no unknown obstacles, a few
    /// the hallway survives, a row that blocks it); collisions, goal-reached rate, replans.
    Unknown(UnknownArgs),
    /// The known-environment and doorways scenarios executed on the simulated Minitaur.
    ///
    /// Per scenario, contract mode and unknown setting (none, or --cylinders random unknown
    /// cylinders), seeds 0..N: known environment (10 s) mod 21 obstacles, doorways [1,3,5][s mod
    /// 3] doorways with (3 s) mod 8 objects. Reports per mode: runs, first plan found, goal
    /// reached, collisions, route fallbacks, replans per cause (contract-broken,
    /// effect-not-reached, behaviour-refused, stall) and the pushed bodies' final pose errors
    /// against the plan (max and 95th percentile).
    Execute(ExecuteArgs),
    /// Merge the outputs of the shards of one sweep (`--shard K/N`, every K once) into the outputs of the whole sweep.
    Merge(MergeArgs),
    /// Two sweeps side by side (output directories or runs.csv files): solved runs, median planning time and its ratio, median expansions.
    Compare(CompareArgs),
    /// One run of a sweep, in the child process the sweep starts (the problem's text on standard input, the report as one JSON line on standard output).
    #[command(hide = true)]
    RunOne(RunOneArgs),
    /// Time per reactive control step (diffeomorphism, Jacobian, readings, law, pull-back) with
    /// 20 familiar obstacles and sensed unknown ones.
    Reactive(ReactiveArgs),
    /// How well conditioned the reactive layer's diffeomorphism is: |Dh| and its condition
    /// number sampled on a grid over the freespace of each scenario's controller.
    Conditioning(ConditioningArgs),
}

#[derive(Clone, Debug, clap::Args)]
pub struct MergeArgs {
    /// The shards' output directories.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Where to write the merged runs.csv, summary.json, figures and worlds.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

#[derive(Clone, Debug, clap::Args)]
pub struct RunOneArgs {
    /// The problem's name (its file name without `.c3`).
    #[arg(long)]
    pub name: String,
    #[arg(long, value_enum)]
    pub mode: Contracts,
    #[arg(long)]
    pub seed: u64,
    /// Time limit, in seconds.
    #[arg(long, value_parser = ranges::timeout)]
    pub timeout: f64,
}

#[derive(Clone, Debug, clap::Args)]
pub struct CompareArgs {
    /// The first sweep (A).
    pub a: PathBuf,
    /// The second sweep (B).
    pub b: PathBuf,
}

#[derive(Clone, Debug, clap::Args)]
pub struct ConditioningArgs {
    /// Grid spacing, metres.
    #[arg(long, default_value_t = 0.05, value_parser = ranges::conditioning_step)]
    pub step: f64,
    /// Seeds of the generated worlds (known-environment and doorways) per complexity.
    #[arg(long, default_value_t = 2, value_parser = ranges::seeds)]
    pub seeds: u64,
}

#[derive(Clone, Debug, clap::Args)]
pub struct KnownArgs {
    /// Obstacle counts: a list or an inclusive range such as 0..20 [default: 0,5,10,15,20; --quick: 0,10,20]
    #[arg(long, value_name = "LIST", value_parser = parse_axis)]
    pub obstacles: Option<Axis>,
    /// Local-mode runs with other planner seeds on every world the global mode solved.
    #[arg(long, default_value_t = lib::DEFAULT_RETRIES, value_name = "N", value_parser = ranges::retries)]
    pub retries: usize,
    /// Draws of a world at most, until the global mode solves one.
    #[arg(long, default_value_t = 20, value_name = "N", value_parser = ranges::tries)]
    pub tries: u32,
    #[command(flatten)]
    pub common: SweepArgs,
}

#[derive(Clone, Debug, clap::Args)]
pub struct DoorwaysArgs {
    /// Doorway counts, among 1, 3 and 5 [default: 1,3,5]
    #[arg(long, value_name = "LIST", value_parser = parse_axis)]
    pub doorways: Option<Axis>,
    /// Movable-object counts, 0 to 7: a list or an inclusive range [default: 0..7; --quick: 0,1,3,5]
    #[arg(long, value_name = "LIST", value_parser = parse_axis)]
    pub objects: Option<Axis>,
    #[command(flatten)]
    pub common: SweepArgs,
}

#[derive(Clone, Debug, clap::Args)]
pub struct UnknownArgs {
    /// Runs per mode: seeds 0..N; seed s runs case s mod 3 (none, sparse, blocked).
    #[arg(long, default_value_t = 102, value_name = "N", value_parser = ranges::seeds)]
    pub seeds: u64,
    /// Only this contract mode (both by default).
    #[arg(long, value_enum)]
    pub contracts: Option<Contracts>,
    /// What drives Walk and Push-Walk under global contracts.
    #[arg(long, value_enum, default_value = "reactive")]
    pub executor: ExecutorArg,
    /// Planning time limit per (re)plan, seconds.
    #[arg(long, default_value_t = 30.0, value_parser = ranges::timeout)]
    pub timeout: f64,
    /// Parallel runs [default: all cores].
    #[arg(long, value_parser = ranges::jobs)]
    pub jobs: Option<usize>,
    /// Output directory: runs.csv and summary.json.
    #[arg(long, default_value = "bench-out/unknown")]
    pub out: PathBuf,
    #[arg(short, long)]
    pub quiet: bool,
}

#[derive(Clone, Copy, Debug, clap::ValueEnum, PartialEq)]
pub enum ExecScenario {
    Known,
    Doorways,
}

#[derive(Clone, Copy, Debug, clap::ValueEnum, PartialEq)]
pub enum ReportFormat {
    Text,
    Json,
}

#[derive(Clone, Debug, clap::Args)]
pub struct ExecuteArgs {
    /// Seeds 0..N per scenario, mode and unknown setting [default: 21; --quick: 2]
    #[arg(long, value_name = "N", value_parser = ranges::seeds)]
    pub seeds: Option<u64>,
    /// A small configuration for CI (2 seeds); explicit options still win.
    #[arg(long)]
    pub quick: bool,
    /// Random unknown cylinders in the runs that have them.
    #[arg(long, default_value_t = 3, value_name = "N", value_parser = ranges::unknown_random)]
    pub cylinders: usize,
    /// Only this contract mode (both by default).
    #[arg(long, value_enum)]
    pub contracts: Option<Contracts>,
    /// Only this scenario (both by default).
    #[arg(long, value_enum)]
    pub scenario: Option<ExecScenario>,
    /// Planning time limit per (re)plan, seconds.
    #[arg(long, default_value_t = 30.0, value_parser = ranges::timeout)]
    pub timeout: f64,
    /// Parallel runs [default: all cores].
    #[arg(long, value_parser = ranges::jobs)]
    pub jobs: Option<usize>,
    /// `text` (a table and the runs that missed their goal) or `json` (c3c-bench/1).
    #[arg(long, value_enum, default_value = "text")]
    pub format: ReportFormat,
    #[arg(short, long)]
    pub quiet: bool,
}

#[derive(Clone, Debug, clap::Args)]
pub struct ReactiveArgs {
    /// Control steps to time.
    #[arg(long, default_value_t = 20000, value_parser = ranges::reactive_steps)]
    pub steps: usize,
    /// Familiar obstacles (boxes) in a 15 m x 15 m world.
    #[arg(long, default_value_t = 20, value_parser = ranges::reactive_bodies)]
    pub obstacles: usize,
    /// Sensed unknown cylinders near the robot's way.
    #[arg(long, default_value_t = 5, value_parser = ranges::reactive_bodies)]
    pub unknown: usize,
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
}

pub fn run(a: Args) -> ExitCode {
    if let Some(sweep) = a.sweep {
        return sweep_command(sweep);
    }
    let Some(domain) = a.domain else {
        eprintln!(
            "error: expected `c3c bench known|doorways ...` or `c3c bench DOMAIN PROBLEM...`"
        );
        return usage_error();
    };
    let cfg = FilesConfig {
        seeds: a.seeds,
        contracts: a.contracts.map(Into::into),
        timeout: a.timeout,
        jobs: a.jobs,
        quiet: a.quiet,
    };
    if let Err(e) = cfg.check() {
        eprintln!("error: {e}");
        return usage_error();
    }
    let mut insts = vec![];
    for p in &a.problems {
        // A problem's compile gets a run's limit too: one cut short is planned as `unsolved`
        // (timeout) at once, as `c3c plan` would answer.
        let started = std::time::Instant::now();
        let within =
            c3c::compile::Deadline::after(started, std::time::Duration::from_secs_f64(a.timeout));
        let loaded = load_files(&domain, Some(p));
        match loaded.instance_within(within) {
            Ok(inst) => insts.push(inst),
            Err(e) => return instance_failure(&loaded, &e),
        }
    }
    let runs = match lib::files_bench(&insts, &cfg) {
        Ok(runs) => runs,
        Err(e) => {
            eprintln!("error: {e}");
            return usage_error();
        }
    };
    let sums = lib::summarize(&runs);
    print!("{}", lib::summary_table(&sums));
    if let Some(path) = &a.csv {
        if let Err(e) = std::fs::write(path, lib::csv(&runs)) {
            eprintln!("error: cannot write `{}`: {e}", path.display());
            return usage_error();
        }
    }
    if let Some(path) = &a.json {
        let text = match json_text(&lib::files_document(&cfg, &sums)) {
            Ok(t) => t,
            Err(code) => return code,
        };
        if let Err(e) = std::fs::write(path, text) {
            eprintln!("error: cannot write `{}`: {e}", path.display());
            return usage_error();
        }
    }
    if runs.iter().any(|r| !r.valid) {
        eprintln!("error: a plan failed re-validation");
        return internal_error();
    }
    ExitCode::SUCCESS
}

fn sweep_command(sweep: Sweep) -> ExitCode {
    let common = match &sweep {
        Sweep::Known(a) => Some(&a.common),
        Sweep::Doorways(a) => Some(&a.common),
        _ => None,
    };
    if let Some(c) = common {
        if let Some(path) = &c.emit_slurm {
            return emit_slurm(path, c);
        }
    }
    let cfg = match &sweep {
        Sweep::Known(a) => lib::known_config(
            a.obstacles.as_ref(),
            a.retries,
            a.tries,
            &(&a.common).into(),
        ),
        Sweep::Doorways(a) => {
            lib::doorways_config(a.doorways.as_ref(), a.objects.as_ref(), &(&a.common).into())
        }
        Sweep::Unknown(a) => {
            return exec_report(c3c::bench_exec::unknown_main(
                &c3c::bench_exec::UnknownArgs {
                    seeds: a.seeds,
                    contracts: a.contracts.map(Into::into),
                    executor: a.executor.into(),
                    timeout: a.timeout,
                    jobs: a.jobs,
                    out: a.out.clone(),
                    quiet: a.quiet,
                },
            ))
        }
        Sweep::Execute(a) => return execute_command(a),
        Sweep::Merge(a) => {
            return match lib::merge(&a.dirs, &a.out) {
                Ok((cfg, outcome)) => {
                    print!("{}", lib::sweep_report(&cfg, &outcome));
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    usage_error()
                }
            }
        }
        Sweep::RunOne(a) => return run_one(a),
        Sweep::Compare(a) => {
            return match lib::compare(&a.a, &a.b) {
                Ok(text) => {
                    print!("{text}");
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    usage_error()
                }
            }
        }
        Sweep::Conditioning(a) => {
            return exec_report(c3c::bench_exec::conditioning::conditioning_main(
                &c3c::bench_exec::conditioning::ConditioningArgs {
                    step: a.step,
                    seeds: a.seeds,
                },
            ))
        }
        Sweep::Reactive(a) => {
            return exec_report(c3c::bench_exec::reactive_main(
                &c3c::bench_exec::ReactiveArgs {
                    steps: a.steps,
                    obstacles: a.obstacles,
                    unknown: a.unknown,
                    seed: a.seed,
                },
            ))
        }
    };
    let cfg = match cfg {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            return usage_error();
        }
    };
    match lib::run_sweep(&cfg) {
        Ok(outcome) => {
            print!("{}", lib::sweep_report(&cfg, &outcome));
            if outcome.invalid_plans() > 0 {
                eprintln!(
                    "error: a plan failed re-validation (a bug in c3c; see `valid` in runs.csv)"
                );
                return internal_error();
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            usage_error()
        }
    }
}

/// `c3c bench run-one`: the problem from standard input, the report on standard output.
fn run_one(a: &RunOneArgs) -> ExitCode {
    use std::io::Read;
    let mut text = String::new();
    if let Err(e) = std::io::stdin().read_to_string(&mut text) {
        eprintln!("error: cannot read the problem from standard input: {e}");
        return usage_error();
    }
    match lib::run_one(&a.name, &text, a.mode.into(), a.seed, a.timeout)
        .and_then(|r| serde_json::to_string(&r).map_err(|e| e.to_string()))
    {
        Ok(line) => {
            println!("{line}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            usage_error()
        }
    }
}

/// `--emit-slurm FILE`: the sweep's command line (after `bench`) without the options the
/// script sets itself, as a Slurm job array.
fn emit_slurm(path: &std::path::Path, c: &SweepArgs) -> ExitCode {
    let argv: Vec<String> = std::env::args().collect();
    let start = argv
        .iter()
        .position(|a| a == "bench")
        .map_or(argv.len(), |i| i + 1);
    let mut args = vec![];
    let mut it = argv[start..].iter();
    while let Some(a) = it.next() {
        let flag = a.split('=').next().unwrap_or(a);
        if ["--emit-slurm", "--shards", "--shard", "--out", "--jobs"].contains(&flag) {
            if !a.contains('=') {
                it.next();
            }
            continue;
        }
        if a == "-q" || a == "--quiet" {
            continue;
        }
        args.push(a.clone());
    }
    let out = c
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("bench-out/sharded"));
    let text = lib::slurm_script(&args, c.shards, &out);
    if let Err(e) = std::fs::write(path, text) {
        eprintln!("error: cannot write `{}`: {e}", path.display());
        return usage_error();
    }
    println!(
        "wrote {} ({} shards; submit with `sbatch {}`)",
        path.display(),
        c.shards,
        path.display()
    );
    ExitCode::SUCCESS
}

/// `c3c bench execute`.
fn execute_command(a: &ExecuteArgs) -> ExitCode {
    use c3c::bench_exec::execute;
    let r = execute::execute_main(&execute::ExecuteArgs {
        seeds: a.seeds,
        quick: a.quick,
        cylinders: a.cylinders,
        contracts: a.contracts.map(Into::into),
        scenario: a.scenario.map(|s| match s {
            ExecScenario::Known => execute::Executed::Known,
            ExecScenario::Doorways => execute::Executed::Doorways,
        }),
        timeout: a.timeout,
        jobs: a.jobs,
        quiet: a.quiet,
    });
    exec_report(r.and_then(|(summary, runs)| match a.format {
        ReportFormat::Text => Ok(execute::report(&summary, &runs)),
        ReportFormat::Json => {
            c3c::bench::json_text(&summary).map_err(c3c::bench_exec::BenchError::Internal)
        }
    }))
}

/// Prints what an execution benchmark returned, with its exit code.
fn exec_report(r: Result<String, c3c::bench_exec::BenchError>) -> ExitCode {
    match r {
        Ok(text) => {
            print!("{text}");
            ExitCode::SUCCESS
        }
        Err(e @ c3c::bench_exec::BenchError::Usage(_)) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
        Err(e @ c3c::bench_exec::BenchError::Internal(_)) => {
            eprintln!("error: {e}");
            ExitCode::from(3)
        }
    }
}
