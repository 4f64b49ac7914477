//! `c3c bench`: tiny sweeps (smaller than `--quick`) write the CSV with one row per run, a
//! summary that parses, and every figure; the `c3c bench DOMAIN PROBLEM...` form still works.
//!
//! Every run of these sweeps solves its world (each in under 0.5 s in the debug build), so the
//! rows are known exactly: their number, protocol and status, and the node expansions and
//! samples of a run equal those of `c3c plan` with the same seed. `c3c bench` has no sample
//! budget, only a time limit per run: [`LIMIT`] is far above what any of these runs needs, so
//! it never decides an outcome. No assertion depends on a measured time.

use assert_cmd::Command;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::time::Duration;

const HEADER: &str = "scenario,problem,obstacles,doorways,objects,seed,draw,planner_seed,mode,protocol,status,planning_time_s,node_expansions,time_per_expansion_s,samples,plan_length,plan_cost,valid,error,peak_memory_bytes,c3c_version,commit,host,options";

/// The time limit per run, seconds: 60 times what the slowest run here needs.
const LIMIT: &str = "30";

fn out_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("bench-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn c3c(args: &[&str]) -> (Option<i32>, String, String) {
    let out = Command::cargo_bin("c3c")
        .expect("the c3c binary is built")
        .args(args)
        .timeout(Duration::from_secs(300))
        .output()
        .expect("c3c runs");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The rows of a CSV file as maps from column name to value, after checking the header.
fn rows(path: &Path) -> Vec<std::collections::HashMap<String, String>> {
    let text = std::fs::read_to_string(path).expect("runs.csv is written");
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(HEADER), "header of {}", path.display());
    let names: Vec<&str> = HEADER.split(',').collect();
    lines
        .map(|l| {
            let fields: Vec<&str> = l.split(',').collect();
            assert_eq!(fields.len(), names.len(), "row `{l}`");
            names
                .iter()
                .zip(fields)
                .map(|(n, f)| (n.to_string(), f.to_string()))
                .collect()
        })
        .collect()
}

fn summary(dir: &Path) -> Value {
    let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json is written");
    let doc: Value = serde_json::from_str(&text).expect("summary.json parses");
    assert_eq!(doc["format"], "c3c-bench/1");
    doc
}

/// Every run solved its world, and its plan was re-validated.
fn check_solved(rows: &[std::collections::HashMap<String, String>]) {
    for r in rows {
        assert_eq!(
            r["status"], "solved",
            "{} {} {}",
            r["problem"], r["mode"], r["protocol"]
        );
        assert_eq!(r["valid"], "true");
        assert!(r["node_expansions"].parse::<u64>().is_ok_and(|n| n > 0));
    }
}

fn check_figures(dir: &Path, stems: &[&str]) {
    for stem in stems {
        let png = std::fs::read(dir.join(format!("{stem}.png"))).expect("the PNG is written");
        assert!(png.starts_with(b"\x89PNG"), "{stem}.png is a PNG");
        let svg =
            std::fs::read_to_string(dir.join(format!("{stem}.svg"))).expect("the SVG is written");
        assert!(
            svg.contains("<svg") && svg.contains("</svg>"),
            "{stem}.svg is an SVG"
        );
    }
}

#[test]
fn tiny_known_sweep_writes_every_output() {
    let dir = out_dir("known");
    let d = dir.to_string_lossy();
    let (code, stdout, stderr) = c3c(&[
        "bench",
        "known",
        "--obstacles",
        "0,5",
        "--seeds",
        "1",
        "--timeout",
        LIMIT,
        "--retries",
        "2",
        "--out",
        &d,
        "--quiet",
    ]);
    assert_eq!(code, Some(0), "stdout:\n{stdout}\nstderr:\n{stderr}");
    let rows = rows(&dir.join("runs.csv"));
    let doc = summary(&dir);
    assert_eq!(doc["runs"].as_u64(), Some(rows.len() as u64));
    assert_eq!(doc["scenario"], "known");

    // Per world: one main run per mode, and the retries (the global mode solves every world
    // at the first draw, so there is no redraw).
    assert_eq!(
        rows.len(),
        8,
        "2 obstacle counts x (2 main runs + 2 retries)"
    );
    for n in ["0", "5"] {
        let at = |protocol: &str, mode: &str| {
            rows.iter()
                .filter(|r| r["obstacles"] == n && r["protocol"] == protocol && r["mode"] == mode)
                .collect::<Vec<_>>()
        };
        let global = at("main", "global");
        assert_eq!(global.len(), 1, "one global main run at {n} obstacles");
        assert_eq!(
            at("main", "local").len(),
            1,
            "one local main run at {n} obstacles"
        );
        assert_eq!(
            global[0]["status"], "solved",
            "the global mode solves the first draw"
        );
        assert_eq!(global[0]["draw"], "1");
        let retries = at("retry", "local");
        assert_eq!(retries.len(), 2, "retries at {n} obstacles");
        // Retries plan the main run's world with other planner seeds.
        for r in &retries {
            assert_eq!(r["seed"], global[0]["seed"]);
            assert_eq!(r["draw"], global[0]["draw"]);
            assert_ne!(r["planner_seed"], global[0]["planner_seed"]);
        }
    }
    check_solved(&rows);
    let rates = doc["success_rate"].as_array().expect("success rates");
    assert_eq!(rates.len(), 2);
    assert_eq!(doc["summary"].as_array().map(|s| s.len()), Some(4));
    assert!(dir.join("worlds/known-5-0.c3").is_file());

    check_figures(
        &dir,
        &[
            "known-time-per-expansion",
            "known-expansions",
            "known-planning-time",
            "known-success-rate",
        ],
    );
    let figures = doc["files"]["figures"].as_array().expect("figure list");
    assert_eq!(figures.len(), 8);
    for f in figures {
        let name = f.as_str().expect("a file name");
        let len = std::fs::metadata(dir.join(name))
            .map(|m| m.len())
            .unwrap_or(0);
        assert!(len > 0, "{name} is not empty");
    }
}

#[test]
fn tiny_doorways_sweep_writes_every_output() {
    let dir = out_dir("doorways");
    let d = dir.to_string_lossy();
    let (code, stdout, stderr) = c3c(&[
        "bench",
        "doorways",
        "--doorways",
        "1",
        "--objects",
        "0..1",
        "--seeds",
        "1",
        "--timeout",
        LIMIT,
        "--out",
        &d,
        "--quiet",
    ]);
    assert_eq!(code, Some(0), "stdout:\n{stdout}\nstderr:\n{stderr}");
    let rows = rows(&dir.join("runs.csv"));
    assert_eq!(
        rows.len(),
        4,
        "1 doorway x 2 object counts x 1 seed x 2 modes"
    );
    assert!(rows
        .iter()
        .all(|r| r["protocol"] == "main" && r["doorways"] == "1"));
    check_solved(&rows);
    let doc = summary(&dir);
    assert_eq!(doc["runs"].as_u64(), Some(4));
    check_figures(&dir, &["doorways-planning-time"]);
}

#[test]
fn problem_files_form_still_works() {
    let dir = out_dir("files");
    std::fs::create_dir_all(&dir).expect("a scratch directory");
    let (csv, json) = (dir.join("runs.csv"), dir.join("summary.json"));
    let (code, stdout, stderr) = c3c(&[
        "bench",
        "domains/minitaur.c3",
        "problems/toy.c3",
        "--seeds",
        "2",
        "--timeout",
        LIMIT,
        "--csv",
        &csv.to_string_lossy(),
        "--json",
        &json.to_string_lossy(),
    ]);
    assert_eq!(code, Some(0), "stdout:\n{stdout}\nstderr:\n{stderr}");
    assert!(stdout.contains("global") && stdout.contains("local"));
    let rows = rows(&csv);
    assert_eq!(rows.len(), 4, "2 seeds x 2 modes");
    assert!(rows.iter().all(|r| r["scenario"] == "files"));
    check_solved(&rows);
    summary(&dir);
    // A bench run is the planner's run: the same expansions and samples as `c3c plan`.
    for r in &rows {
        let (code, stdout, stderr) = c3c(&[
            "plan",
            "domains/minitaur.c3",
            "problems/toy.c3",
            "--contracts",
            &r["mode"],
            "--seed",
            &r["planner_seed"],
            "--format",
            "json",
            "--max-samples",
            "100000",
        ]);
        assert_eq!(code, Some(0), "stderr:\n{stderr}");
        let plan: Value = serde_json::from_str(&stdout).expect("the plan is JSON");
        let stats = &plan["stats"];
        let what = format!("{} seed {}", r["mode"], r["planner_seed"]);
        assert_eq!(
            r["node_expansions"],
            stats["node_expansions"].to_string(),
            "{what}"
        );
        assert_eq!(r["samples"], stats["samples"].to_string(), "{what}");
        assert_eq!(r["plan_length"], stats["plan_length"].to_string(), "{what}");
    }
}

#[test]
fn bad_sweep_arguments_are_usage_errors() {
    for args in [
        &["bench", "doorways", "--doorways", "2"][..],
        &["bench", "doorways", "--objects", "0..9"],
        &["bench", "known", "--obstacles", "ten"],
        &["bench", "known", "--seeds", "0"],
        &["bench", "known", "--timeout", "-1"],
        &["bench"],
    ] {
        let (code, _, stderr) = c3c(args);
        assert_eq!(code, Some(2), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    }
}

/// `c3c bench execute --quick --format json`: a `c3c-bench/1` summary (scenario `execute`) with
/// a row per scenario, unknown setting and mode, then one per mode over everything; its counts
/// add up, and every pushed body ended within the declared 2 cm and 2 degrees of its plan.
#[test]
fn bench_execute_quick_reports_per_mode_and_cause() {
    let (code, stdout, stderr) = c3c(&[
        "bench",
        "execute",
        "--quick",
        "--format",
        "json",
        "--quiet",
        "--timeout",
        LIMIT,
    ]);
    assert_eq!(code, Some(0), "{stderr}");
    let doc: Value = serde_json::from_str(&stdout).expect("JSON");
    assert_eq!(doc["format"], "c3c-bench/1");
    assert_eq!(doc["scenario"], "execute");
    let rows = doc["summary"].as_array().expect("rows");
    // 2 scenarios x 2 unknown settings x 2 modes, then 2 modes.
    assert_eq!(rows.len(), 10, "{stdout}");
    for mode in ["global", "local"] {
        let all = rows
            .iter()
            .find(|r| r["scenario"] == "all" && r["mode"] == mode)
            .expect("a row per mode");
        let parts: u64 = rows
            .iter()
            .filter(|r| r["scenario"] != "all" && r["mode"] == mode)
            .map(|r| r["runs"].as_u64().unwrap_or(0))
            .sum();
        assert_eq!(all["runs"].as_u64(), Some(parts));
        assert_eq!(parts, 8);
        assert!(all["goal_reached"].as_u64() <= all["planned"].as_u64());
        assert_eq!(all["collisions"], 0, "{stdout}");
        for k in [
            "contract_broken",
            "effect_not_reached",
            "behaviour_refused",
            "stall",
        ] {
            assert!(all["replans"][k].is_u64(), "{k}");
        }
        if all["pushes"].as_u64() > Some(0) {
            assert!(all["push_error_m"]["max"].as_f64().expect("max") <= 0.02);
            assert!(all["push_error_deg"]["max"].as_f64().expect("max") <= 2.0);
        }
    }
}
