//! The `c3c` command line: determinism, output files, the text format, help, exit codes and
//! the unsolved and infeasible outcomes. Nothing here depends on a particular plan.

mod support;
use support::run;

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

const DOMAIN: &str = "domains/minitaur.c3";
const TOY: &str = "problems/toy.c3";

struct Run {
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

impl Run {
    fn json(&self) -> Value {
        serde_json::from_str(&self.stdout).unwrap_or_else(|e| {
            panic!(
                "stdout is not JSON ({e}):\n{}\nstderr:\n{}",
                self.stdout, self.stderr
            )
        })
    }
}

fn c3c(args: &[&str]) -> Run {
    let out = run::c3c_output(args);
    Run {
        code: out.status.code(),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// A fresh directory for one test.
fn temp_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("cli-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn s(p: &Path) -> &str {
    p.to_str().expect("UTF-8 path")
}

/// The plan document without its timing fields.
fn without_timing(mut v: Value) -> Value {
    if let Some(st) = v["stats"].as_object_mut() {
        st.remove("planning_time_s");
        st.remove("time_per_expansion_s");
    }
    v
}

fn plan_json(mode: &str, seed: &str) -> Value {
    let r = c3c(&[
        "plan",
        DOMAIN,
        TOY,
        "--contracts",
        mode,
        "--seed",
        seed,
        "--format",
        "json",
        "--max-samples",
        "100000",
    ]);
    assert_eq!(r.code, Some(0), "stderr:\n{}", r.stderr);
    let v = r.json();
    assert_eq!(v["status"], "solved");
    v
}

#[test]
fn same_seed_same_plan() {
    for (mode, seed) in [("global", "3"), ("local", "2")] {
        let a = plan_json(mode, seed);
        let b = plan_json(mode, seed);
        assert_eq!(
            serde_json::to_string(&a["steps"]).unwrap(),
            serde_json::to_string(&b["steps"]).unwrap(),
            "--contracts {mode} --seed {seed}: the steps differ between two runs"
        );
        assert_eq!(a["stats"]["node_expansions"], b["stats"]["node_expansions"]);
        assert!(a["stats"]["node_expansions"].as_u64().is_some());
        assert_eq!(
            without_timing(a),
            without_timing(b),
            "--contracts {mode} --seed {seed}: the documents differ beyond timing"
        );
    }
}

#[test]
fn output_file() {
    let dir = temp_dir("output");
    let json = dir.join("plan.json");
    let r = c3c(&[
        "plan",
        DOMAIN,
        TOY,
        "--seed",
        "1",
        "--format",
        "json",
        "-o",
        s(&json),
    ]);
    assert_eq!(r.code, Some(0), "stderr:\n{}", r.stderr);
    assert_eq!(r.stdout, "", "with -o nothing goes to stdout");
    let written: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(written["format"], "c3c-plan/1");
    assert_eq!(written["status"], "solved");
    assert_eq!(
        without_timing(written),
        without_timing(plan_json("global", "1"))
    );

    let text = dir.join("plan.txt");
    let r = c3c(&["plan", DOMAIN, TOY, "--seed", "1", "--output", s(&text)]);
    assert_eq!(r.code, Some(0), "stderr:\n{}", r.stderr);
    assert_eq!(r.stdout, "");
    let t = std::fs::read_to_string(&text).unwrap();
    assert!(t.starts_with("; problem `toy`"), "{t}");
    assert!(t.lines().any(|l| l.starts_with('(')), "{t}");

    let world = dir.join("world.json");
    let r = c3c(&["world", TOY, "-o", s(&world)]);
    assert_eq!(r.code, Some(0), "stderr:\n{}", r.stderr);
    assert_eq!(r.stdout, "");
    let w: Value = serde_json::from_str(&std::fs::read_to_string(&world).unwrap()).unwrap();
    assert_eq!(w["format"], "c3c-world/1");

    // An output file that cannot be written is an input/output error.
    let r = c3c(&[
        "plan",
        DOMAIN,
        TOY,
        "-o",
        s(&dir.join("no-such-dir").join("plan.txt")),
    ]);
    assert_eq!(r.code, Some(2), "stderr:\n{}", r.stderr);
    assert!(r.stderr.contains("no-such-dir"), "{}", r.stderr);
}

/// The numbers of a `(x y theta)` group in a text plan line, if it is one.
fn triple(group: &str) -> Option<[String; 3]> {
    let nums: Vec<&str> = group.split_whitespace().collect();
    let three_decimals = |n: &str| {
        let n = n.strip_prefix('-').unwrap_or(n);
        let (int, frac) = n.split_once('.')?;
        (!int.is_empty() && int.chars().all(|c| c.is_ascii_digit()) && frac.len() == 3)
            .then_some(())
            .filter(|_| frac.chars().all(|c| c.is_ascii_digit()))
    };
    if nums.len() == 3 && nums.iter().all(|n| three_decimals(n).is_some()) {
        Some([nums[0].into(), nums[1].into(), nums[2].into()])
    } else {
        None
    }
}

#[test]
fn text_output() {
    for (mode, seed) in [("global", "0"), ("local", "1")] {
        let r = c3c(&["plan", DOMAIN, TOY, "--contracts", mode, "--seed", seed]);
        assert_eq!(r.code, Some(0), "stderr:\n{}", r.stderr);
        let json = plan_json(mode, seed);
        let steps = json["steps"].as_array().unwrap();
        let lines: Vec<&str> = r.stdout.lines().collect();
        let step_lines: Vec<&str> = lines
            .iter()
            .copied()
            .filter(|l| l.starts_with('('))
            .collect();
        assert_eq!(
            step_lines.len(),
            steps.len(),
            "one line per step:\n{}",
            r.stdout
        );
        // Step lines come together, after the header and before the statistics.
        let first = lines.iter().position(|l| l.starts_with('(')).unwrap();
        assert!(first >= 1 && lines[0].starts_with(';'));
        assert!(lines[first..first + steps.len()]
            .iter()
            .all(|l| l.starts_with('(') && l.ends_with(')')));
        assert!(
            lines[first + steps.len()..]
                .iter()
                .all(|l| l.starts_with(';')),
            "only statistics after the steps:\n{}",
            r.stdout
        );
        for (line, step) in step_lines.iter().zip(steps) {
            let inner = &line[1..line.len() - 1];
            let (name, rest) = inner.split_once(' ').unwrap_or((inner, ""));
            assert_eq!(name, step["action"], "{line}");
            // Every parenthesised group is a pose with 3 decimals.
            let groups: Vec<&str> = rest
                .split('(')
                .skip(1)
                .map(|g| g.split(')').next().unwrap())
                .collect();
            let mut text_poses: Vec<[f64; 3]> = groups
                .iter()
                .map(|g| {
                    let t = triple(g).unwrap_or_else(|| panic!("`({g})` in {line}"));
                    t.map(|n| n.parse::<f64>().unwrap())
                })
                .collect();
            let mut json_poses: Vec<[f64; 3]> = step["args"]
                .as_object()
                .unwrap()
                .values()
                .filter_map(|v| v.as_array())
                .map(|a| [0, 1, 2].map(|i| a[i].as_f64().unwrap()))
                .collect();
            assert_eq!(text_poses.len(), json_poses.len(), "{line} vs {step}");
            let key = |p: &[f64; 3]| (p[0] * 1e3).round() as i64;
            text_poses.sort_by_key(key);
            json_poses.sort_by_key(key);
            for (t, j) in text_poses.iter().zip(&json_poses) {
                for i in 0..3 {
                    assert!(
                        (t[i] - j[i]).abs() <= 5e-4 + 2e-6,
                        "{line}: pose {t:?} vs JSON {j:?}"
                    );
                }
            }
            // The object arguments appear by name.
            for v in step["args"].as_object().unwrap().values() {
                if let Some(name) = v.as_str() {
                    assert!(rest.split_whitespace().any(|w| w == name), "{line}");
                }
            }
        }
        let stats = &json["stats"];
        let text = r.stdout.as_str();
        let stat = |label: &str| -> &str {
            lines
                .iter()
                .find(|l| l.starts_with(&format!("; {label}")))
                .unwrap_or_else(|| panic!("no `; {label}` line:\n{text}"))
        };
        assert!(stat("planning time:").contains(" ms"));
        let exp = stat("node expansions:");
        assert!(
            exp.starts_with(&format!("; node expansions: {} ", stats["node_expansions"])),
            "{exp}"
        );
        assert!(exp.contains("per expansion"), "{exp}");
        let samples = stat("samples drawn:");
        assert!(
            samples.contains(&format!(" {} ", stats["samples"])),
            "{samples}"
        );
        let checks = stat("contract checks:");
        let providers = stats["contracts"]["per_provider"].as_object().unwrap();
        assert!(!providers.is_empty());
        for (p, c) in providers {
            let want = format!("{p} {} ({} ok)", c["calls"], c["successes"]);
            assert!(checks.contains(&want), "`{want}` not in {checks}");
        }
        let samplers = stat("samplers:");
        let sampler_stats = stats["samplers"].as_object().unwrap();
        assert!(!sampler_stats.is_empty());
        for (k, c) in sampler_stats {
            let want = format!("{k} {} calls ({} with samples", c["calls"], c["successes"]);
            assert!(samplers.contains(&want), "`{want}` not in {samplers}");
        }
    }
}

#[test]
fn help_mentions_exit_codes() {
    for args in [&["--help"][..], &["plan", "--help"], &["world", "--help"]] {
        let r = c3c(args);
        assert_eq!(r.code, Some(0), "{args:?}: {}", r.stderr);
        let h = &r.stdout;
        assert!(h.contains("Exit codes"), "{args:?}:\n{h}");
        for code in ["0", "1", "2", "3"] {
            assert!(
                h.lines().any(|l| l.trim_start().starts_with(code)),
                "{args:?}: exit code {code} not described:\n{h}"
            );
        }
    }
}

#[test]
fn usage_errors_exit_2() {
    let cases: &[&[&str]] = &[
        &["plan", DOMAIN, TOY, "--bogus"],
        &["plan", DOMAIN, TOY, "--contracts", "bogus"],
        &["plan", DOMAIN, TOY, "--seed", "minus-one"],
        &["plan", DOMAIN, TOY, "--format", "yaml"],
        &["plan", DOMAIN, TOY, "--timeout", "0"],
        &["plan", DOMAIN, TOY, "--timeout", "nan"],
        &["plan", DOMAIN, TOY, "--initial-samples", "0"],
        &["plan", DOMAIN],
        &["frobnicate"],
        &[],
    ];
    for args in cases {
        let r = c3c(args);
        assert_eq!(r.code, Some(2), "c3c {args:?}: stderr:\n{}", r.stderr);
        assert!(!r.stderr.is_empty(), "c3c {args:?}: no message");
        assert_eq!(r.stdout, "", "c3c {args:?}: no plan");
    }
    let r = c3c(&["plan", DOMAIN, TOY, "--contracts", "bogus"]);
    assert!(r.stderr.contains("bogus"), "{}", r.stderr);
}

#[test]
fn missing_files_exit_2_naming_them() {
    let dir = temp_dir("missing");
    let nope = dir.join("nope.c3");
    let nope = s(&nope);
    for args in [
        vec!["plan", DOMAIN, nope],
        vec!["plan", nope, TOY],
        vec!["world", nope, "--domain", DOMAIN],
        vec!["world", TOY, "--domain", nope],
    ] {
        let r = c3c(&args);
        assert_eq!(r.code, Some(2), "c3c {args:?}: stderr:\n{}", r.stderr);
        assert!(
            r.stderr.contains(nope),
            "c3c {args:?}: the message does not name {nope}:\n{}",
            r.stderr
        );
        assert!(
            r.stderr.contains("cannot read"),
            "c3c {args:?}: not a read error:\n{}",
            r.stderr
        );
    }
}

/// docs/lints.md: `c3c lint` exits 2 for a file it cannot read, still reported as the
/// diagnostic E0001 with no location.
#[test]
fn lint_of_a_missing_file_is_an_input_error() {
    let dir = temp_dir("missing-lint");
    let nope = dir.join("nope.c3");
    let r = c3c(&["lint", s(&nope)]);
    assert_eq!(r.code, Some(2), "{}{}", r.stdout, r.stderr);
    assert!(r.stdout.contains(s(&nope)), "{}", r.stdout);
    let r = c3c(&["lint", s(&nope), "--format", "json"]);
    assert_eq!(r.code, Some(2));
    let v = r.json();
    assert_eq!(v["format"], "c3c-diagnostics/1");
    let d = &v["diagnostics"][0];
    assert_eq!(d["code"], "E0001", "{v}");
    assert_eq!(d["severity"], "error");
    assert_eq!(d["location"], Value::Null);
    assert!(d["message"].as_str().unwrap().contains(s(&nope)), "{d}");
}

/// `c3c world MISSING` without `--domain` cannot look into the problem for its domain: exit 2,
/// naming the file.
#[test]
fn world_of_a_missing_problem() {
    let dir = temp_dir("missing-world");
    let nope = dir.join("nope.c3");
    let r = c3c(&["world", s(&nope)]);
    assert_eq!(r.code, Some(2), "stderr:\n{}", r.stderr);
    assert!(r.stderr.contains(s(&nope)), "{}", r.stderr);
    assert_eq!(r.stdout, "");
}

/// The toy world without the cart: the goal platform (z = 2) is out of reach.
fn no_cart_problem(dir: &Path) -> PathBuf {
    let toy = std::fs::read_to_string(TOY).unwrap();
    let without: String = toy
        .lines()
        .filter(|l| !l.trim_start().starts_with("(movable cart"))
        .map(|l| format!("{l}\n"))
        .collect();
    assert!(without.len() < toy.len(), "the toy problem has a cart line");
    assert!(!without.contains("(movable"));
    let p = dir.join("no-cart.c3");
    std::fs::write(&p, without).unwrap();
    p
}

#[test]
fn infeasible_problem() {
    let dir = temp_dir("infeasible");
    let p = no_cart_problem(&dir);
    for mode in ["global", "local"] {
        let r = c3c(&[
            "plan",
            DOMAIN,
            s(&p),
            "--contracts",
            mode,
            "--format",
            "json",
        ]);
        assert_eq!(r.code, Some(1), "stderr:\n{}", r.stderr);
        let v = r.json();
        assert_eq!(v["format"], "c3c-plan/1");
        assert_eq!(v["status"], "infeasible", "{v}");
        assert_eq!(v["steps"], Value::Array(vec![]));
        // docs/formats.md: proven before searching.
        assert_eq!(v["stats"]["rounds"], 0, "{v}");
        assert_eq!(v["stats"]["node_expansions"], 0, "{v}");
        assert_eq!(v["stats"]["plan_length"], 0, "{v}");
        assert!(v["validated"].is_boolean(), "{v}");
        let reason = v["reason"].as_str().expect("a reason");
        assert!(reason.contains("(= (on minitaur) goal)"), "{reason}");
        assert!(r.stderr.starts_with("infeasible"), "{}", r.stderr);
    }
    // The text format says so too.
    let r = c3c(&["plan", DOMAIN, s(&p)]);
    assert_eq!(r.code, Some(1));
    let first = r.stdout.lines().next().unwrap_or("");
    assert!(first.ends_with(": infeasible"), "{}", r.stdout);
    assert!(r.stdout.contains("goal"), "{}", r.stdout);
    assert!(!r.stdout.lines().any(|l| l.starts_with('(')));
}

fn assert_unsolved(args: &[&str], reason_word: &str) -> Value {
    let r = c3c(args);
    assert_eq!(r.code, Some(1), "c3c {args:?}: stderr:\n{}", r.stderr);
    let v = r.json();
    assert_eq!(v["status"], "unsolved", "c3c {args:?}: {v}");
    assert_eq!(v["steps"], Value::Array(vec![]));
    let reason = v["reason"].as_str().unwrap_or("");
    assert!(
        reason.contains(reason_word),
        "c3c {args:?}: reason {reason}"
    );
    assert!(r.stderr.starts_with("unsolved"), "{}", r.stderr);
    v
}

#[test]
fn tiny_timeout_is_unsolved() {
    for mode in ["global", "local"] {
        // The subject here is the time limit itself: the run stops long before 20 s.
        let start = Instant::now();
        let _ = assert_unsolved(
            &[
                "plan",
                DOMAIN,
                TOY,
                "--contracts",
                mode,
                "--timeout",
                "0.000001",
                "--format",
                "json",
            ],
            "timeout",
        );
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "--contracts {mode} took {:?}",
            start.elapsed()
        );
    }
}

#[test]
fn small_sample_budget_is_unsolved() {
    for mode in ["global", "local"] {
        let v = assert_unsolved(
            &[
                "plan",
                DOMAIN,
                TOY,
                "--contracts",
                mode,
                "--max-samples",
                "10",
                "--format",
                "json",
            ],
            "sample",
        );
        // A hard budget: "Stop after drawing this many samples in all".
        let drawn = v["stats"]["samples"].as_u64().unwrap();
        assert!(drawn <= 10, "--contracts {mode}: {drawn} samples drawn");
    }
}
