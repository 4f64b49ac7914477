//! Fidelity of the simulated Minitaur: on every run of the shipped run fixtures and scenarios
//! (both contract modes where the fixtures run them, with known, sensed and random unknown
//! obstacles), recorded every control period, every behaviour keeps the Minitaur's speed and
//! yaw limits between consecutive samples, and the `(v, w)` a sample records is the command
//! that moved the robot to it: integrating it as a unicycle from the previous sample gives the
//! sample's pose.

use c3c::compile::provider::Mode;
use c3c::execution::executive::{self, RunOptions};
use c3c::execution::replan::Source;
use c3c::execution::sensor::RangeSensor;
use c3c::execution::session;
use c3c::execution::sim::{Minitaur, PERIOD};
use c3c::execution::{unicycle_step, unknown, Behaviour, Limits};
use c3c::formats::run::Sample;
use c3c::geometry::{normalize_angle, Pose};

const DOMAIN: &str = "domains/minitaur.c3";

/// Slack on the limits and on the integration (the last period of a motion lands exactly on
/// its target, which rounding puts 1e-12 off the integrated pose).
const TOL: f64 = 1e-6;

fn read(path: &str) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The limits of one behaviour: (largest |v|, largest |w|), m/s and rad/s.
fn limits_of(l: &Limits, b: Behaviour, jump_speed: f64) -> (f64, f64) {
    match b {
        Behaviour::Stand => (0.0, 0.0),
        Behaviour::Walk => (l.walk_v, l.walk_w),
        Behaviour::PushWalk | Behaviour::PushTurn => (l.push_v, l.push_w),
        Behaviour::Mount | Behaviour::Dismount => (l.approach_v, l.walk_w),
        Behaviour::JumpUp | Behaviour::JumpAcross => (jump_speed, l.walk_w),
    }
}

/// Every violation in a trace recorded at every control period (at most `cap` of them), and
/// the largest speed and yaw rate over their limits (ratios) seen between two samples.
fn violations(samples: &[Sample], l: &Limits, jump_speed: f64) -> (Vec<String>, f64, f64) {
    let mut out = vec![];
    let (mut worst_v, mut worst_w) = (0.0f64, 0.0f64);
    for pair in samples.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        let dt = b.t - a.t;
        let (vmax, wmax) = limits_of(l, b.behaviour, jump_speed);
        let pa = Pose::new(a.x, a.y, a.theta);
        let dxy = ((b.x - a.x).powi(2) + (b.y - a.y).powi(2)).sqrt();
        let dth = normalize_angle(b.theta - a.theta).abs();
        if dt <= 1e-9 {
            // A sample of a behaviour change or a transition boundary: no motion in no time.
            if dxy > TOL || dth > TOL {
                out.push(format!(
                    "t = {:.2} ({:?}): moved {dxy:.4} m and turned {dth:.4} rad in no time",
                    b.t, b.behaviour
                ));
            }
            continue;
        }
        if vmax > 0.0 {
            worst_v = worst_v.max(dxy / dt / vmax);
        }
        if wmax > 0.0 {
            worst_w = worst_w.max(dth / dt / wmax);
        }
        if dxy > vmax * dt + TOL {
            out.push(format!(
                "t = {:.2} ({:?}): {:.4} m/s, limit {vmax}",
                b.t,
                b.behaviour,
                dxy / dt
            ));
        }
        if dth > wmax * dt + TOL {
            out.push(format!(
                "t = {:.2} ({:?}): {:.4} rad/s, limit {wmax}",
                b.t,
                b.behaviour,
                dth / dt
            ));
        }
        if b.v.abs() > vmax + TOL || b.w.abs() > wmax + TOL {
            out.push(format!(
                "t = {:.2} ({:?}): recorded ({}, {}) beyond the limits ({vmax}, {wmax})",
                b.t, b.behaviour, b.v, b.w
            ));
        }
        if b.behaviour == Behaviour::PushTurn {
            // A rigid rotation of the pair about its disk centre, not a unicycle motion: its
            // speeds are checked above.
            continue;
        }
        let q = unicycle_step(&pa, b.v, b.w, dt);
        let miss = ((q.x - b.x).powi(2) + (q.y - b.y).powi(2)).sqrt();
        let miss_th = normalize_angle(q.theta - b.theta).abs();
        if miss > TOL || miss_th > TOL {
            out.push(format!(
                "t = {:.2} ({:?}): the recorded ({:.4}, {:.4}) over {dt:.3} s leads {miss:.4} m and {miss_th:.4} rad away from the recorded pose",
                b.t, b.behaviour, b.v, b.w
            ));
        }
        if out.len() > 20 {
            break;
        }
    }
    (out, worst_v, worst_w)
}

enum Unknown {
    None,
    File(&'static str),
    Random(usize),
}

fn check(problem: &str, mode: Mode, unknown_from: Unknown, seed: u64) {
    let src = Source {
        domain_name: DOMAIN.into(),
        domain_text: read(DOMAIN),
        problem_name: problem.into(),
        problem_text: read(problem),
    };
    let p = session::prepare(src).unwrap_or_else(|e| panic!("{problem}: {e}"));
    let world = &p.inst.problem.world;
    let cylinders = match unknown_from {
        Unknown::None => vec![],
        Unknown::File(f) => unknown::parse(&read(f), world).expect("unknown obstacles"),
        Unknown::Random(n) => unknown::random(world, n, seed),
    };
    let opts = RunOptions {
        mode,
        seed,
        plan_max_samples: Some(100_000),
        ..RunOptions::default()
    };
    let mut sim = Minitaur::new(world, cylinders.clone(), RangeSensor::default(), seed);
    sim.record_every = 1;
    let run = executive::execute(&p.src, &p.inst, &p.ast, &mut sim, cylinders.len(), &opts);
    sim.final_record();
    let r = &world.robot;
    let l = sim.limits.clone();
    // A jump flies at most max-jump-distance in the shorter of its two durations.
    let jump_speed = r.max_jump_distance / l.jump_across_s.min(l.jump_up_s);
    let (bad, worst_v, worst_w) = violations(&sim.samples, &l, jump_speed);
    eprintln!(
        "{problem} {}: {} samples, {} steps run, worst speed {:.3} and yaw rate {:.3} of the limits",
        mode.name(),
        sim.samples.len(),
        run.outcome.steps_executed,
        worst_v,
        worst_w
    );
    assert!(sim.samples.len() > 10, "{problem}: too few samples");
    assert!(
        sim.samples
            .windows(2)
            .all(|w| w[1].t - w[0].t <= PERIOD + 1e-9
                || matches!(w[1].behaviour, Behaviour::JumpUp | Behaviour::JumpAcross)),
        "{problem}: a gap longer than one period outside a flight"
    );
    assert!(
        bad.is_empty(),
        "{problem} ({}): the simulated Minitaur broke its limits:\n{}",
        mode.name(),
        bad.join("\n")
    );
}

#[test]
fn toy_keeps_the_limits_in_both_modes() {
    check("problems/toy.c3", Mode::Global, Unknown::None, 0);
    check("problems/toy.c3", Mode::Local, Unknown::None, 1);
}

#[test]
fn corridor_and_doorways_keep_the_limits() {
    check("problems/corridor.c3", Mode::Global, Unknown::None, 0);
    check("problems/doorways-3-3.c3", Mode::Global, Unknown::None, 0);
    check(
        "problems/doorways-3-3.c3",
        Mode::Global,
        Unknown::Random(4),
        2,
    );
}

#[test]
fn run_fixtures_keep_the_limits() {
    for case in ["crate-pen", "dock", "step-up"] {
        check(
            &format!("tests/fixtures/{case}/problem.c3"),
            Mode::Global,
            Unknown::None,
            0,
        );
    }
}

#[test]
fn unknown_environment_keeps_the_limits_while_replanning() {
    let p = "problems/unknown-environment.c3";
    check(
        p,
        Mode::Global,
        Unknown::File("problems/unknown/hallway-sparse.json"),
        0,
    );
    check(
        p,
        Mode::Local,
        Unknown::File("problems/unknown/hallway-blocked.json"),
        0,
    );
}
