//! `c3c gen`: a scenario of the paper's experiments as a `.c3` problem file (or, for the
//! hallway, `c3c-unknown/1` obstacles).

use super::{internal_error, ranges, usage_error, write_output};
use c3c::scenarios::{self, GenError};
use std::path::PathBuf;
use std::process::ExitCode;

/// The cases of the paper's Fig. 6.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum HallwayCase {
    /// No unknown obstacles.
    None,
    /// 2-5 cylinders scattered in the hallway, which stays passable.
    Sparse,
    /// A row of cylinders across the hallway (gaps narrower than the robot), plus 0-2 more.
    Blocked,
}

impl From<HallwayCase> for c3c::bench_exec::hallway::HallwayCase {
    fn from(c: HallwayCase) -> Self {
        use c3c::bench_exec::hallway::HallwayCase as Core;
        match c {
            HallwayCase::None => Core::None,
            HallwayCase::Sparse => Core::Sparse,
            HallwayCase::Blocked => Core::Blocked,
        }
    }
}

#[derive(clap::Subcommand)]
pub enum Scenario {
    /// Move a block to the lower right corner among N random known obstacles (redrawn until the global planner solves it).
    Known {
        #[arg(long, default_value_t = 10, value_parser = ranges::known_obstacles)]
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
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// Unknown obstacles (c3c-unknown/1 JSON) in the unknown-environment scenario's hallway, for the cases of the paper's Fig. 6.
    Hallway {
        #[arg(long, value_enum, default_value = "sparse")]
        case: HallwayCase,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
}

pub fn run(scenario: Scenario) -> ExitCode {
    let (text, output) = match scenario {
        Scenario::Known {
            obstacles,
            seed,
            output,
        } => match scenarios::known_feasible(obstacles, seed, 20) {
            Ok((text, _)) => (text, output),
            Err(e @ (GenError::TooManyObstacles { .. } | GenError::TooCrowded { .. })) => {
                eprintln!("error: {e}");
                return usage_error();
            }
            Err(e @ GenError::NoFeasibleWorld { .. }) => {
                eprintln!("error: {e}");
                return ExitCode::from(1);
            }
            Err(e @ GenError::Internal(_)) => {
                eprintln!("error: internal error: {e}");
                return internal_error();
            }
        },
        Scenario::Doorways {
            doorways,
            objects,
            seed,
            output,
        } => match scenarios::doorways(doorways, objects, seed) {
            Ok(text) => (text, output),
            Err(e) => {
                eprintln!("error: {e}");
                return usage_error();
            }
        },
        Scenario::Unknown { output } => (scenarios::unknown_environment(), output),
        Scenario::Hallway { case, seed, output } => {
            let cyl = c3c::bench_exec::hallway::hallway_for_scenario(case.into(), seed);
            match c3c::execution::unknown::to_file(&cyl).to_json() {
                Ok(text) => (text + "\n", output),
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(3);
                }
            }
        }
    };
    match write_output(output.as_deref(), &text) {
        Ok(()) => ExitCode::SUCCESS,
        Err(c) => c,
    }
}
