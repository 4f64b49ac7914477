//! Explained `unsolved` and held budgets: every unsolved run carries its explanation (text and
//! `c3c-plan/1`), snapshotted on runs bounded by expansions or samples (never by wall-clock);
//! the budget flags' caps; a deadline in the past stops the sampler and the search at once.

mod support;
use support::run;

use c3c::formats::plan::{Budget, Plan, Status};
use c3c::planning::{Options, Planner};
use std::time::{Duration, Instant};

const DOMAIN: &str = "domains/minitaur.c3";

struct Out {
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

fn plan(problem: &str, extra: &[&str]) -> Out {
    let mut args = vec!["plan", DOMAIN, problem];
    args.extend_from_slice(extra);
    let out = run::c3c_output(&args);
    Out {
        code: out.status.code(),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// The text output without its wall-clock figures.
fn untimed(text: &str) -> String {
    text.lines()
        .filter(|l| !l.starts_with("; planning time"))
        .map(|l| match (l.find(" ms per expansion"), l.find(" (")) {
            (Some(end), Some(start)) if start < end => {
                format!("{}{}", &l[..start], &l[end + " ms per expansion)".len()..])
            }
            _ => l.to_string(),
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn plan_json(problem: &str, extra: &[&str]) -> Plan {
    let mut args = vec!["--format", "json"];
    args.extend_from_slice(extra);
    let out = plan(problem, &args);
    assert_eq!(out.code, Some(1), "{}", out.stderr);
    serde_json::from_str(&out.stdout).expect("a c3c-plan/1 document")
}

#[test]
fn an_expansion_cap_is_explained_in_full_and_in_summary() {
    let full = plan("problems/toy.c3", &["--max-expansions", "3", "--explain"]);
    assert_eq!(full.code, Some(1));
    assert!(full.stdout.contains("expansion budget of 3 spent"));
    insta::assert_snapshot!("toy-3-expansions-explain", untimed(&full.stdout));
    let short = plan("problems/toy.c3", &["--max-expansions", "3"]);
    assert_eq!(short.code, Some(1));
    insta::assert_snapshot!("toy-3-expansions", untimed(&short.stdout));
    assert!(short
        .stdout
        .contains("--explain prints the explanation in full"));
}

#[test]
fn the_best_partial_plan_is_the_lowest_heuristic_reached_and_replays() {
    let out = plan(
        "problems/doorways-3-3.c3",
        &["--max-expansions", "11", "--explain"],
    );
    assert_eq!(out.code, Some(1));
    insta::assert_snapshot!("doorways-3-3-11-expansions-explain", untimed(&out.stdout));

    let doc = plan_json("problems/doorways-3-3.c3", &["--max-expansions", "11"]);
    assert_eq!(doc.status, Status::Unsolved);
    assert!(doc.steps.is_empty() && !doc.validated);
    let e = doc.explanation.expect("an unsolved plan is explained");
    assert_eq!(e.budgets, vec![Budget::Expansions { limit: 11 }]);
    let best = e.best.expect("states were expanded");
    // Lower than the initial state's estimate, and it never reaches the goal.
    let goal = &e.goals[0];
    assert!(!goal.initially && !goal.in_best);
    assert_eq!(goal.relaxed_best, Some(best.h));
    assert!(best.h < goal.relaxed_initial.expect("reachable in the relaxation"));
    assert!(!best.steps.is_empty());
    let cost: f64 = best.steps.iter().map(|s| s.cost).sum();
    assert!((cost - best.cost).abs() < 1e-9);
    assert_eq!(best.steps.last().map(|s| &s.state), Some(&best.state));
    // Every action schema is listed, in name order, with its groundings.
    let names: Vec<&str> = e.actions.iter().map(|a| a.action.as_str()).collect();
    assert_eq!(names, ["grasp", "jump", "move", "push", "release"]);
    for a in &e.actions {
        let refused: u64 = a.rejected_by.values().sum();
        assert_eq!(a.most_rejected_by.is_some(), refused > 0, "{}", a.action);
    }
}

#[test]
fn a_jump_over_a_tall_wall_is_refused_by_flight_and_said_so() {
    let doc = plan_json("tests/explain/walled-ledge.c3", &["--max-samples", "600"]);
    let e = doc.explanation.expect("explained");
    assert_eq!(e.budgets, vec![Budget::Samples { limit: 600 }]);
    let jump = e.actions.iter().find(|a| a.action == "jump").expect("jump");
    assert!(jump.tried > 0 && jump.generated == 0);
    assert!(jump.rejected_by.get("flight").is_some_and(|n| *n > 0));
    let out = plan(
        "tests/explain/walled-ledge.c3",
        &["--max-samples", "600", "--explain"],
    );
    insta::assert_snapshot!("walled-ledge-600-samples-explain", untimed(&out.stdout));
}

#[test]
fn a_doorway_narrower_than_the_robot_refuses_every_move_through_it() {
    for mode in ["global", "local"] {
        let out = plan(
            "tests/explain/narrow-door.c3",
            &["--max-samples", "600", "--contracts", mode, "--explain"],
        );
        assert_eq!(out.code, Some(1));
        insta::assert_snapshot!(
            format!("narrow-door-600-samples-{mode}-explain"),
            untimed(&out.stdout)
        );
        // The robot never leaves its side of the wall (x < 5.8).
        let doc = plan_json(
            "tests/explain/narrow-door.c3",
            &["--max-samples", "600", "--contracts", mode],
        );
        let best = doc.explanation.and_then(|e| e.best).expect("a best state");
        assert!(best.state.robot.pose[0] < 5.8, "{:?}", best.state.robot);
    }
}

#[test]
fn a_solved_plan_has_no_explanation() {
    let out = plan("problems/toy.c3", &["--format", "json"]);
    assert_eq!(out.code, Some(0), "{}", out.stderr);
    assert!(!out.stdout.contains("\"explanation\""));
}

#[test]
fn budget_flags_past_their_caps_are_usage_errors() {
    let cases: [(&[&str], &str); 3] = [
        (
            &["--initial-samples", "100000000"],
            "invalid value '100000000' for '--initial-samples <INITIAL_SAMPLES>': must be a whole number from 1 to 1024",
        ),
        (
            &["--timeout", "1e20"],
            "invalid value '1e20' for '--timeout <TIMEOUT>': must be a number of seconds above 0 and at most 1e6",
        ),
        (&["--max-expansions=-1"], "--max-expansions"),
    ];
    for (args, message) in cases {
        let out = plan("problems/toy.c3", args);
        assert_eq!(out.code, Some(2), "{args:?}: {}", out.stderr);
        assert!(out.stderr.contains(message), "{args:?}: {}", out.stderr);
        assert!(out.stdout.is_empty());
    }
}

fn toy() -> c3c::compile::Instance {
    let text = std::fs::read_to_string("problems/toy.c3").expect("toy");
    let loaded = c3c::driver::load_text(
        (DOMAIN, c3c::MINITAUR_DOMAIN),
        Some(("problems/toy.c3", &text)),
    );
    loaded.instance().expect("toy compiles")
}

#[test]
fn a_deadline_in_the_past_stops_the_sampler_before_its_first_draw() {
    let inst = toy();
    let world = &inst.problem.world;
    let cx = c3c::compile::ContractContext::new(world, c3c::compile::Mode::Global);
    let mut samplers = c3c::compile::sampling::Samplers::new(world, inst.registry, 0);
    samplers.set_deadline(c3c::compile::Deadline::at(Instant::now()));
    let robot_spot = inst
        .domain
        .samplers
        .iter()
        .position(|s| s.name == "robot-spot")
        .expect("robot-spot");
    // Objects are the robot (0), the bodies, then the regions.
    let robot = c3c::compile::Value::Obj(0);
    let ground = c3c::compile::Value::Obj(world.object_of_body(world.robot.on));
    let cfg = inst.config(&inst.init);
    // A key asked for a million samples draws none once the deadline has passed.
    let samples = samplers.sample(
        "robot-spot",
        inst.sampler_of[robot_spot],
        &[robot, ground],
        &cfg,
        1_000_000,
        &cx,
    );
    assert!(samples.is_empty());
    assert_eq!(samplers.total_drawn(), 0);
}

#[test]
fn a_spent_budget_answers_unsolved_at_once_with_an_explanation() {
    let inst = toy();
    let opts = Options {
        timeout: Some(Duration::from_millis(1)),
        clock: Some(Instant::now() - Duration::from_secs(1)),
        initial_samples: 1024,
        ..Options::default()
    };
    let outcome = Planner::new(&inst, &opts).solve(&opts);
    assert_eq!(outcome.status, c3c::planning::Status::Unsolved);
    assert_eq!(outcome.stats.node_expansions, 0);
    assert_eq!(outcome.stats.samples, 0);
    let e = outcome.explanation.expect("explained");
    assert!(matches!(
        e.budgets.as_slice(),
        [c3c::planning::Budget::Timeout { elapsed_s, .. }] if *elapsed_s >= 1.0
    ));
    // Grounding within a spent budget makes no groundings, and the search never runs on it.
    let text = std::fs::read_to_string("problems/toy.c3").expect("toy");
    let loaded = c3c::driver::load_text(
        (DOMAIN, c3c::MINITAUR_DOMAIN),
        Some(("problems/toy.c3", &text)),
    );
    let cut = loaded
        .instance_within(c3c::compile::Deadline::at(Instant::now()))
        .expect("compiles");
    assert!(cut.actions.is_empty() && cut.ungrounded_at_deadline > 0);
    let (outcome, _) = c3c::driver::plan(&cut, &Options::default());
    assert_eq!(outcome.status, c3c::planning::Status::Unsolved);
    let e = outcome.explanation.expect("explained");
    assert_eq!(e.groundings_skipped, cut.ungrounded_at_deadline);
    assert!(!e.relaxed);
}

#[test]
fn a_sampler_key_without_a_valid_sample_names_its_certifying_contract() {
    let problem = "tests/explain/pillar-top.c3";
    let doc = plan_json(problem, &["--max-samples", "400"]);
    let e = doc.explanation.expect("explained");
    assert_eq!(e.budgets, vec![Budget::Samples { limit: 400 }]);
    let key = e
        .samplers
        .iter()
        .find(|k| k.sampler == "landing-spot")
        .expect("the landing key gave no valid sample");
    assert_eq!(key.inputs, ["minitaur", "ground", "pillar", "1.500"]);
    assert_eq!(key.certifying_contract.as_deref(), Some("within"));
    assert!(key.candidates > 0 && key.rejected_by.get("within") == Some(&key.candidates));
    let out = plan(problem, &["--max-samples", "400", "--explain"]);
    assert_eq!(out.code, Some(1));
    assert!(out.stdout.contains("rejected by within"), "{}", out.stdout);
    insta::assert_snapshot!("pillar-top-400-samples-explain", untimed(&out.stdout));
}
