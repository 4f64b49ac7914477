//! The documented range of every numeric argument (see `docs/cli.md`, "Argument ranges"), as
//! clap value parsers: a value outside its range is a usage error (exit 2) that names the
//! argument, the value and the range, before any file is read.

/// Largest time limit, seconds (about 11.6 days): far above any run, and well inside what a
/// `Duration` holds.
pub const MAX_TIMEOUT_S: f64 = 1e6;
/// Largest simulated time of a run, seconds.
pub const MAX_SIM_LIMIT_S: f64 = 1e6;
/// Most random unknown cylinders (`c3c run --unknown-random`, `c3c bench execute --cylinders`):
/// each is placed by rejection sampling against the world and the others.
pub const MAX_UNKNOWN_RANDOM: usize = 100;
/// Most samples per sampler key in the first round (`--initial-samples`).
pub const MAX_INITIAL_SAMPLES: usize = 1024;
/// Largest heuristic weight.
pub const MAX_WEIGHT: f64 = 1e6;
/// Most seeds of a benchmark (`--seeds`): each is at least one planning run.
pub const MAX_SEEDS: u64 = 100_000;
/// Most replans of `c3c run`.
pub const MAX_REPLANS: usize = 1_000;
/// Most local-mode retries and world draws of `c3c bench known`.
pub const MAX_RETRIES: usize = 100;
/// Most control steps of `c3c bench reactive`.
pub const MAX_REACTIVE_STEPS: usize = 10_000_000;
/// Most familiar obstacles and unknown cylinders of `c3c bench reactive`.
pub const MAX_REACTIVE_BODIES: usize = 200;
/// Smallest and largest grid spacing of `c3c bench conditioning`, metres.
pub const CONDITIONING_STEP: (f64, f64) = (0.01, 1.0);

/// Most parallel jobs: four per core (the machine's available parallelism), at least 8.
pub fn max_jobs() -> usize {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    (4 * cores).max(8)
}

/// A finite number in `range`, or the error that states the range (`what`).
fn real_in(s: &str, ok: impl Fn(f64) -> bool, what: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && ok(v) => Ok(v),
        _ => Err(format!("must be {what}, not `{s}`")),
    }
}

fn count<T: std::str::FromStr + PartialOrd + std::fmt::Display + Copy>(
    s: &str,
    lo: T,
    hi: T,
) -> Result<T, String> {
    match s.trim().parse::<T>() {
        Ok(v) if v >= lo && v <= hi => Ok(v),
        _ => Err(format!(
            "must be a whole number from {lo} to {hi}, not `{s}`"
        )),
    }
}

/// A time limit: seconds in `(0, MAX_TIMEOUT_S]`.
pub fn timeout(s: &str) -> Result<f64, String> {
    real_in(
        s,
        |v| v > 0.0 && v <= MAX_TIMEOUT_S,
        &format!("a number of seconds above 0 and at most {MAX_TIMEOUT_S:e}"),
    )
}

/// A simulated time limit: seconds in `(0, MAX_SIM_LIMIT_S]`.
pub fn sim_limit(s: &str) -> Result<f64, String> {
    real_in(
        s,
        |v| v > 0.0 && v <= MAX_SIM_LIMIT_S,
        &format!("a number of seconds above 0 and at most {MAX_SIM_LIMIT_S:e}"),
    )
}

/// A heuristic weight in `[0, MAX_WEIGHT]`.
pub fn weight(s: &str) -> Result<f64, String> {
    real_in(
        s,
        |v| (0.0..=MAX_WEIGHT).contains(&v),
        &format!("a number from 0 to {MAX_WEIGHT:e}"),
    )
}

/// Range noise in `[0, 1]` metres.
pub fn noise(s: &str) -> Result<f64, String> {
    real_in(s, |v| (0.0..=1.0).contains(&v), "from 0 to 1 (metres)")
}

/// A grid spacing of `c3c bench conditioning`, metres.
pub fn conditioning_step(s: &str) -> Result<f64, String> {
    let (lo, hi) = CONDITIONING_STEP;
    real_in(
        s,
        |v| (lo..=hi).contains(&v),
        &format!("from {lo} to {hi} (metres)"),
    )
}

/// Parallel jobs: `1..=max_jobs()`.
pub fn jobs(s: &str) -> Result<usize, String> {
    count(s, 1, max_jobs())
}

/// Random unknown cylinders: `0..=MAX_UNKNOWN_RANDOM`.
pub fn unknown_random(s: &str) -> Result<usize, String> {
    count(s, 0, MAX_UNKNOWN_RANDOM)
}

/// Samples per sampler key in the first round: `1..=MAX_INITIAL_SAMPLES`.
pub fn initial_samples(s: &str) -> Result<usize, String> {
    count(s, 1, MAX_INITIAL_SAMPLES)
}

/// Benchmark seeds: `1..=MAX_SEEDS`.
pub fn seeds(s: &str) -> Result<u64, String> {
    count(s, 1, MAX_SEEDS)
}

/// Replans of `c3c run`: `0..=MAX_REPLANS`.
pub fn replans(s: &str) -> Result<usize, String> {
    count(s, 0, MAX_REPLANS)
}

/// Local-mode retries of `c3c bench known`: `0..=MAX_RETRIES`.
pub fn retries(s: &str) -> Result<usize, String> {
    count(s, 0, MAX_RETRIES)
}

/// World draws of `c3c bench known`: `1..=MAX_RETRIES`.
pub fn tries(s: &str) -> Result<u32, String> {
    count(s, 1, MAX_RETRIES as u32)
}

/// Rays of the range sensor: `8..=100000`.
pub fn rays(s: &str) -> Result<usize, String> {
    count(s, 8, 100_000)
}

/// Control steps of `c3c bench reactive`: `1..=MAX_REACTIVE_STEPS`.
pub fn reactive_steps(s: &str) -> Result<usize, String> {
    count(s, 1, MAX_REACTIVE_STEPS)
}

/// Bodies of `c3c bench reactive`: `0..=MAX_REACTIVE_BODIES`.
pub fn reactive_bodies(s: &str) -> Result<usize, String> {
    count(s, 0, MAX_REACTIVE_BODIES)
}

/// Obstacles of `c3c gen known`: `0..=scenarios::MAX_KNOWN_OBSTACLES`.
pub fn known_obstacles(s: &str) -> Result<usize, String> {
    count(s, 0, c3c::scenarios::MAX_KNOWN_OBSTACLES)
}

/// Per-run memory limit of the sweeps, MB: `(0, 1e9]`.
pub fn memory_limit(s: &str) -> Result<f64, String> {
    real_in(
        s,
        |v| v > 0.0 && v <= 1e9,
        "a number of MB above 0 and at most 1e9",
    )
}

/// Shards of `--emit-slurm`: `1..=10000`.
pub fn shards(s: &str) -> Result<usize, String> {
    count(s, 1, 10_000)
}

/// Rooms per side of `c3c gen namo`: `scenarios::NAMO_ROOMS`.
pub fn namo_rooms(s: &str) -> Result<usize, String> {
    let (lo, hi) = c3c::scenarios::NAMO_ROOMS;
    count(s, lo, hi)
}

/// Movable boxes of `c3c gen namo`: `0..=scenarios::MAX_NAMO_MOVABLES`.
pub fn namo_movables(s: &str) -> Result<usize, String> {
    count(s, 0, c3c::scenarios::MAX_NAMO_MOVABLES)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_accept_their_bounds_and_reject_beyond() {
        assert_eq!(timeout("60"), Ok(60.0));
        assert_eq!(timeout("1e6"), Ok(1e6));
        for bad in ["0", "-1", "1e20", "nan", "inf", "x"] {
            assert!(timeout(bad).is_err(), "{bad}");
        }
        assert_eq!(unknown_random("100"), Ok(100));
        assert!(unknown_random("18446744073709551615").is_err());
        assert!(unknown_random("101").is_err());
        assert!(jobs("0").is_err());
        assert!(jobs("100000").is_err());
        assert_eq!(jobs("2"), Ok(2));
        assert!(initial_samples("100000000").is_err());
        assert!(initial_samples("0").is_err());
        assert_eq!(initial_samples("16"), Ok(16));
        assert!(weight("-0.5").is_err());
        assert!(noise("2").is_err());
        assert!(conditioning_step("1e-9").is_err());
    }
}
