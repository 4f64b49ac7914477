//! `c3c run`: plan, then execute the plan on the simulated Minitaur and report the outcome.

use super::{
    json_text, load_files, ranges, report, usage_error, write_output, Contracts, ExecutorArg,
};
use c3c::execution::{executive::RunOptions, session};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

pub const RUN_EXIT_HELP: &str = "\
Exit codes:
  0  the goal was reached without collision
  1  the goal was not reached (no plan, replanning budget spent, a behaviour failed), or a collision happened
  2  usage or input error: bad arguments, unreadable or invalid files
  3  internal error: a bug in c3c";

#[derive(clap::Args)]
pub struct Args {
    domain: PathBuf,
    problem: PathBuf,
    #[arg(long, value_enum, default_value = "global")]
    contracts: Contracts,
    /// What drives Walk and Push-Walk under global contracts (see docs/execution.md).
    #[arg(long, value_enum, default_value = "reactive")]
    executor: ExecutorArg,
    /// Unknown obstacles from a c3c-unknown/1 JSON file (`c3c gen hallway` writes one).
    #[arg(long, conflicts_with = "unknown_random")]
    unknown: Option<PathBuf>,
    /// N random unknown cylinders (radius 0.1-0.3 m) on the robot's surface.
    #[arg(long, value_name = "N", value_parser = ranges::unknown_random)]
    unknown_random: Option<usize>,
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Planning time limit per (re)plan, seconds.
    #[arg(long, default_value_t = 60.0, value_parser = ranges::timeout)]
    timeout: f64,
    /// Planning time limit of each replan, seconds (at most --timeout). A replan that finds no
    /// plan within it ends the run as `replan-unsolved`; one proved infeasible ends at once as
    /// `replan-infeasible`.
    #[arg(long, default_value_t = 10.0)]
    replan_timeout: f64,
    /// Stop a (re)plan after drawing this many samples in all.
    #[arg(long)]
    max_samples: Option<u64>,
    /// Largest number of replans.
    #[arg(long, default_value_t = 10, value_parser = ranges::replans)]
    max_replans: usize,
    /// Simulated time limit of the run, seconds.
    #[arg(long, default_value_t = 1200.0, value_parser = ranges::sim_limit)]
    sim_limit: f64,
    /// Rays of the range sensor (3 m range).
    #[arg(long, default_value_t = 360, value_parser = ranges::rays)]
    rays: usize,
    /// Standard deviation of the range noise, metres.
    #[arg(long, default_value_t = 0.01, value_parser = ranges::noise)]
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

pub fn run(a: Args) -> ExitCode {
    // The first plan's budget counts from the start of the command (reading and compiling).
    let clock = std::time::Instant::now();
    let ok = a.timeout.is_finite()
        && a.timeout > 0.0
        && a.replan_timeout.is_finite()
        && a.replan_timeout > 0.0
        && a.sim_limit.is_finite()
        && a.sim_limit > 0.0
        && (8..=100_000).contains(&a.rays)
        && a.noise.is_finite()
        && a.noise >= 0.0
        && a.noise <= 1.0;
    if !ok {
        eprintln!("error: --timeout, --replan-timeout and --sim-limit must be positive, --rays between 8 and 100000, --noise between 0 and 1 m");
        return usage_error();
    }
    let loaded = load_files(&a.domain, Some(&a.problem));
    if loaded.has_errors() || loaded.problem.is_none() {
        report(&loaded);
        return usage_error();
    }
    let text = |i: usize| {
        loaded
            .sources
            .file(i)
            .map(|f| (f.name.clone(), f.text.clone()))
    };
    let (Some((dn, dt)), Some((pn, pt))) = (text(0), text(1)) else {
        eprintln!("error: cannot read the files again");
        return usage_error();
    };
    let deadline = c3c::compile::Deadline::after(clock, Duration::from_secs_f64(a.timeout));
    let source = c3c::execution::replan::Source {
        domain_name: dn,
        domain_text: dt,
        problem_name: pn,
        problem_text: pt,
    };
    let prepared = match session::prepare_within(source, deadline) {
        Ok(p) => p,
        Err(e) => {
            eprint!("{e}");
            return usage_error();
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
                return usage_error();
            }
        },
        (None, Some(n)) => session::UnknownSource::Random(n),
        (None, None) => session::UnknownSource::None,
    };
    let unknown = match session::unknown_obstacles(&prepared, &from, a.seed) {
        Ok(u) => u,
        Err(e) => {
            eprintln!("error: {e}");
            return usage_error();
        }
    };
    let opts = RunOptions {
        mode: a.contracts.into(),
        executor: a.executor.into(),
        seed: a.seed,
        plan_timeout: Duration::from_secs_f64(a.timeout),
        plan_clock: Some(clock),
        replan_timeout: Duration::from_secs_f64(a.replan_timeout),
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
        if let Err(c) = write_output(Some(path), &format!("{text}\n")) {
            return c;
        }
    }
    if let Some(path) = &a.render {
        let ropts = c3c::render::RenderOptions {
            contracts: Some(opts.mode),
            overlay: Some(c3c::render::overlay::overlay_of(&s.trace)),
            ..Default::default()
        };
        let svg = match c3c::render::render_svg(&prepared.inst, None, &ropts) {
            Ok(svg) => svg,
            Err(e) => {
                eprintln!("error: {e}");
                return usage_error();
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
            return usage_error();
        }
    }
    if a.json {
        // Through a JSON value, so the keys are sorted as they always were.
        let outcome = match serde_json::to_value(&s.trace.outcome) {
            Ok(v) => v,
            Err(e) => {
                eprintln!("error: the outcome cannot be written: {e}");
                return ExitCode::from(3);
            }
        };
        match json_text(&outcome) {
            Ok(t) => print!("{t}"),
            Err(code) => return code,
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
