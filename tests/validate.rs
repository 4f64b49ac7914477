//! `c3c validate`: a corpus of broken plans made by mutating valid ones (moved poses, removed
//! steps, swapped steps, wrong jump targets, wrong objects, edited recorded states, the wrong
//! contract mode), each rejected at the right step with the right code (the whole message is
//! an insta snapshot); the valid plans of `tests/validate/plans/` and every plan `c3c plan`
//! makes on the shipped problems accepted, in both forms; input errors are exit 2.

mod support;
use support::run;

use serde_json::Value;
use std::path::{Path, PathBuf};

const DOMAIN: &str = "domains/minitaur.c3";
const PLANS: &str = "tests/validate/plans";

fn problem_of(base: &str) -> String {
    let p = base.trim_end_matches("-global").trim_end_matches("-local");
    format!("problems/{p}.c3")
}

fn temp_dir() -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("validate");
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn read(path: &str) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

struct Out {
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

fn validate(problem: &str, plan: &Path, extra: &[&str]) -> Out {
    let plan = plan.to_str().expect("UTF-8 path");
    let mut args = vec!["validate", DOMAIN, problem, plan];
    args.extend_from_slice(extra);
    let out = run::c3c_output(&args);
    Out {
        code: out.status.code(),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// The step lines of a text plan (comments dropped).
fn steps(text: &str) -> Vec<String> {
    text.lines()
        .filter(|l| l.starts_with('('))
        .map(str::to_string)
        .collect()
}

/// Replaces the pose `(x y theta)` at the end of a step line by one moved by (dx, dy).
fn moved(line: &str, dx: f64, dy: f64) -> String {
    let open = line[..line.len() - 1].rfind('(').expect("a pose");
    let nums: Vec<f64> = line[open + 1..line.len() - 2]
        .split_whitespace()
        .map(|x| x.parse().expect("a number"))
        .collect();
    format!(
        "{}({} {} {}))",
        &line[..open],
        nums[0] + dx,
        nums[1] + dy,
        nums[2]
    )
}

enum Edit {
    /// Step k (1-based) removed.
    Remove(usize),
    /// Steps k and k + 1 swapped.
    Swap(usize),
    /// The final pose of step k moved by (dx, dy).
    Move(usize, f64, f64),
    /// In step k, the word `from` replaced by `to` (a jump's support or target, an object).
    Word(usize, &'static str, &'static str),
    /// The plan unchanged, validated with `--contracts MODE`.
    Mode(&'static str),
    /// JSON: the `contracts` field set to this mode.
    JsonMode(&'static str),
    /// JSON: the recorded robot pose after step k moved by dx.
    JsonState(usize, f64),
}

struct Mutant {
    name: &'static str,
    base: &'static str,
    edit: Edit,
    /// The step (1-based) it must be rejected at; `None`: the goal.
    step: Option<usize>,
    code: &'static str,
}

const fn m(
    name: &'static str,
    base: &'static str,
    edit: Edit,
    step: Option<usize>,
    code: &'static str,
) -> Mutant {
    Mutant {
        name,
        base,
        edit,
        step,
        code,
    }
}

/// The corpus. toy-global: grasp, push, release, jump ground->cart, jump cart->goal.
/// toy-local: grasp, push, push, release, jump, jump. corridor-global: move, jump.
/// corridor-local: move, move, move, jump. doorways-3-3-global: grasp, push, release (x2).
/// doorways-3-3-local: grasp, push, release (x2), move.
const MUTANTS: &[Mutant] = &[
    // Removed steps.
    m(
        "toy-global-no-grasp",
        "toy-global",
        Edit::Remove(1),
        Some(1),
        "E0400",
    ),
    m(
        "toy-global-no-push",
        "toy-global",
        Edit::Remove(2),
        Some(3),
        "E0400",
    ),
    m(
        "toy-global-no-last-jump",
        "toy-global",
        Edit::Remove(5),
        None,
        "E0404",
    ),
    m(
        "toy-local-no-second-push",
        "toy-local",
        Edit::Remove(3),
        Some(3),
        "E0400",
    ),
    m(
        "corridor-global-no-move",
        "corridor-global",
        Edit::Remove(1),
        Some(1),
        "E0400",
    ),
    m(
        "corridor-local-no-second-move",
        "corridor-local",
        Edit::Remove(2),
        Some(2),
        "E0400",
    ),
    m(
        "doorways-global-no-first-release",
        "doorways-3-3-global",
        Edit::Remove(3),
        Some(3),
        "E0400",
    ),
    m(
        "doorways-global-no-first-grasp",
        "doorways-3-3-global",
        Edit::Remove(1),
        Some(1),
        "E0400",
    ),
    m(
        "doorways-local-no-last-move",
        "doorways-3-3-local",
        Edit::Remove(7),
        None,
        "E0404",
    ),
    // Swapped steps.
    m(
        "toy-global-push-before-grasp",
        "toy-global",
        Edit::Swap(1),
        Some(1),
        "E0400",
    ),
    m(
        "toy-global-jumps-swapped",
        "toy-global",
        Edit::Swap(4),
        Some(4),
        "E0400",
    ),
    m(
        "toy-local-pushes-swapped",
        "toy-local",
        Edit::Swap(2),
        Some(2),
        "E0400",
    ),
    m(
        "corridor-global-jump-first",
        "corridor-global",
        Edit::Swap(1),
        Some(1),
        "E0400",
    ),
    m(
        "corridor-local-moves-swapped",
        "corridor-local",
        Edit::Swap(1),
        Some(1),
        "E0400",
    ),
    m(
        "doorways-global-grasp-while-holding",
        "doorways-3-3-global",
        Edit::Swap(3),
        Some(3),
        "E0400",
    ),
    // Moved poses.
    m(
        "toy-global-push-far",
        "toy-global",
        Edit::Move(2, 5.0, 0.0),
        Some(2),
        "E0400",
    ),
    m(
        "toy-global-grasp-off-contact",
        "toy-global",
        Edit::Move(1, 0.0, -1.0),
        Some(1),
        "E0400",
    ),
    m(
        "toy-global-landing-far",
        "toy-global",
        Edit::Move(5, -6.0, -2.0),
        Some(5),
        "E0400",
    ),
    m(
        "toy-local-landing-off-goal",
        "toy-local",
        Edit::Move(6, 1.5, 0.0),
        Some(6),
        "E0400",
    ),
    m(
        "corridor-global-move-into-wall",
        "corridor-global",
        Edit::Move(1, 0.0, 3.0),
        Some(1),
        "E0400",
    ),
    m(
        "corridor-local-move-sideways",
        "corridor-local",
        Edit::Move(1, 0.0, 2.5),
        Some(1),
        "E0400",
    ),
    m(
        "doorways-global-release-moved",
        "doorways-3-3-global",
        Edit::Move(6, -9.0, 0.0),
        None,
        "E0404",
    ),
    m(
        "doorways-local-goal-move-short",
        "doorways-3-3-local",
        Edit::Move(7, -3.0, -3.0),
        Some(7),
        "E0400",
    ),
    // Wrong jump targets and sources, wrong objects.
    m(
        "toy-global-jump-straight-to-goal",
        "toy-global",
        Edit::Word(4, " cart ", " goal "),
        Some(4),
        "E0400",
    ),
    m(
        "toy-global-jump-back-to-ground",
        "toy-global",
        Edit::Word(5, " goal ", " ground "),
        Some(5),
        "E0400",
    ),
    m(
        "toy-global-jump-from-ground",
        "toy-global",
        Edit::Word(5, " cart ", " ground "),
        Some(5),
        "E0400",
    ),
    m(
        "corridor-global-jump-onto-ground",
        "corridor-global",
        Edit::Word(2, " goal ", " ground "),
        Some(2),
        "E0400",
    ),
    m(
        "toy-global-grasp-the-obstacle",
        "toy-global",
        Edit::Word(1, " cart ", " obstacle "),
        Some(1),
        "E0400",
    ),
    m(
        "doorways-global-push-other-object",
        "doorways-3-3-global",
        Edit::Word(2, "object-1", "object-2"),
        Some(2),
        "E0400",
    ),
    // The wrong contract mode.
    m(
        "corridor-global-checked-local",
        "corridor-global",
        Edit::Mode("local"),
        Some(1),
        "E0400",
    ),
    m(
        "doorways-global-checked-local",
        "doorways-3-3-global",
        Edit::Mode("local"),
        Some(3),
        "E0400",
    ),
    m(
        "toy-global-checked-local",
        "toy-global",
        Edit::Mode("local"),
        Some(2),
        "E0400",
    ),
    m(
        "corridor-global-says-local",
        "corridor-global",
        Edit::JsonMode("local"),
        Some(1),
        "E0400",
    ),
    // Recorded states edited by hand.
    m(
        "toy-global-state-edited",
        "toy-global",
        Edit::JsonState(3, 0.5),
        Some(3),
        "E0402",
    ),
    m(
        "corridor-local-state-edited",
        "corridor-local",
        Edit::JsonState(1, -0.25),
        Some(1),
        "E0402",
    ),
];

/// Writes the mutant's plan and returns it with the extra arguments of `c3c validate`.
fn mutant_plan(mu: &Mutant, dir: &Path) -> (PathBuf, Vec<&'static str>) {
    let text_path = dir.join(format!("{}.txt", mu.name));
    let json_path = dir.join(format!("{}.json", mu.name));
    let base_text = read(&format!("{PLANS}/{}.txt", mu.base));
    let mut lines = steps(&base_text);
    let mut json: Value =
        serde_json::from_str(&read(&format!("{PLANS}/{}.json", mu.base))).expect("JSON plan");
    let mut extra = vec![];
    // The header comment says which contract mode the plan was made in.
    let header = base_text.lines().next().unwrap_or_default().to_string();
    let write_text = |lines: &[String]| {
        std::fs::write(&text_path, format!("{header}\n{}\n", lines.join("\n"))).expect("write");
        text_path.clone()
    };
    let write_json = |json: &Value| {
        std::fs::write(&json_path, json.to_string()).expect("write");
        json_path.clone()
    };
    let path = match mu.edit {
        Edit::Remove(k) => {
            lines.remove(k - 1);
            write_text(&lines)
        }
        Edit::Swap(k) => {
            lines.swap(k - 1, k);
            write_text(&lines)
        }
        Edit::Move(k, dx, dy) => {
            lines[k - 1] = moved(&lines[k - 1], dx, dy);
            write_text(&lines)
        }
        Edit::Word(k, from, to) => {
            assert!(lines[k - 1].contains(from), "{}: {}", mu.name, lines[k - 1]);
            lines[k - 1] = lines[k - 1].replacen(from, to, 1);
            write_text(&lines)
        }
        Edit::Mode(mode) => {
            extra = vec!["--contracts", mode];
            write_text(&lines)
        }
        Edit::JsonMode(mode) => {
            json["contracts"] = Value::from(mode);
            write_json(&json)
        }
        Edit::JsonState(k, dx) => {
            let x = &mut json["steps"][k - 1]["state"]["robot"]["pose"][0];
            *x = Value::from(x.as_f64().expect("a pose") + dx);
            write_json(&json)
        }
    };
    (path, extra)
}

#[test]
fn every_mutant_is_rejected_at_its_step_with_its_code() {
    assert!(MUTANTS.len() >= 30);
    let dir = temp_dir();
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("validate/snapshots");
    settings.set_prepend_module_to_snapshot(false);
    let _guard = settings.bind_to_scope();
    let mut wrong = vec![];
    for mu in MUTANTS {
        let (path, extra) = mutant_plan(mu, &dir);
        let out = validate(&problem_of(mu.base), &path, &extra);
        let first = out.stdout.lines().next().unwrap_or_default().to_string();
        let at = match mu.step {
            Some(k) => format!(": step {k} `"),
            None => ": the goal `".to_string(),
        };
        let header = format!("error[{}]: {}", mu.code, &at[2..]);
        if out.code != Some(1) || !first.contains(&at) || !out.stdout.contains(&header) {
            wrong.push(format!(
                "{}: expected exit 1 at `{at}` with {}, got exit {:?}:\n{}{}",
                mu.name, mu.code, out.code, out.stdout, out.stderr
            ));
            continue;
        }
        let shown = out.stdout.replace(dir.to_str().unwrap_or_default(), "$DIR");
        insta::assert_snapshot!(mu.name, shown);
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn the_unmutated_plans_are_valid_in_both_forms() {
    for base in [
        "toy-global",
        "toy-local",
        "corridor-global",
        "corridor-local",
        "doorways-3-3-global",
        "doorways-3-3-local",
    ] {
        for ext in ["json", "txt"] {
            let path = PathBuf::from(format!("{PLANS}/{base}.{ext}"));
            let out = validate(&problem_of(base), &path, &[]);
            assert_eq!(
                out.code,
                Some(0),
                "{base}.{ext}: {}{}",
                out.stdout,
                out.stderr
            );
            assert!(out.stdout.starts_with("valid: "), "{}", out.stdout);
        }
    }
}

#[test]
fn every_plan_of_the_shipped_problems_is_accepted() {
    let dir = temp_dir();
    for problem in ["toy", "corridor", "doorways-3-3", "unknown-environment"] {
        for mode in ["global", "local"] {
            for seed in ["0", "1"] {
                let p = format!("problems/{problem}.c3");
                for (format, ext) in [("json", "json"), ("text", "txt")] {
                    let plan = dir.join(format!("shipped-{problem}-{mode}-{seed}.{ext}"));
                    let plan_s = plan.to_str().expect("UTF-8 path");
                    let out = run::c3c_output(&[
                        "plan",
                        DOMAIN,
                        &p,
                        "--contracts",
                        mode,
                        "--seed",
                        seed,
                        "--format",
                        format,
                        "--max-samples",
                        "20000",
                        "-o",
                        plan_s,
                    ]);
                    assert_eq!(out.status.code(), Some(0), "plan {problem} {mode} {seed}");
                    let v = validate(&p, &plan, &[]);
                    assert_eq!(v.code, Some(0), "{plan_s}: {}{}", v.stdout, v.stderr);
                    assert!(
                        v.stdout.contains(&format!("with contracts {mode}")),
                        "{}",
                        v.stdout
                    );
                }
            }
        }
    }
}

#[test]
fn plans_that_cannot_be_read_are_input_errors() {
    let dir = temp_dir();
    let toy = "problems/toy.c3";
    let cases = [
        (
            "unknown-action.txt",
            "(fly minitaur ground (1 1 0))\n",
            "`fly` is not an action of domain `minitaur`",
        ),
        (
            "arity.txt",
            "(move minitaur ground)\n",
            "`move` takes 3 arguments (?r ?s ?p), the step gives 2",
        ),
        (
            "object.txt",
            "(move minitaur moon (1 1 0))\n",
            "`moon` is not an object of problem `toy`",
        ),
        (
            "pose.txt",
            "(move minitaur ground (1 1))\n",
            "a pose is `(x y theta)`",
        ),
        (
            "unbalanced.txt",
            "(move minitaur ground (1 1 0)\n",
            "is not a plan",
        ),
        (
            "type.txt",
            "(move minitaur ground ground)\n",
            "`?p` of `move` is ground, not a pose or a number",
        ),
        (
            "other-problem.json",
            "",
            "the plan is for problem `corridor`, not `toy`",
        ),
        (
            "not-a-plan.json",
            "{\"format\": \"c3c-world/1\"}",
            "not `c3c-plan/1`",
        ),
    ];
    for (name, text, message) in cases {
        let path = dir.join(name);
        let text = if name == "other-problem.json" {
            read(&format!("{PLANS}/corridor-global.json"))
        } else {
            text.to_string()
        };
        std::fs::write(&path, text).expect("write");
        let out = validate(toy, &path, &[]);
        assert_eq!(out.code, Some(2), "{name}: {}{}", out.stdout, out.stderr);
        assert!(
            out.stderr.contains(message),
            "{name}: expected `{message}` in {}",
            out.stderr
        );
        assert!(!out.stderr.contains("bug in c3c"), "{}", out.stderr);
    }
    let out = validate(toy, &dir.join("missing.json"), &[]);
    assert_eq!(out.code, Some(2));
    assert!(out.stderr.contains("cannot read plan"), "{}", out.stderr);
}

/// Issue 11: a domain whose `jump` does not ask that the robot hold nothing. The search once
/// grasped the cart and jumped onto the ledge holding it, and the validator accepted that plan
/// (committed as it was printed). A jump while holding is no kind of step: the validator now
/// rejects it at that step, and the search never makes it (the problem has no other plan).
#[test]
fn a_jump_while_holding_is_rejected_and_never_planned() {
    let domain = "tests/domains/minitaur-jump-holding.c3";
    let problem = "tests/problems/ledge-holding.c3";
    let plan = format!("{PLANS}/ledge-holding-jump-holding.txt");
    let out = run::c3c_output(&["validate", domain, problem, &plan]);
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path("validate/snapshots");
    settings.set_prepend_module_to_snapshot(false);
    let _guard = settings.bind_to_scope();
    insta::assert_snapshot!("ledge-holding-jump-holding", stdout);
    for mode in ["global", "local"] {
        let out = run::c3c_output(&[
            "plan",
            domain,
            problem,
            "--contracts",
            mode,
            "--max-samples",
            "3000",
            "--format",
            "json",
        ]);
        assert_eq!(out.status.code(), Some(1), "{mode}");
        let doc: Value = serde_json::from_slice(&out.stdout).expect("c3c-plan/1");
        assert_eq!(doc["status"], "unsolved", "{mode}");
        let jump = doc["explanation"]["actions"]
            .as_array()
            .and_then(|a| a.iter().find(|x| x["action"] == "jump"))
            .cloned()
            .expect("jump is explained");
        assert!(
            jump["rejected_by"]["step-kind"]
                .as_u64()
                .is_some_and(|n| n > 0),
            "{mode}: {jump}"
        );
    }
}
