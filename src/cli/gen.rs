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
    /// Move a block to the lower right corner among N random known obstacles, placed clear of a seeded corridor (solvable by construction).
    Known {
        #[arg(long, default_value_t = 10, value_parser = ranges::known_obstacles)]
        obstacles: usize,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Plan the world once with the global contracts (20 s limit): exit 1 if not solved.
        #[arg(long)]
        verify: bool,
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
    /// Navigation among movable obstacles: N x N rooms joined by doors (a seeded maze with loops), boxes in front of the doors and along the walls.
    Namo {
        /// Rooms per side [default: the fewest, from 2, with room for 6 boxes per room]
        #[arg(long, value_parser = ranges::namo_rooms)]
        rooms: Option<usize>,
        /// Movable boxes: first one per door on the way to the goal room, then the other doors, then along the walls.
        #[arg(long, default_value_t = 10, value_parser = ranges::namo_movables)]
        movables: usize,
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
            verify,
            output,
        } => {
            let text = if verify {
                scenarios::known_verified(obstacles, seed, std::time::Duration::from_secs(20))
            } else {
                scenarios::known_world(obstacles, seed)
            };
            match text {
                Ok(text) => (text, output),
                Err(e) => return gen_error(&e),
            }
        }
        Scenario::Namo {
            rooms,
            movables,
            seed,
            output,
        } => match scenarios::namo(rooms, movables, seed) {
            Ok(text) => (text, output),
            Err(e) => return gen_error(&e),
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

/// The exit code of a generator's error, after printing it.
fn gen_error(e: &GenError) -> ExitCode {
    match e {
        GenError::TooManyObstacles { .. } | GenError::TooCrowded { .. } | GenError::Usage(_) => {
            eprintln!("error: {e}");
            usage_error()
        }
        GenError::NotSolved { .. } => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
        GenError::Internal(_) => {
            eprintln!("error: internal error: {e}");
            internal_error()
        }
    }
}
