//! A new behaviour by declaration alone: `tests/domains/minitaur-jump-across.c3` is the minitaur
//! domain plus an action `jump-across` (flat jumps, |dz| <= 0.1, up to 2.5 across) with its own
//! landing sampler. In `tests/problems/gap.c3` two platforms of equal height are farther apart
//! than the robot's max-jump-distance: the plain domain is infeasible, the variant solves it
//! with a `jump-across` step, using the unchanged `c3c` binary.

mod support;

use c3c_replay as replay;
use serde_json::Value;

const PLAIN: &str = "domains/minitaur.c3";
const VARIANT: &str = "tests/domains/minitaur-jump-across.c3";
const GAP: &str = "tests/problems/gap.c3";
/// The sample budget of every plan (deterministic, unlike a time limit).
const MAX_SAMPLES: &str = "100000";
const MAX_DZ: f64 = 0.1;
const MAX_DISTANCE: f64 = 2.5;

fn c3c(args: &[&str]) -> (Option<i32>, Value, String) {
    let out = support::run::c3c_output(args);
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    let json = serde_json::from_str(&stdout).unwrap_or_else(|e| {
        panic!("c3c {args:?}: stdout is not JSON ({e}):\n{stdout}\nstderr:\n{stderr}")
    });
    (out.status.code(), json, stderr)
}

fn plan(domain: &str, problem: &str, mode: &str, seed: u64) -> (Option<i32>, Value, String) {
    let seed = seed.to_string();
    c3c(&[
        "plan",
        domain,
        problem,
        "--contracts",
        mode,
        "--seed",
        &seed,
        "--format",
        "json",
        "--max-samples",
        MAX_SAMPLES,
    ])
}

fn world(domain: &str, problem: &str) -> Value {
    let (code, w, stderr) = c3c(&["world", problem, "--domain", domain]);
    assert_eq!(code, Some(0), "stderr:\n{stderr}");
    w
}

fn z_of(world: &Value, body: &str) -> f64 {
    world["bodies"]
        .as_array()
        .unwrap()
        .iter()
        .find(|b| b["name"] == body)
        .and_then(|b| b["z"].as_f64())
        .unwrap_or_else(|| panic!("no body `{body}` in the world"))
}

fn xy(pose: &Value) -> (f64, f64) {
    (pose[0].as_f64().unwrap(), pose[1].as_f64().unwrap())
}

/// Checks every `jump-across` step of `plan` against the declared limits; returns how many
/// there are.
fn check_jumps_across(w: &Value, p: &Value, run: &str, failures: &mut Vec<String>) -> usize {
    let steps = p["steps"].as_array().unwrap();
    let states: Vec<&Value> = std::iter::once(&p["initial"])
        .chain(steps.iter().map(|s| &s["state"]))
        .collect();
    let mut across = 0;
    for (k, step) in steps.iter().enumerate() {
        if step["action"] != "jump-across" {
            continue;
        }
        across += 1;
        let (before, after) = (&states[k]["robot"], &states[k + 1]["robot"]);
        let (from, to) = (
            before["on"].as_str().unwrap(),
            after["on"].as_str().unwrap(),
        );
        let (x0, y0) = xy(&before["pose"]);
        let (x1, y1) = xy(&after["pose"]);
        let distance = (x1 - x0).hypot(y1 - y0);
        let dz = (z_of(w, to) - z_of(w, from)).abs();
        let at = format!("{run}: step {} `jump-across` {from} -> {to}", k + 1);
        if from == to {
            failures.push(format!("{at}: the support does not change"));
        }
        if step["args"]["from"] != from || step["args"]["to"] != to {
            failures.push(format!("{at}: arguments {}", step["args"]));
        }
        if distance > MAX_DISTANCE + 1e-6 {
            failures.push(format!("{at}: jumps {distance:.6} > {MAX_DISTANCE}"));
        }
        if dz > MAX_DZ + 1e-9 {
            failures.push(format!("{at}: height difference {dz} > {MAX_DZ}"));
        }
        if before["holding"] != Value::Null {
            failures.push(format!("{at}: jumps holding {}", before["holding"]));
        }
    }
    across
}

#[test]
fn the_gap_is_wider_than_a_jump_but_not_a_long_jump() {
    let w = world(PLAIN, GAP);
    let bodies = w["bodies"].as_array().unwrap();
    let box_of = |name: &str| -> (f64, f64) {
        let b = bodies.iter().find(|b| b["name"] == name).unwrap();
        let x0 = b["pose"][0].as_f64().unwrap();
        let xs: Vec<f64> = b["polygon"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| x0 + p[0].as_f64().unwrap())
            .collect();
        (
            xs.iter().cloned().fold(f64::INFINITY, f64::min),
            xs.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
        )
    };
    let (west, east) = (box_of("west"), box_of("east"));
    let gap = east.0 - west.1;
    let reach = w["robot"]["max_jump_distance"].as_f64().unwrap();
    assert!(
        gap > reach && gap < MAX_DISTANCE,
        "gap {gap}, reach {reach}"
    );
    assert_eq!(z_of(&w, "west"), z_of(&w, "east"));
    assert!(
        z_of(&w, "west") - z_of(&w, "ground") > w["robot"]["max_jump_height"].as_f64().unwrap(),
        "the robot must not be able to jump down to the ground and up again"
    );
    assert!(!bodies.iter().any(|b| b["role"] == "movable"), "no cart");
    assert_eq!(w["robot"]["on"], "west");
}

#[test]
fn plain_domain_cannot_cross_the_gap() {
    for mode in ["global", "local"] {
        let (code, p, stderr) = plan(PLAIN, GAP, mode, 0);
        assert_eq!(code, Some(1), "stderr:\n{stderr}");
        assert_eq!(p["status"], "infeasible", "{p}");
        let reason = p["reason"].as_str().unwrap_or("");
        assert!(reason.contains("(= (on minitaur) east)"), "{reason}");
    }
}

#[test]
fn the_variant_domain_is_clean() {
    let out = support::run::c3c_output(&["lint", VARIANT]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{stdout}");
    assert!(stdout.contains("no findings"), "{stdout}");
}

#[test]
fn variant_domain_jumps_across() {
    let w = world(VARIANT, GAP);
    let mut failures = vec![];
    for mode in ["global", "local"] {
        for seed in [0, 1, 2] {
            let run = format!("c3c plan {VARIANT} {GAP} --contracts {mode} --seed {seed}");
            let (code, p, stderr) = plan(VARIANT, GAP, mode, seed);
            if code != Some(0) || p["status"] != "solved" {
                failures.push(format!(
                    "{run}: exit {code:?}, status {}, reason {}\n{stderr}",
                    p["status"], p["reason"]
                ));
                continue;
            }
            let report = replay::validate(&w, &p);
            if !report.is_valid() {
                failures.push(format!("{run}: {report}"));
            }
            if report.unchecked_actions != ["jump-across"] {
                failures.push(format!(
                    "{run}: unchecked actions {:?}, expected [\"jump-across\"]",
                    report.unchecked_actions
                ));
            }
            if !replay::robot_on(&p, "east") {
                failures.push(format!("{run}: the robot does not end on `east`"));
            }
            let steps = p["steps"].as_array().unwrap();
            let across = check_jumps_across(&w, &p, &run, &mut failures);
            if across == 0 {
                let actions: Vec<&Value> = steps.iter().map(|s| &s["action"]).collect();
                failures.push(format!("{run}: no `jump-across` step in {actions:?}"));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The variant keeps the original behaviour: it still solves the toy problem (where a flat
/// long jump can only go between the cart and the obstacle, both at z = 1).
#[test]
fn variant_domain_still_solves_the_toy_problem() {
    let w = world(VARIANT, "problems/toy.c3");
    for mode in ["global", "local"] {
        let (code, p, stderr) = plan(VARIANT, "problems/toy.c3", mode, 0);
        assert_eq!(code, Some(0), "--contracts {mode}: stderr:\n{stderr}");
        assert_eq!(p["status"], "solved");
        assert!(replay::robot_on(&p, "goal"));
        let mut failures = vec![];
        let run = format!("c3c plan {VARIANT} problems/toy.c3 --contracts {mode} --seed 0");
        check_jumps_across(&w, &p, &run, &mut failures);
        assert!(failures.is_empty(), "{}", failures.join("\n"));
        let report = replay::validate(&w, &p);
        // Rounding of the printed poses can trip the validator's rigid-push check (see
        // tests/plan_replay.rs, `strict_replay_push_rigidity`); every other rule must hold.
        let other: Vec<String> = report
            .messages()
            .into_iter()
            .filter(|m| !m.contains("does not move rigidly with the robot"))
            .collect();
        assert!(other.is_empty(), "--contracts {mode}: {report}");
        assert!(report.unchecked_actions.iter().all(|a| a == "jump-across"));
    }
}
