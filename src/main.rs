//! The `c3c` command line: argument parsing and output only; the work is in `c3c::driver`.

use c3c::bench::ContractsArg;
use c3c::compile::Instance;
use c3c::contracts::Mode;
use c3c::diagnostics::{render_human, render_json};
use c3c::driver;
use c3c::planning::{Options, Status};
use clap::{Parser, Subcommand, ValueEnum};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

const EXIT_HELP: &str = "\
Exit codes:
  0  success: a plan was found (plan), no findings (lint), output written (world)
  1  no plan (status unsolved or infeasible), or lint findings (lint reports invalid files as findings)
  2  usage or input error: bad arguments, unreadable files, invalid files (plan, world, render)
  3  internal error: a bug in c3c";

const RUN_EXIT_HELP: &str = "\
Exit codes:
  0  the goal was reached without collision
  1  the goal was not reached (no plan, replanning budget spent, a behaviour failed), or a collision happened
  2  usage or input error: bad arguments, unreadable or invalid files
  3  internal error: a bug in c3c";

#[derive(Parser)]
#[command(name = "c3c", version, about = "Compiler and planner for C3 (continuous constraint contract) domains", after_help = EXIT_HELP)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, ValueEnum, PartialEq)]
enum PlanFormat {
    Text,
    Json,
}

#[derive(Clone, Copy, ValueEnum, PartialEq)]
enum LintFormat {
    Human,
    Json,
}

#[derive(Clone, Copy, ValueEnum, PartialEq)]
enum WorldFormat {
    Json,
}

#[derive(Subcommand)]
enum Scenario {
    /// Move a block to the lower right corner among N random known obstacles (redrawn until the global planner solves it).
    Known {
        #[arg(long, default_value_t = 10)]
        obstacles: usize,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// Walls with 1, 3 or 5 doorways and 0..7 movable objects blocking them.
    Doorways {
        #[arg(long, default_value_t = 5)]
        doorways: usize,
        #[arg(long, default_value_t = 0)]
        objects: usize,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// The unknown-environment scenario's known part: a cheap hallway and a costlier route through a movable object.
    Unknown {
        #[arg(long, default_value_t = 0)]
        seed: u64,
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// Unknown obstacles (c3c-unknown/1 JSON) in the unknown-environment scenario's hallway, for the cases of the paper's Fig. 6.
    Hallway {
        #[arg(long, value_enum, default_value = "sparse")]
        case: c3c::bench_exec::hallway::HallwayCase,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
}

#[derive(Subcommand)]
enum Command {
    /// Compile a domain and a problem, plan, re-validate and print the plan.
    #[command(after_help = EXIT_HELP)]
    Plan {
        domain: PathBuf,
        problem: PathBuf,
        /// Contract provider for motion and pushing: global (freespace components) or local (straight-line sweeps).
        #[arg(long, value_enum, default_value = "global")]
        contracts: ContractsArg,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Planning time limit in seconds.
        #[arg(long, default_value_t = 60.0)]
        timeout: f64,
        /// Stop after drawing this many samples in all.
        #[arg(long)]
        max_samples: Option<u64>,
        /// Samples per sampler key in the first round (doubled each time the graph is exhausted).
        #[arg(long, default_value_t = 16)]
        initial_samples: usize,
        /// Print every node expansion to standard error.
        #[arg(long)]
        trace: bool,
        /// Heuristic weight w in f = g + w h.
        #[arg(long, default_value_t = 2.0)]
        weight: f64,
        #[arg(long, value_enum, default_value = "text")]
        format: PlanFormat,
        /// Write the plan to this file instead of standard output.
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// Check a domain (and a problem) and report errors and lint findings.
    #[command(after_help = EXIT_HELP)]
    Lint {
        #[arg(required_unless_present = "list")]
        domain: Option<PathBuf>,
        problem: Option<PathBuf>,
        #[arg(long, value_enum, default_value = "human")]
        format: LintFormat,
        /// List every diagnostic code and exit.
        #[arg(long)]
        list: bool,
    },
    /// Sweep an experiment of the paper (known, doorways) over its complexity axis and seeds in both contract modes, with figures; or plan problem files over many seeds (`c3c bench DOMAIN PROBLEM...`). Runs in parallel and reports medians.
    #[command(
        after_help = EXIT_HELP,
        args_conflicts_with_subcommands = true,
        subcommand_negates_reqs = true
    )]
    Bench {
        #[command(subcommand)]
        sweep: Option<c3c::bench::Sweep>,
        /// The domain, for the form `c3c bench DOMAIN PROBLEM...`.
        #[arg(required = true)]
        domain: Option<PathBuf>,
        /// The problems, for the form `c3c bench DOMAIN PROBLEM...`.
        #[arg(required = true)]
        problems: Vec<PathBuf>,
        /// Seeds 0..N.
        #[arg(long, default_value_t = 20)]
        seeds: u64,
        /// Contract modes to run (both by default).
        #[arg(long, value_enum)]
        contracts: Option<ContractsArg>,
        /// Time limit per run, in seconds.
        #[arg(long, default_value_t = 60.0)]
        timeout: f64,
        /// Parallel runs (all cores by default).
        #[arg(long)]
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
    },
    /// Generate a scenario of the paper's experiments as a .c3 problem file.
    #[command(after_help = EXIT_HELP)]
    Gen {
        #[command(subcommand)]
        scenario: Scenario,
    },
    /// Plan, then execute the plan on the simulated Minitaur (reactive and gait layers, range sensor, unknown obstacles, replanning) and report the outcome.
    #[command(after_help = RUN_EXIT_HELP)]
    Run(RunArgs),
    /// Print the world of a problem as compiled (c3c-world/1 JSON).
    #[command(after_help = EXIT_HELP)]
    World {
        problem: PathBuf,
        /// The domain the problem is written for (by default `domains/DOMAIN.c3` next to the problem's folder).
        #[arg(long)]
        domain: Option<PathBuf>,
        #[arg(long, value_enum, default_value = "json")]
        format: WorldFormat,
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// Draw the world of a problem from above (and a plan as numbered steps), as SVG or PNG.
    #[command(after_help = EXIT_HELP)]
    Render {
        problem: PathBuf,
        /// The domain the problem is written for (by default `domains/DOMAIN.c3` next to the problem's folder).
        #[arg(long)]
        domain: Option<PathBuf>,
        /// A c3c-plan/1 JSON file (`c3c plan DOMAIN PROBLEM --format json -o PLAN.json`) to draw.
        #[arg(long)]
        plan: Option<PathBuf>,
        /// The contracts' view: global draws the freespace components, local the sweeps of the walks (default: the plan's, else global).
        #[arg(long, value_enum)]
        contracts: Option<ContractsArg>,
        /// Draw the plan's final state: bodies at their final poses, the initial ones ghosted.
        #[arg(long = "final", requires = "plan")]
        final_state: bool,
        /// Pixels per SVG unit of a PNG output.
        #[arg(long, default_value_t = 1.0)]
        scale: f32,
        /// Write to this file (PNG if it ends in .png, SVG otherwise) instead of SVG on standard output.
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
}

fn write_output(path: &Option<PathBuf>, text: &str) -> Result<(), ExitCode> {
    match path {
        Some(p) => std::fs::write(p, text).map_err(|e| {
            eprintln!("error: cannot write `{}`: {e}", p.display());
            ExitCode::from(2)
        }),
        None => {
            print!("{text}");
            Ok(())
        }
    }
}

fn report(loaded: &driver::Loaded) {
    let color = std::io::stderr().is_terminal();
    eprint!(
        "{}",
        render_human(&loaded.diagnostics, &loaded.sources, color)
    );
}

/// Reads, checks and compiles a domain and a problem; on errors, reports them (exit code 2).
fn load_instance(
    domain: &std::path::Path,
    problem: &std::path::Path,
) -> Result<Instance, ExitCode> {
    let loaded = driver::load(domain, Some(problem));
    if loaded.has_errors() {
        report(&loaded);
        return Err(ExitCode::from(2));
    }
    match (loaded.domain.clone(), loaded.problem.clone()) {
        (Some(d), Some(p)) => c3c::builtins::compile(d, p).map_err(|e| {
            eprintln!("error: {e} (this is a bug in c3c)");
            ExitCode::from(3)
        }),
        _ => {
            report(&loaded);
            Err(ExitCode::from(2))
        }
    }
}

fn run(cli: Cli) -> ExitCode {
    // A deliberate crash, so that tests can check how a bug is reported.
    if std::env::var_os("C3C_INTERNAL_PANIC").is_some() {
        panic!("C3C_INTERNAL_PANIC is set: deliberate crash to test the crash report");
    }
    match cli.command {
        Command::Plan {
            domain,
            problem,
            contracts,
            seed,
            timeout,
            max_samples,
            initial_samples,
            weight,
            trace,
            format,
            output,
        } => {
            let timeout_ok = timeout.is_finite() && timeout > 0.0;
            let weight_ok = weight.is_finite() && weight >= 0.0;
            if !timeout_ok || !weight_ok || initial_samples == 0 {
                eprintln!("error: --timeout must be positive, --weight non-negative and --initial-samples at least 1");
                return ExitCode::from(2);
            }
            let inst = match load_instance(&domain, &problem) {
                Ok(inst) => inst,
                Err(code) => return code,
            };
            let opts = Options {
                mode: contracts.into(),
                seed,
                timeout: Some(Duration::from_secs_f64(timeout)),
                max_samples,
                initial_samples,
                weight,
                trace,
                ..Options::default()
            };
            let (outcome, validation) = driver::plan(&inst, &opts);
            let run = driver::PlanRun {
                inst: &inst,
                opts: &opts,
                outcome: &outcome,
                validation: &validation,
            };
            let text = match format {
                PlanFormat::Text => driver::plan_text(&run),
                PlanFormat::Json => format!("{:#}\n", driver::plan_json(&run)),
            };
            if let Err(code) = write_output(&output, &text) {
                return code;
            }
            if outcome.status == Status::Solved {
                ExitCode::SUCCESS
            } else {
                if output.is_some() || format == PlanFormat::Json {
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
        }
        Command::Lint {
            domain,
            problem,
            format,
            list,
        } => {
            if list {
                for c in c3c::diagnostics::codes::ALL {
                    println!("{}  {:<28} {}", c.code, c.name, c.summary);
                }
                return ExitCode::SUCCESS;
            }
            let Some(domain) = domain else {
                eprintln!("error: a DOMAIN is required (unless --list)");
                return ExitCode::from(2);
            };
            let mut loaded = driver::load(&domain, problem.as_deref());
            if !loaded.has_errors() {
                if let (Some(d), Some(p)) = (loaded.domain.clone(), loaded.problem.clone()) {
                    match c3c::builtins::compile(d, p) {
                        Ok(inst) => loaded.diagnostics.extend(driver::instance_lints(&inst)),
                        Err(e) => {
                            eprintln!("error: {e} (this is a bug in c3c)");
                            return ExitCode::from(3);
                        }
                    }
                }
            }
            match format {
                LintFormat::Human => {
                    let color = std::io::stdout().is_terminal();
                    print!(
                        "{}",
                        render_human(&loaded.diagnostics, &loaded.sources, color)
                    );
                    if loaded.diagnostics.is_empty() {
                        println!("no findings");
                    }
                }
                LintFormat::Json => {
                    println!("{:#}", render_json(&loaded.diagnostics, &loaded.sources))
                }
            }
            if loaded.diagnostics.is_empty() {
                ExitCode::SUCCESS
            } else if loaded
                .diagnostics
                .iter()
                .any(|d| d.code == c3c::diagnostics::codes::IO)
            {
                // A file that cannot be read is an input error, not a finding.
                ExitCode::from(2)
            } else {
                ExitCode::from(1)
            }
        }
        Command::Bench {
            sweep,
            domain,
            problems,
            seeds,
            contracts,
            timeout,
            jobs,
            csv,
            json,
            quiet,
        } => {
            if let Some(sweep) = sweep {
                return c3c::bench::sweep_main(&sweep);
            }
            let Some(domain) = domain else {
                eprintln!("error: expected `c3c bench known|doorways ...` or `c3c bench DOMAIN PROBLEM...`");
                return ExitCode::from(2);
            };
            c3c::bench::files_main(&c3c::bench::FilesArgs {
                domain,
                problems,
                seeds,
                contracts: contracts.map(Mode::from),
                timeout,
                jobs,
                csv,
                json,
                quiet,
            })
        }
        Command::Gen { scenario } => {
            let (text, output) = match scenario {
                Scenario::Known {
                    obstacles,
                    seed,
                    output,
                } => match c3c::scenarios::known_feasible(obstacles, seed, 20) {
                    Ok((text, _)) => (text, output),
                    Err(e) => {
                        eprintln!("error: {e}");
                        return ExitCode::from(1);
                    }
                },
                Scenario::Doorways {
                    doorways,
                    objects,
                    seed,
                    output,
                } => match c3c::scenarios::doorways(doorways, objects, seed) {
                    Ok(text) => (text, output),
                    Err(e) => {
                        eprintln!("error: {e}");
                        return ExitCode::from(2);
                    }
                },
                Scenario::Unknown { seed: _, output } => {
                    (c3c::scenarios::unknown_environment(), output)
                }
                Scenario::Hallway { case, seed, output } => {
                    let cyl = c3c::bench_exec::hallway::hallway_for_scenario(case, seed);
                    match c3c::execution::unknown::to_file(&cyl).to_json() {
                        Ok(text) => (text + "\n", output),
                        Err(e) => {
                            eprintln!("error: {e}");
                            return ExitCode::from(3);
                        }
                    }
                }
            };
            match write_output(&output, &text) {
                Ok(()) => ExitCode::SUCCESS,
                Err(c) => c,
            }
        }
        Command::Run(a) => run_command(a),
        Command::World {
            problem,
            domain,
            format: _,
            output,
        } => {
            if let Err(e) = std::fs::metadata(&problem) {
                eprintln!("error: cannot read `{}`: {e}", problem.display());
                return ExitCode::from(2);
            }
            let domain = domain.or_else(|| guess_domain(&problem));
            let Some(domain) = domain else {
                eprintln!(
                    "error: cannot tell which domain `{}` is for; pass --domain FILE",
                    problem.display()
                );
                return ExitCode::from(2);
            };
            let loaded = driver::load(&domain, Some(&problem));
            if loaded.has_errors() {
                report(&loaded);
                return ExitCode::from(2);
            }
            let Some(p) = &loaded.problem else {
                report(&loaded);
                return ExitCode::from(2);
            };
            match write_output(&output, &format!("{:#}\n", driver::world_json(p))) {
                Ok(()) => ExitCode::SUCCESS,
                Err(c) => c,
            }
        }
        Command::Render {
            problem,
            domain,
            plan,
            contracts,
            final_state,
            scale,
            output,
        } => {
            let Some(domain) = domain.or_else(|| guess_domain(&problem)) else {
                eprintln!(
                    "error: cannot tell which domain `{}` is for; pass --domain FILE",
                    problem.display()
                );
                return ExitCode::from(2);
            };
            let inst = match load_instance(&domain, &problem) {
                Ok(inst) => inst,
                Err(code) => return code,
            };
            let plan = match plan.as_deref().map(c3c::render::read_plan).transpose() {
                Ok(p) => p,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(2);
                }
            };
            let opts = c3c::render::RenderOptions {
                contracts: contracts.map(Mode::from),
                final_state,
                ..Default::default()
            };
            let svg = match c3c::render::render_svg(&inst, plan.as_ref(), &opts) {
                Ok(s) => s,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(2);
                }
            };
            let png = output
                .as_ref()
                .is_some_and(|o| o.extension().is_some_and(|e| e.eq_ignore_ascii_case("png")));
            if !png {
                return match write_output(&output, &svg) {
                    Ok(()) => ExitCode::SUCCESS,
                    Err(c) => c,
                };
            }
            let bytes = match c3c::render::svg_to_png(&svg, scale) {
                Ok(b) => b,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(2);
                }
            };
            let path = output.unwrap_or_default();
            match std::fs::write(&path, bytes) {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("error: cannot write `{}`: {e}", path.display());
                    ExitCode::from(2)
                }
            }
        }
    }
}

/// `problems/x.c3` names its domain `(:domain NAME)`: look for `domains/NAME.c3` beside the
/// problem's folder, then in the problem's folder.
#[derive(clap::Args)]
struct RunArgs {
    domain: PathBuf,
    problem: PathBuf,
    #[arg(long, value_enum, default_value = "global")]
    contracts: ContractsArg,
    /// Unknown obstacles from a c3c-unknown/1 JSON file (`c3c gen hallway` writes one).
    #[arg(long, conflicts_with = "unknown_random")]
    unknown: Option<PathBuf>,
    /// N random unknown cylinders (radius 0.1-0.3 m) on the robot's surface.
    #[arg(long, value_name = "N")]
    unknown_random: Option<usize>,
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Planning time limit per (re)plan, seconds.
    #[arg(long, default_value_t = 60.0)]
    timeout: f64,
    /// Stop a (re)plan after drawing this many samples in all.
    #[arg(long)]
    max_samples: Option<u64>,
    /// Largest number of replans.
    #[arg(long, default_value_t = 10)]
    max_replans: usize,
    /// Simulated time limit of the run, seconds.
    #[arg(long, default_value_t = 1200.0)]
    sim_limit: f64,
    /// Rays of the range sensor (3 m range).
    #[arg(long, default_value_t = 360)]
    rays: usize,
    /// Standard deviation of the range noise, metres.
    #[arg(long, default_value_t = 0.01)]
    noise: f64,
    /// Write the c3c-run/1 JSON trace here.
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Draw the run (SVG, or PNG if the name ends in .png).
    #[arg(long)]
    render: Option<PathBuf>,
    /// Print the summary as JSON (the trace's outcome) instead of text.
    #[arg(long)]
    json: bool,
}

fn run_command(a: RunArgs) -> ExitCode {
    use c3c::execution::{executive::RunOptions, session};
    let ok = a.timeout.is_finite()
        && a.timeout > 0.0
        && a.sim_limit.is_finite()
        && a.sim_limit > 0.0
        && (8..=100_000).contains(&a.rays)
        && a.noise.is_finite()
        && a.noise >= 0.0
        && a.noise <= 1.0;
    if !ok {
        eprintln!("error: --timeout and --sim-limit must be positive, --rays between 8 and 100000, --noise between 0 and 1 m");
        return ExitCode::from(2);
    }
    let loaded = driver::load(&a.domain, Some(&a.problem));
    if loaded.has_errors() || loaded.problem.is_none() {
        report(&loaded);
        return ExitCode::from(2);
    }
    let text = |i: usize| {
        loaded
            .sources
            .files
            .get(i)
            .map(|f| (f.name.clone(), f.text.clone()))
    };
    let (Some((dn, dt)), Some((pn, pt))) = (text(0), text(1)) else {
        eprintln!("error: cannot read the files again");
        return ExitCode::from(2);
    };
    let prepared = match session::prepare(c3c::execution::replan::Source {
        domain_name: dn,
        domain_text: dt,
        problem_name: pn,
        problem_text: pt,
    }) {
        Ok(p) => p,
        Err(e) => {
            eprint!("{e}");
            return ExitCode::from(2);
        }
    };
    let from = match (a.unknown, a.unknown_random) {
        (Some(f), _) => match std::fs::read_to_string(&f) {
            Ok(text) => session::UnknownSource::File {
                name: f.display().to_string(),
                text,
            },
            Err(e) => {
                eprintln!("error: cannot read `{}`: {e}", f.display());
                return ExitCode::from(2);
            }
        },
        (None, Some(n)) => session::UnknownSource::Random(n),
        (None, None) => session::UnknownSource::None,
    };
    let unknown = match session::unknown_obstacles(&prepared, &from, a.seed) {
        Ok(u) => u,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let opts = RunOptions {
        mode: a.contracts.into(),
        seed: a.seed,
        plan_timeout: Duration::from_secs_f64(a.timeout),
        plan_max_samples: a.max_samples,
        max_replans: a.max_replans,
        sim_limit: a.sim_limit,
        ..RunOptions::default()
    };
    let sensor = c3c::execution::sensor::RangeSensor {
        rays: a.rays,
        range: 3.0,
        noise_sd: a.noise,
    };
    let s = session::run(&prepared, unknown, sensor, &opts);
    if let Some(path) = &a.output {
        let text = match s.trace.to_json() {
            Ok(t) => t,
            Err(e) => {
                eprintln!("error: the trace cannot be written: {e}");
                return ExitCode::from(3);
            }
        };
        if let Err(c) = write_output(&Some(path.clone()), &format!("{text}\n")) {
            return c;
        }
    }
    if let Some(path) = &a.render {
        let ropts = c3c::render::RenderOptions {
            contracts: Some(a.contracts.into()),
            overlay: Some(c3c::render::overlay::overlay_of(&s.trace)),
            ..Default::default()
        };
        let svg = match c3c::render::render_svg(&prepared.inst, None, &ropts) {
            Ok(svg) => svg,
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(2);
            }
        };
        let png = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("png"));
        let written = if png {
            c3c::render::svg_to_png(&svg, 1.0)
                .and_then(|bytes| std::fs::write(path, bytes).map_err(|e| e.to_string()))
        } else {
            std::fs::write(path, svg).map_err(|e| e.to_string())
        };
        if let Err(e) = written {
            eprintln!("error: cannot write `{}`: {e}", path.display());
            return ExitCode::from(2);
        }
    }
    if a.json {
        // Through a JSON value, so the keys are sorted as they always were.
        match serde_json::to_value(&s.trace.outcome) {
            Ok(t) => println!("{t:#}"),
            Err(e) => {
                eprintln!("error: the outcome cannot be written: {e}");
                return ExitCode::from(3);
            }
        }
    } else {
        print!("{}", session::summary_text(&prepared, &s, &opts));
    }
    let o = &s.run.outcome;
    if o.reached_goal && o.collisions == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}

fn guess_domain(problem: &std::path::Path) -> Option<PathBuf> {
    let text = std::fs::read_to_string(problem).ok()?;
    let at = text.find("(:domain")?;
    let name: String = text[at + 8..]
        .trim_start()
        .chars()
        .take_while(|c| !c.is_whitespace() && *c != ')')
        .collect();
    let dir = problem.parent()?;
    let candidates = [
        dir.join("..").join("domains").join(format!("{name}.c3")),
        dir.join(format!("{name}.c3")),
        PathBuf::from("domains").join(format!("{name}.c3")),
    ];
    candidates.into_iter().find(|c| c.is_file())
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
        _ => ExitCode::from(3),
    }
}
