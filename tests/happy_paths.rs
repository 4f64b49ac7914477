//! Data-driven happy paths: every folder of `tests/fixtures/` is a case, a problem (and
//! perhaps a domain) with a `cmd` file naming the `c3c` command lines to run and the exit code
//! each must give. Each command's output is an insta snapshot in the case's `snapshots/`
//! folder (JSON outputs with their timing fields redacted); every solved plan is replayed by
//! the independent oracle (`c3c-replay`) against the case's world, and every run that exits 0
//! must have reached the goal without collision. `tests/fixtures/README.md` describes the
//! format; refresh the snapshots with `INSTA_UPDATE=always cargo test --test happy_paths`.

mod support;

use serde_json::Value;
use std::collections::BTreeSet;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

use support::run::c3c_output;

/// The folder of the cases, from the package root (where cargo runs integration tests).
const FIXTURES: &str = "tests/fixtures";

/// Timing fields of `c3c plan --format json` (under `stats`) and of `c3c run --json`: they
/// change from run to run, so the snapshots show `[time]`.
const TIMINGS: [&str; 5] = [
    ".stdout.stats.planning_time_s",
    ".stdout.stats.time_per_expansion_s",
    ".stdout.planning_time_s",
    ".stdout.control_step_max_us",
    ".stdout.control_step_mean_us",
];

/// One command line of a `cmd` file.
struct Command {
    /// Line number in `cmd` (from 1), for messages.
    line: usize,
    /// The exit code the command must give.
    exit: i32,
    /// The arguments after `c3c`, with `$DOMAIN` and `$PROBLEM` replaced.
    args: Vec<String>,
    /// The snapshot's name: the arguments without the files, joined with `-`.
    snapshot: String,
}

struct Case {
    name: String,
    dir: PathBuf,
    domain: Option<String>,
    problem: Option<String>,
    commands: Vec<Command>,
}

/// A path of the repository as the commands see it (from the package root, with `/`).
fn repo_path(dir: &Path, file: &str) -> String {
    format!("{}/{file}", dir.to_string_lossy().replace('\\', "/"))
}

fn snapshot_name(args: &[&str]) -> String {
    let words: Vec<String> = args
        .iter()
        .filter(|a| !a.starts_with('$'))
        .map(|a| {
            a.trim_start_matches('-')
                .chars()
                .map(|c| {
                    if c.is_ascii_alphanumeric() || c == '.' || c == '-' {
                        c
                    } else {
                        '_'
                    }
                })
                .collect()
        })
        .collect();
    words.join("-")
}

fn read_case(dir: &Path) -> Result<Case, String> {
    let name = dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .ok_or_else(|| format!("{}: no folder name", dir.display()))?;
    let cmd = dir.join("cmd");
    let text = std::fs::read_to_string(&cmd).map_err(|e| format!("{}: {e}", cmd.display()))?;
    let default = |file: &str| dir.join(file).is_file().then(|| repo_path(dir, file));
    let mut case = Case {
        name,
        dir: dir.to_path_buf(),
        domain: default("domain.c3"),
        problem: default("problem.c3"),
        commands: Vec::new(),
    };
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let words: Vec<&str> = raw.split_whitespace().collect();
        let at = || format!("{}:{line}", cmd.display());
        match words.as_slice() {
            [] => {}
            [first, ..] if first.starts_with('#') => {}
            ["domain", path] => case.domain = Some((*path).to_string()),
            ["problem", path] => case.problem = Some((*path).to_string()),
            [exit, args @ ..] if !args.is_empty() => {
                let exit = exit
                    .parse()
                    .map_err(|_| format!("{}: `{exit}` is not an exit code", at()))?;
                let mut resolved = Vec::with_capacity(args.len());
                for a in args {
                    let file = match *a {
                        "$DOMAIN" => Some(&case.domain),
                        "$PROBLEM" => Some(&case.problem),
                        _ => None,
                    };
                    resolved.push(match file {
                        Some(Some(path)) => path.clone(),
                        Some(None) => return Err(format!("{}: {a} is not given", at())),
                        None => (*a).to_string(),
                    });
                }
                case.commands.push(Command {
                    line,
                    exit,
                    args: resolved,
                    snapshot: snapshot_name(args),
                });
            }
            _ => return Err(format!("{}: cannot read `{raw}`", at())),
        }
    }
    if case.commands.is_empty() {
        return Err(format!("{}: no command", cmd.display()));
    }
    let mut names = BTreeSet::new();
    for c in &case.commands {
        if !names.insert(&c.snapshot) {
            return Err(format!(
                "{}:{}: a second command with the snapshot name `{}`",
                cmd.display(),
                c.line,
                c.snapshot
            ));
        }
    }
    Ok(case)
}

fn cases() -> Vec<Case> {
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(FIXTURES)
        .expect("tests/fixtures is readable")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_dir())
        .collect();
    dirs.sort();
    dirs.iter()
        .map(|d| read_case(d).unwrap_or_else(|e| panic!("{e}")))
        .collect()
}

/// The world of a case (`c3c world`), for the replay oracle.
fn world(case: &Case) -> Value {
    let problem = case
        .problem
        .as_deref()
        .expect("a case with a plan has a problem");
    let mut args = vec!["world", problem];
    if let Some(d) = case.domain.as_deref() {
        args.extend(["--domain", d]);
    }
    let out = c3c_output(&args);
    assert_eq!(out.status.code(), Some(0), "c3c {args:?}");
    serde_json::from_slice(&out.stdout).expect("the world is JSON")
}

/// Runs one command, checks its exit code and what it means, and asserts its snapshot.
fn check(case: &Case, c: &Command) {
    let args: Vec<&str> = c.args.iter().map(String::as_str).collect();
    let out = c3c_output(&args);
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(
        out.status.code(),
        Some(c.exit),
        "c3c {}\nstdout:\n{stdout}\nstderr:\n{stderr}",
        c.args.join(" ")
    );
    let json = serde_json::from_str::<Value>(&stdout)
        .ok()
        .filter(Value::is_object);
    if let Some(doc) = &json {
        if doc["format"] == "c3c-plan/1" && doc["status"] == "solved" {
            c3c_replay::validate(&world(case), doc).assert_valid();
        }
        if args.first() == Some(&"run") && c.exit == 0 {
            assert_eq!(doc["reached_goal"], true, "the run reaches the goal");
            assert_eq!(doc["collisions"], 0, "the run collides with nothing");
        }
    }

    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path(Path::new("fixtures").join(&case.name).join("snapshots"));
    settings.set_prepend_module_to_snapshot(false);
    settings.set_omit_expression(true);
    settings.set_description(format!("c3c {}", c.args.join(" ")));
    for selector in TIMINGS {
        settings.add_redaction(selector, "[time]");
    }
    settings.bind(|| match json {
        Some(doc) => insta::assert_compact_json_snapshot!(
            c.snapshot.as_str(),
            serde_json::json!({"exit": c.exit, "stdout": doc, "stderr": stderr})
        ),
        None => insta::assert_snapshot!(
            c.snapshot.as_str(),
            format!("exit: {}\n--- stdout\n{stdout}--- stderr\n{stderr}", c.exit)
        ),
    });
}

#[test]
fn every_fixture_matches_its_snapshots() {
    let cases = cases();
    assert!(cases.len() >= 7, "the fixtures are found");
    let mut failures = Vec::new();
    for case in &cases {
        for c in &case.commands {
            if catch_unwind(AssertUnwindSafe(|| check(case, c))).is_err() {
                failures.push(format!(
                    "{}/cmd:{}: c3c {}",
                    case.name,
                    c.line,
                    c.args.join(" ")
                ));
            }
        }
        // A snapshot no command writes any more is stale.
        let expected: BTreeSet<String> = case
            .commands
            .iter()
            .map(|c| format!("{}.snap", c.snapshot))
            .collect();
        if let Ok(entries) = std::fs::read_dir(case.dir.join("snapshots")) {
            for e in entries.filter_map(Result::ok) {
                let file = e.file_name().to_string_lossy().into_owned();
                if file.ends_with(".snap") && !expected.contains(&file) {
                    failures.push(format!(
                        "{}/snapshots/{file}: no command writes it",
                        case.name
                    ));
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} failing:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
