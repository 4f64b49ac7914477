//! End to end: `c3c run` plans and executes on the simulated Minitaur. Every run's trace is
//! checked against the world printed by `c3c world` (independently of the simulator's own
//! accounting): every recorded pose of the robot stands on its support and clear of the bodies
//! there, and the outcome's figures are consistent with the samples.

mod support;

use serde_json::Value;
use std::path::PathBuf;
use support::run::c3c_output;

const DOMAIN: &str = "domains/minitaur.c3";
/// The sample budget of every (re)plan of [`run`]: deterministic, unlike a time limit (the
/// default 60 s limit stays only as a guard against a hang).
const MAX_SAMPLES: &str = "100000";

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("c3c-exec-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name)
}

struct Ran {
    code: i32,
    stdout: String,
    stderr: String,
    trace: Value,
}

fn run(problem: &str, extra: &[&str], tag: &str) -> Ran {
    let out = tmp(&format!("{tag}.json"));
    let out_s = out.to_string_lossy().to_string();
    let mut args = vec![
        "run",
        DOMAIN,
        problem,
        "-o",
        &out_s,
        "--max-samples",
        MAX_SAMPLES,
    ];
    args.extend_from_slice(extra);
    let o = c3c_output(&args);
    let text = std::fs::read_to_string(&out).ok();
    if let Some(t) = &text {
        // Every trace reads back through the format's own types.
        if let Err(e) = c3c::formats::run::RunTrace::from_json(t) {
            panic!("the trace of {problem} is not a c3c-run/1 document: {e}");
        }
    }
    let trace = text
        .and_then(|t| serde_json::from_str(&t).ok())
        .unwrap_or(Value::Null);
    Ran {
        code: o.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&o.stdout).into(),
        stderr: String::from_utf8_lossy(&o.stderr).into(),
        trace,
    }
}

fn world_of(problem: &str) -> c3c_replay::World {
    let o = c3c_output(&["world", problem, "--domain", DOMAIN]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_slice(&o.stdout).expect("world JSON");
    c3c_replay::World::from_json(&v).expect("a world")
}

fn outcome(r: &Ran) -> &Value {
    &r.trace["outcome"]
}

/// Checks every sample of a trace against the world (static bodies only: movable ones move),
/// the sensed unknown obstacles and the support edges, independently of the simulator.
fn check_samples(problem: &str, r: &Ran) {
    let world = world_of(problem);
    let radius = world.robot.radius;
    let samples = r.trace["samples"].as_array().expect("samples");
    assert!(samples.len() > 2, "{}", r.stdout);
    let unknown: Vec<([f64; 2], f64)> = r.trace["run"]["unknown"]
        .as_array()
        .map(|a| {
            a.iter()
                .map(|o| {
                    (
                        [
                            o["x"].as_f64().unwrap_or(0.0),
                            o["y"].as_f64().unwrap_or(0.0),
                        ],
                        o["radius"].as_f64().unwrap_or(0.0),
                    )
                })
                .collect()
        })
        .unwrap_or_default();
    let mut last_t = -1.0;
    for s in samples {
        let t = s["t"].as_f64().expect("t");
        assert!(t >= last_t, "samples go back in time");
        last_t = t;
        let p = [s["x"].as_f64().expect("x"), s["y"].as_f64().expect("y")];
        let on = s["support"].as_str().expect("support");
        let Some(support) = world.body(on) else {
            panic!("unknown support {on}")
        };
        if world.is_movable(on) {
            continue; // a movable support may have moved: its footprint here is the initial one
        }
        let shape = |b: &c3c_replay::Body| {
            c3c_replay::Shape::new(b.polygon.iter().map(|q| b.pose.apply(*q)).collect())
        };
        let excess = c3c_replay::disk_excess_outside(p, radius, &shape(support));
        assert!(
            excess <= 1e-5,
            "t = {t}: the robot at {p:?} is off `{on}` by {excess}"
        );
        for b in world.bodies.iter().filter(|b| b.on.as_deref() == Some(on)) {
            if world.is_movable(&b.name) {
                continue;
            }
            let gap = c3c_replay::disk_gap(p, radius, &shape(b));
            assert!(
                gap >= -1e-5,
                "t = {t}: the robot at {p:?} is in `{}` ({gap})",
                b.name
            );
        }
        for (c, rc) in &unknown {
            let d = ((p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2)).sqrt();
            assert!(
                d >= rc + radius - 1e-5,
                "t = {t}: the robot at {p:?} is in an unknown obstacle"
            );
        }
    }
    let o = outcome(r);
    assert_eq!(o["collisions"], 0, "{}", r.stdout);
    assert!(o["min_clearance"].as_f64().expect("min_clearance") >= -1e-6);
    assert!(o["sim_time_s"].as_f64().expect("sim time") >= last_t - 1e-9);
    assert!(o["distance"].as_f64().expect("distance") > 0.0);
}

#[test]
fn toy_runs_to_the_goal_in_both_modes() {
    for mode in ["global", "local"] {
        let r = run(
            "problems/toy.c3",
            &["--contracts", mode],
            &format!("toy-{mode}"),
        );
        assert_eq!(r.code, 0, "{mode}: {}\n{}", r.stdout, r.stderr);
        let o = outcome(&r);
        assert_eq!(o["reached_goal"], true);
        assert_eq!(o["replans"], 0);
        assert!(r.stdout.contains("goal reached"), "{}", r.stdout);
        // Mount, Push-Walk, Dismount and the two jumps up (onto the cart, then onto the goal).
        let behaviours: Vec<&str> = r.trace["samples"]
            .as_array()
            .expect("samples")
            .iter()
            .filter_map(|s| s["behaviour"].as_str())
            .collect();
        for b in ["walk", "mount", "push-walk", "dismount", "jump-up"] {
            assert!(behaviours.contains(&b), "{mode}: no {b} in {behaviours:?}");
        }
        check_samples("problems/toy.c3", &r);
    }
}

// With the reactive executor (the default): the drives that stall as one (narrow passages
// between a movable and a wall) are driven again leg by leg, still by the reactive layer.
#[test]
fn doorways_runs_with_random_unknown_obstacles() {
    let r = run(
        "problems/doorways-3-3.c3",
        &["--unknown-random", "4", "--seed", "1"],
        "doorways",
    );
    assert_eq!(r.code, 0, "{}\n{}", r.stdout, r.stderr);
    assert_eq!(outcome(&r)["reached_goal"], true);
    assert_eq!(outcome(&r)["route_fallbacks"], 0);
    assert_eq!(outcome(&r)["unknown_obstacles"], 4);
    check_samples("problems/doorways-3-3.c3", &r);
}

#[test]
fn unknown_environment_without_obstacles_takes_the_hallway() {
    for mode in ["global", "local"] {
        let r = run(
            "problems/unknown-environment.c3",
            &["--contracts", mode],
            &format!("unk-none-{mode}"),
        );
        assert_eq!(r.code, 0, "{mode}: {}\n{}", r.stdout, r.stderr);
        assert_eq!(outcome(&r)["replans"], 0);
        assert!(
            !r.stdout.contains("mount"),
            "{mode}: the crate was moved: {}",
            r.stdout
        );
        check_samples("problems/unknown-environment.c3", &r);
    }
}

#[test]
fn global_drives_around_sparse_unknown_obstacles_without_replanning() {
    let r = run(
        "problems/unknown-environment.c3",
        &["--unknown", "problems/unknown/hallway-sparse.json"],
        "unk-sparse-global",
    );
    assert_eq!(r.code, 0, "{}\n{}", r.stdout, r.stderr);
    let o = outcome(&r);
    assert_eq!(o["replans"], 0, "{}", r.stdout);
    assert!(
        o["sensed_obstacles"].as_u64().expect("sensed") >= 1,
        "{}",
        r.stdout
    );
    assert!(r.stdout.contains("sensed"), "{}", r.stdout);
    check_samples("problems/unknown-environment.c3", &r);
}

#[test]
fn local_replans_when_a_waypoint_meets_a_sensed_obstacle() {
    let r = run(
        "problems/unknown-environment.c3",
        &[
            "--unknown",
            "problems/unknown/hallway-sparse.json",
            "--contracts",
            "local",
        ],
        "unk-sparse-local",
    );
    assert_eq!(r.code, 0, "{}\n{}", r.stdout, r.stderr);
    let o = outcome(&r);
    assert!(o["replans"].as_u64().expect("replans") >= 1, "{}", r.stdout);
    assert!(
        r.stdout
            .contains("a waypoint of the plan meets a sensed obstacle"),
        "{}",
        r.stdout
    );
    check_samples("problems/unknown-environment.c3", &r);
}

// Global contracts with the reactive executor: the walk into the room after the push stalled
// with the support's workspace (the Γ-shaped obstacle, docs/reactive.md "Known limitations");
// the drive's own workspace, chosen by conditioning, takes it through the doorway.
#[test]
fn a_blocked_hallway_forces_a_replan_in_both_modes() {
    for mode in ["global", "local"] {
        let r = run(
            "problems/unknown-environment.c3",
            &[
                "--unknown",
                "problems/unknown/hallway-blocked.json",
                "--contracts",
                mode,
            ],
            &format!("unk-blocked-{mode}"),
        );
        assert_eq!(outcome(&r)["route_fallbacks"], 0, "{mode}: {}", r.stdout);
        assert_eq!(r.code, 0, "{mode}: {}\n{}", r.stdout, r.stderr);
        let o = outcome(&r);
        assert!(
            o["replans"].as_u64().expect("replans") >= 1,
            "{mode}: {}",
            r.stdout
        );
        // The only way left is the costlier one: push the crate out of the gap.
        assert!(r.stdout.contains("mount `crate`"), "{mode}: {}", r.stdout);
        let plans = r.trace["plans"].as_array().expect("plans");
        assert!(plans.len() >= 2);
        // Every replan carries its cause; the sensed row broke a contract.
        assert_eq!(plans[0]["cause"], Value::Null);
        assert!(
            o["replan_causes"]["contract_broken"].as_u64() >= Some(1),
            "{mode}: {}",
            r.stdout
        );
        let total: u64 = [
            "contract_broken",
            "effect_not_reached",
            "behaviour_refused",
            "stall",
        ]
        .iter()
        .map(|k| o["replan_causes"][k].as_u64().unwrap_or(0))
        .sum();
        assert_eq!(Some(total), o["replans"].as_u64());
        for p in &plans[1..] {
            assert!(
                [
                    "contract-broken",
                    "effect-not-reached",
                    "behaviour-refused",
                    "stall"
                ]
                .contains(&p["cause"].as_str().unwrap_or("")),
                "{mode}: {}",
                p["cause"]
            );
        }
        assert!(plans[1]["problem"]
            .as_str()
            .expect("replan problem")
            .contains("(static sensed-1"));
        check_samples("problems/unknown-environment.c3", &r);
    }
}

#[test]
fn runs_are_deterministic() {
    // Seed 3 senses obstacles that break the running contract twice: two replans, both
    // `contract-broken`, and the goal is reached with the reactive executor.
    let args = ["--unknown-random", "3", "--seed", "3"];
    let a = run("problems/toy.c3", &args, "det-a");
    let b = run("problems/toy.c3", &args, "det-b");
    assert_eq!(a.code, 0, "{}", a.stdout);
    assert!(outcome(&a)["replans"].as_u64() >= Some(1), "{}", a.stdout);
    assert_eq!(a.trace["samples"], b.trace["samples"]);
    assert_eq!(a.trace["events"], b.trace["events"]);
    let (mut oa, mut ob) = (outcome(&a).clone(), outcome(&b).clone());
    for o in [&mut oa, &mut ob] {
        for k in [
            "planning_time_s",
            "control_step_mean_us",
            "control_step_max_us",
        ] {
            o[k] = Value::Null;
        }
    }
    assert_eq!(oa, ob);
}

#[test]
fn run_renders_svg_and_png() {
    let svg = tmp("run.svg");
    let png = tmp("run.png");
    for f in [&svg, &png] {
        let o = c3c_output(&[
            "run",
            DOMAIN,
            "problems/unknown-environment.c3",
            "--unknown",
            "problems/unknown/hallway-sparse.json",
            "--render",
            &f.to_string_lossy(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let text = std::fs::read_to_string(&svg).expect("svg");
    assert!(text.starts_with("<svg"), "{}", &text[..100.min(text.len())]);
    assert!(text.contains("class=\"run\""));
    assert!(text.contains("goal reached"));
    let bytes = std::fs::read(&png).expect("png");
    assert_eq!(&bytes[1..4], b"PNG");
}

#[test]
fn json_summary_has_the_outcome_fields() {
    let o = c3c_output(&["run", DOMAIN, "problems/toy.c3", "--json"]);
    assert!(o.status.success());
    let v: Value = serde_json::from_slice(&o.stdout).expect("json");
    for k in [
        "reached_goal",
        "collisions",
        "replans",
        "min_clearance",
        "sim_time_s",
        "distance",
    ] {
        assert!(!v[k].is_null(), "no {k} in {v}");
    }
}

#[test]
fn bad_unknown_files_are_input_errors() {
    let cases: &[(&str, &str)] = &[
        ("not json", "not a c3c-unknown/1 file"),
        (
            r#"{"format": "c3c-unknown/9", "obstacles": []}"#,
            "the format is `c3c-unknown/9`",
        ),
        (
            r#"{"format": "c3c-unknown/1", "obstacles": [{"x": 1, "y": 1, "radius": -1}]}"#,
            "obstacle 1 (at index 0): the radius must be positive",
        ),
        (
            r#"{"format": "c3c-unknown/1", "obstacles": [{"x": 1, "y": 1, "radius": 0.2, "on": "moon"}]}"#,
            "no body is named `moon`",
        ),
        (
            r#"{"format": "c3c-unknown/1", "obstacles": [{"x": 100, "y": 1, "radius": 0.2}]}"#,
            "is not on `ground`",
        ),
        (
            r#"{"format": "c3c-unknown/1", "obstacles": [{"x": 1, "y": 1, "radius": 0.2, "colour": 3}]}"#,
            "unknown field `colour`",
        ),
        (
            r#"{"format": "c3c-unknown/1", "obstacles": [[1, 1, 0.2]]}"#,
            "invalid type: sequence, expected a map at line 1 column 42",
        ),
        // The toy's cart spans (2.4..3.6, 0.9..2.1); the robot stands at (1, 3), radius 0.25.
        (
            r#"{"format": "c3c-unknown/1", "obstacles": [{"x": 3.7, "y": 1.5, "radius": 0.2}]}"#,
            "obstacle 1 (at index 0): the cylinder at (3.7, 1.5) of radius 0.2 overlaps `cart` (movable) at the start",
        ),
        (
            r#"{"format": "c3c-unknown/1", "obstacles": [{"x": 8, "y": 1, "radius": 0.2}, {"x": 4.5, "y": 3.8, "radius": 0.1}]}"#,
            "obstacle 2 (at index 1): the cylinder at (4.5, 3.8) of radius 0.1 overlaps `obstacle` (static)",
        ),
        (
            r#"{"format": "c3c-unknown/1", "obstacles": [{"x": 1.3, "y": 3, "radius": 0.1}]}"#,
            "overlaps the robot `minitaur` at the start",
        ),
    ];
    for (i, (text, want)) in cases.iter().enumerate() {
        let f = tmp(&format!("bad-unknown-{i}.json"));
        std::fs::write(&f, text).expect("write");
        let o = c3c_output(&[
            "run",
            DOMAIN,
            "problems/toy.c3",
            "--unknown",
            &f.to_string_lossy(),
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{text}: {err}");
        assert!(err.contains(want), "{text}: expected `{want}` in: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    let o = c3c_output(&[
        "run",
        DOMAIN,
        "problems/toy.c3",
        "--unknown",
        "/nonexistent/x.json",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let o = c3c_output(&["run", DOMAIN, "problems/toy.c3", "--rays", "2"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn an_unreachable_goal_is_exit_code_1() {
    let r = run("tests/problems/gap.c3", &[], "gap");
    assert_eq!(r.code, 1, "{}\n{}", r.stdout, r.stderr);
    assert_eq!(outcome(&r)["reached_goal"], false);
    assert!(r.stdout.contains("found no plan"), "{}", r.stdout);
}

/// A small unknown cylinder on the toy's push route (issue 11): the safety filter stops the
/// pushing pair, and the turn it substitutes is checked too (it swings the held cart), so the
/// cart is never turned into the cylinder or the static obstacle. Each position once stopped
/// the pair and turned it through them (up to 3 collisions, clearance -0.6 m).
#[test]
fn the_safety_filter_checks_the_turn_of_a_pushing_pair() {
    for (i, (x, y)) in [(3.8, 2.2), (4.6, 2.6), (5.0, 2.8)].iter().enumerate() {
        let f = tmp(&format!("on-the-push-route-{i}.json"));
        let text = format!(
            r#"{{"format": "c3c-unknown/1", "obstacles": [{{"x": {x}, "y": {y}, "radius": 0.15}}]}}"#
        );
        std::fs::write(&f, text).expect("write");
        let r = run(
            "problems/toy.c3",
            &["--unknown", &f.to_string_lossy()],
            &format!("push-route-{i}"),
        );
        let o = outcome(&r);
        assert_eq!(o["collisions"], 0, "({x}, {y}): {}", r.stdout);
        // The simulator's clearance includes the held cart.
        assert!(
            o["min_clearance_known"].as_f64() >= Some(0.0)
                && o["min_clearance_unknown"].as_f64() >= Some(0.0),
            "({x}, {y}): {}",
            r.stdout
        );
        assert_eq!(o["reached_goal"], true, "({x}, {y}): {}", r.stdout);
        check_samples("problems/toy.c3", &r);
    }
}

/// Distance from `q` to the segment `a`-`b`.
fn segment_distance(q: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let l2 = d[0] * d[0] + d[1] * d[1];
    let t = if l2 == 0.0 {
        0.0
    } else {
        (((q[0] - a[0]) * d[0] + (q[1] - a[1]) * d[1]) / l2).clamp(0.0, 1.0)
    };
    (q[0] - a[0] - t * d[0]).hypot(q[1] - a[1] - t * d[1])
}

fn xy(pose: &Value) -> [f64; 2] {
    [
        pose[0].as_f64().expect("pose x"),
        pose[1].as_f64().expect("pose y"),
    ]
}

/// Local mode, doorways-3-5 seed 7 (a seed of `c3c bench execute`): the grasp of `object-2`
/// walks from the plan's vertex past the corner of `wall-1b`, where the certified straight sweep
/// has about zero clearance. The walk before it stopped up to 2 mm short of that vertex, and the
/// pre-contact line was drawn from there: the robot grazed the wall by 0.2 mm. Now every straight
/// walk follows the plan's own line (from the step's planned start) and ends on its target, so
/// the robot's centre never leaves the planned segments of the walking steps (the certified
/// capsule is the robot's disk swept along them).
#[test]
fn local_walks_stay_in_the_certified_sweep() {
    let problem = tmp("doorways-3-5-7.c3");
    let p = problem.to_string_lossy().to_string();
    let g = c3c_output(&[
        "gen",
        "doorways",
        "--doorways",
        "3",
        "--objects",
        "5",
        "--seed",
        "7",
        "-o",
        &p,
    ]);
    assert!(g.status.success(), "{}", String::from_utf8_lossy(&g.stderr));
    let r = run(&p, &["--contracts", "local", "--seed", "7"], "sweep-local");
    assert_eq!(r.code, 0, "{}\n{}", r.stdout, r.stderr);
    let o = outcome(&r);
    assert_eq!(o["reached_goal"], true, "{}", r.stdout);
    assert_eq!(o["collisions"], 0, "{}", r.stdout);
    assert_eq!(o["replans"], 0, "{}", r.stdout);
    check_samples(&p, &r);
    // The plan's robot poses, and when each step started.
    let plan = &r.trace["plans"][0]["plan"];
    let steps = plan["steps"].as_array().expect("steps");
    let mut poses = vec![xy(&plan["initial"]["robot"]["pose"])];
    poses.extend(steps.iter().map(|s| xy(&s["state"]["robot"]["pose"])));
    let mut starts: Vec<f64> = r.trace["events"]
        .as_array()
        .expect("events")
        .iter()
        .filter(|e| e["kind"] == "step")
        .map(|e| e["t"].as_f64().expect("t"))
        .collect();
    assert_eq!(starts.len(), steps.len(), "{}", r.stdout);
    starts.push(f64::INFINITY);
    let samples = r.trace["samples"].as_array().expect("samples");
    let mut checked = 0;
    for (i, step) in steps.iter().enumerate() {
        let action = step["action"].as_str().expect("action");
        if action != "move" && action != "grasp" {
            continue;
        }
        for s in samples {
            let t = s["t"].as_f64().expect("t");
            let b = s["behaviour"].as_str().expect("behaviour");
            if t < starts[i] || t >= starts[i + 1] || (b != "walk" && b != "mount") {
                continue;
            }
            let q = [s["x"].as_f64().expect("x"), s["y"].as_f64().expect("y")];
            let off = segment_distance(q, poses[i], poses[i + 1]);
            // Within the executive's `ON_LINE_DONE` (0.1 mm) of the planned segment.
            assert!(
                off <= 1e-4,
                "step {} ({action}), t = {t}: the robot at {q:?} is {off} m off the planned segment {:?} - {:?}",
                i + 1,
                poses[i],
                poses[i + 1]
            );
            checked += 1;
        }
    }
    assert!(checked > 100, "only {checked} samples checked");
}

/// A corridor whose only way to the goal platform an unknown cylinder seals (the robot's disk
/// does not pass beside it). After the contract breaks, the replanning problem (the cylinder a
/// static body) is proved infeasible before any search (0 expansions), and the run ends at once
/// with the proof's reason as its typed end, in both modes. Bounded by the sample budget.
#[test]
fn a_replan_the_sensed_obstacle_makes_infeasible_ends_with_the_proof() {
    let problem = tmp("sealed.c3");
    std::fs::write(
        &problem,
        r#"(define (problem sealed)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (12 0) (12 1) (0 1)))
    (static goal :on ground :z 0.5 :pose (11.3 0.5 0) :box (1 1))
    (robot minitaur :on ground :pose (1 0.5 0) :radius 0.25
           :max-jump-height 1 :max-jump-distance 1.5))
  (:goal (= (on minitaur) goal)))
"#,
    )
    .expect("write");
    let unknown = tmp("sealed.json");
    std::fs::write(
        &unknown,
        r#"{"format": "c3c-unknown/1", "obstacles": [{"x": 6, "y": 0.5, "radius": 0.3}]}"#,
    )
    .expect("write");
    let p = problem.to_string_lossy().to_string();
    for mode in ["global", "local"] {
        let r = run(
            &p,
            &["--contracts", mode, "--unknown", &unknown.to_string_lossy()],
            &format!("sealed-{mode}"),
        );
        assert_eq!(r.code, 1, "{mode}: {}\n{}", r.stdout, r.stderr);
        let o = outcome(&r);
        assert_eq!(o["reached_goal"], false, "{mode}");
        assert_eq!(o["replans"], 1, "{mode}: {}", r.stdout);
        assert_eq!(o["replan_causes"]["contract_broken"], 1, "{mode}: {o}");
        let end = &o["end"];
        assert_eq!(end["kind"], "replan-infeasible", "{mode}: {end}");
        assert_eq!(end["replan"], 1, "{mode}: {end}");
        let reason = end["reason"].as_str().expect("reason");
        assert!(
            reason.contains("goal `(= (on minitaur) goal)` is unreachable")
                && reason.contains("never onto `goal`"),
            "{mode}: {reason}"
        );
        // The replan is the proof: no search.
        assert_eq!(r.trace["plans"][1]["node_expansions"], 0, "{mode}");
        assert_eq!(
            r.trace["plans"][1]["plan"]["status"], "infeasible",
            "{mode}"
        );
        check_samples(&p, &r);
    }
}
