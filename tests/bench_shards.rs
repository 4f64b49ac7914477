//! Sweeps beyond one machine: `c3c bench ... --shard K/N` and `c3c bench merge` give the
//! single-machine sweep run by run; `c3c bench compare` and `--emit-slurm`; and the generated
//! worlds the sweeps run on are solved (`gen known --verify`, `gen namo`).
//!
//! Every run here solves its world in well under a second in the debug build; the time limit
//! is far above that, so no outcome depends on the machine's speed.

use assert_cmd::Command;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::time::Duration;

const LIMIT: &str = "30";

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("shards-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a scratch directory");
    dir
}

fn c3c_in(dir: Option<&Path>, args: &[&str]) -> (Option<i32>, String, String) {
    let mut cmd = Command::cargo_bin("c3c").expect("the c3c binary is built");
    if let Some(d) = dir {
        cmd.current_dir(d);
    }
    let out = cmd
        .args(args)
        .timeout(Duration::from_secs(600))
        .output()
        .expect("c3c runs");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn c3c(args: &[&str]) -> (Option<i32>, String, String) {
    c3c_in(None, args)
}

/// `runs.csv` without the columns that measure the run (times, peak memory); the host stays
/// (every shard runs here).
fn stripped_csv(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).expect("runs.csv");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    let keep: Vec<bool> = header
        .iter()
        .map(|h| !(h.contains("time") || h.starts_with("peak_")))
        .collect();
    text.lines()
        .map(|l| {
            l.split(',')
                .zip(&keep)
                .filter(|(_, k)| **k)
                .map(|(f, _)| f)
                .collect::<Vec<_>>()
                .join(",")
        })
        .collect()
}

/// `summary.json`'s statistics without the timing ones.
fn stripped_summary(dir: &Path) -> (Value, Value, Value) {
    let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json");
    let mut doc: Value = serde_json::from_str(&text).expect("JSON");
    let mut rows = doc["summary"].take();
    for r in rows.as_array_mut().into_iter().flatten() {
        if let Some(o) = r.as_object_mut() {
            o.remove("planning_time_s");
            o.remove("time_per_expansion_s");
        }
    }
    let mut config = doc["config"].take();
    if let Some(o) = config.as_object_mut() {
        o.remove("jobs");
        o.remove("shard");
    }
    (rows, doc["success_rate"].take(), config)
}

#[test]
fn four_shards_merge_into_the_single_machine_sweep() {
    let dir = scratch("known");
    let sweep = [
        "bench",
        "known",
        "--obstacles",
        "0..3",
        "--seeds",
        "1",
        "--retries",
        "1",
        "--timeout",
        LIMIT,
        "--quiet",
    ];
    let single = dir.join("single");
    let mut args = sweep.to_vec();
    let s = single.to_string_lossy().to_string();
    args.extend(["--out", &s, "--jobs", "2"]);
    let (code, out, err) = c3c(&args);
    assert_eq!(code, Some(0), "{out}\n{err}");
    let mut shards = vec![];
    for k in 1..=4 {
        let d = dir.join(format!("shard-{k}"));
        let (ds, ks) = (d.to_string_lossy().to_string(), format!("{k}/4"));
        let mut args = sweep.to_vec();
        args.extend(["--out", &ds, "--shard", &ks, "--jobs", "1"]);
        let (code, out, err) = c3c(&args);
        assert_eq!(code, Some(0), "{out}\n{err}");
        // One world of the four per shard: its main runs and its retry.
        assert_eq!(stripped_csv(&d.join("runs.csv")).len(), 1 + 3, "shard {k}");
        shards.push(ds);
    }
    let merged = dir.join("merged");
    let m = merged.to_string_lossy().to_string();
    let mut args = vec!["bench", "merge"];
    args.extend(shards.iter().map(|s| s.as_str()));
    args.extend(["--out", &m]);
    let (code, out, err) = c3c(&args);
    assert_eq!(code, Some(0), "{out}\n{err}");

    let (a, b) = (
        stripped_csv(&single.join("runs.csv")),
        stripped_csv(&merged.join("runs.csv")),
    );
    assert_eq!(a.len(), 1 + 4 * 3);
    assert_eq!(a, b, "the merged runs are the single sweep's, row by row");
    assert_eq!(stripped_summary(&single), stripped_summary(&merged));
    for name in ["known-planning-time.svg", "known-success-rate.png"] {
        assert!(merged.join(name).is_file(), "{name}");
    }
    for n in 0..=3 {
        assert!(merged.join(format!("worlds/known-{n}-0.c3")).is_file());
    }
    let doc: Value = serde_json::from_str(
        &std::fs::read_to_string(merged.join("summary.json")).expect("summary"),
    )
    .expect("JSON");
    assert_eq!(
        doc["provenance"]["shards"].as_array().map(Vec::len),
        Some(4)
    );
    assert!(doc["provenance"]["commit"].is_string());

    // Every row records where it comes from, and the peak memory of its run.
    let text = std::fs::read_to_string(single.join("runs.csv")).expect("runs.csv");
    let header: Vec<&str> = text.lines().next().unwrap_or_default().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).expect(name);
    for line in text.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        assert!(f[col("peak_memory_bytes")]
            .parse::<u64>()
            .is_ok_and(|p| p > 0));
        assert!(!f[col("commit")].is_empty() && !f[col("host")].is_empty());
        assert_eq!(f[col("c3c_version")], env!("CARGO_PKG_VERSION"));
        assert!(f[col("options")].starts_with("scenario=known;obstacles=0 1 2 3;seeds=1"));
        assert_eq!(f[col("error")], "");
    }

    // A missing or repeated shard is refused.
    let (code, _, err) = c3c(&["bench", "merge", &shards[0], &shards[1], "--out", &m]);
    assert_eq!(code, Some(2));
    assert!(err.contains("missing shard(s) 3/4, 4/4"), "{err}");
    let (code, _, err) = c3c(&["bench", "merge", &shards[0], &shards[0], "--out", &m]);
    assert_eq!(code, Some(2));
    assert!(err.contains("given twice"), "{err}");
    let (code, _, _) = c3c(&["bench", "merge", &s, "--out", &m]);
    assert_eq!(code, Some(2), "a whole sweep is not a shard");
}

const HEADER: &str = "scenario,problem,obstacles,doorways,objects,seed,draw,planner_seed,mode,protocol,status,planning_time_s,node_expansions,time_per_expansion_s,samples,plan_length,plan_cost,valid,error,peak_memory_bytes,c3c_version,commit,host,options";

fn row(objects: u32, seed: u32, mode: &str, status: &str, time: f64, expansions: u32) -> String {
    format!(
        "doorways,doorways-1-{objects}-{seed},,1,{objects},{seed},,{seed},{mode},main,{status},{time:.6},{expansions},{:.8},100,4,5.0000,true,,1000,0.1.0,abc,host-a,scenario=doorways",
        time / f64::from(expansions)
    )
}

#[test]
fn compare_reports_two_sweeps_side_by_side() {
    let dir = scratch("compare");
    let a = [
        row(0, 0, "global", "solved", 0.2, 10),
        row(0, 1, "global", "solved", 0.4, 12),
        row(0, 0, "local", "solved", 0.1, 8),
        row(1, 0, "global", "solved", 1.0, 40),
    ];
    let b = [
        row(0, 0, "global", "solved", 0.1, 10),
        row(0, 1, "global", "solved", 0.2, 12),
        row(0, 0, "local", "unsolved", 5.0, 300),
        row(2, 0, "global", "solved", 2.0, 60),
    ];
    for (name, rows) in [("a", &a), ("b", &b)] {
        std::fs::create_dir_all(dir.join(name)).expect("dir");
        let text = format!("{HEADER}\n{}\n", rows.join("\n"));
        std::fs::write(dir.join(name).join("runs.csv"), text).expect("write");
    }
    let (code, out, err) = c3c_in(Some(&dir), &["bench", "compare", "a", "b"]);
    assert_eq!(code, Some(0), "{err}");
    insta::assert_snapshot!("bench-compare", out);
    let (code, _, err) = c3c_in(Some(&dir), &["bench", "compare", "a", "missing"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("missing"), "{err}");
}

#[test]
fn emit_slurm_writes_a_job_array() {
    let dir = scratch("slurm");
    let file = dir.join("sweep.sbatch");
    let f = file.to_string_lossy().to_string();
    let (code, out, err) = c3c(&[
        "bench",
        "doorways",
        "--quick",
        "--objects",
        "0,1",
        "--emit-slurm",
        &f,
        "--shards",
        "3",
        "--out",
        "runs/doorways",
        "--jobs",
        "2",
    ]);
    assert_eq!(code, Some(0), "{out}\n{err}");
    let text = std::fs::read_to_string(&file).expect("the script");
    assert!(text.starts_with("#!/bin/bash\n"));
    assert!(text.contains("#SBATCH --array=1-3\n"), "{text}");
    assert!(
        text.contains("bench doorways --quick --objects 0,1 --shard \"$k/3\""),
        "{text}"
    );
    assert!(text.contains("--out runs/doorways/shard-\"$k\""), "{text}");
    assert!(text.contains("c3c bench merge runs/doorways/shard-* --out runs/doorways"));
    // The commands (not the comments) drop --emit-slurm and the sweep's own --jobs.
    let commands: Vec<&str> = text.lines().filter(|l| !l.starts_with('#')).collect();
    assert!(
        commands
            .iter()
            .all(|l| !l.contains("--emit-slurm") && !l.contains("--jobs 2")),
        "{text}"
    );
    assert!(!dir.join("runs").exists(), "nothing is run");
    let ok = std::process::Command::new("bash")
        .args(["-n", &f])
        .status()
        .is_ok_and(|s| s.success());
    assert!(ok, "the script parses");
}

/// `gen known` builds solvable worlds: the global planner solves each (once, `--verify`).
#[test]
fn gen_known_worlds_are_solved() {
    for seed in ["0", "1", "2"] {
        let (code, out, err) = c3c(&[
            "gen",
            "known",
            "--obstacles",
            "8",
            "--seed",
            seed,
            "--verify",
        ]);
        assert_eq!(code, Some(0), "seed {seed}: {err}");
        assert_eq!(out.matches("(static obstacle-").count(), 8);
    }
    let (code, _, err) = c3c(&["gen", "known", "--obstacles", "101"]);
    assert_eq!(code, Some(2), "{err}");
}

/// Small `gen namo` worlds are solved: the robot clears the doors on its way.
#[test]
fn small_namo_worlds_are_solved() {
    for seed in 0..3 {
        let text = c3c::scenarios::namo(Some(2), 3, seed).expect("a namo world");
        let solved = c3c::scenarios::solvable(&text, Duration::from_secs(120));
        assert_eq!(solved, Ok(true), "seed {seed}:\n{text}");
    }
}

/// `--memory-limit MB` is the address space of each run's process: far too little and every run
/// ends `out-of-memory` (status `unsolved`) while the sweep goes on; a generous one changes
/// nothing.
#[test]
fn a_memory_limit_is_enforced_per_run() {
    let dir = scratch("memory");
    let rows = |limit: &str| {
        let out = dir.join(format!("limit-{limit}"));
        let o = out.to_string_lossy().to_string();
        let (code, stdout, err) = c3c(&[
            "bench",
            "doorways",
            "--doorways",
            "1",
            "--objects",
            "0",
            "--seeds",
            "1",
            "--timeout",
            LIMIT,
            "--memory-limit",
            limit,
            "--quiet",
            "--out",
            &o,
        ]);
        assert_eq!(code, Some(0), "{stdout}\n{err}");
        let text = std::fs::read_to_string(out.join("runs.csv")).expect("runs.csv");
        let header: Vec<String> = text
            .lines()
            .next()
            .unwrap_or_default()
            .split(',')
            .map(String::from)
            .collect();
        let col = |name: &str| header.iter().position(|h| h == name).expect(name);
        let (status, error, peak) = (col("status"), col("error"), col("peak_memory_bytes"));
        text.lines()
            .skip(1)
            .map(|l| {
                let f: Vec<&str> = l.split(',').collect();
                (
                    f[status].to_string(),
                    f[error].to_string(),
                    f[peak].to_string(),
                )
            })
            .collect::<Vec<_>>()
    };
    let tight = rows("10");
    assert_eq!(tight.len(), 2);
    for (status, error, _) in &tight {
        assert_eq!(
            (status.as_str(), error.as_str()),
            ("unsolved", "out-of-memory")
        );
    }
    let roomy = rows("100000");
    assert_eq!(roomy.len(), 2);
    for (status, error, peak) in &roomy {
        assert_eq!((status.as_str(), error.as_str()), ("solved", ""));
        // The peak resident set of the run's process: more than a megabyte, less than the limit.
        assert!(peak
            .parse::<u64>()
            .is_ok_and(|p| p > 1 << 20 && p < 100_000_000_000));
    }
}
