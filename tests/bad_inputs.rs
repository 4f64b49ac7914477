//! The bad-input corpus: every folder of `tests/bad/` (see `tests/bad/README.md`), plus inputs
//! this test generates in a temporary folder (binary garbage, 10,000 nested parentheses, a
//! 50 MB file, ...). Each is run through the real `c3c` binary, `lint` and (with a problem)
//! `plan`, and must give a located diagnostic and a documented non-zero exit code, never a
//! panic, a crash or a hang. The human output is snapshot-tested with insta
//! (`tests/snapshots/`); accept changes with `INSTA_UPDATE=always cargo test --test bad_inputs`
//! after reading them.

use assert_cmd::Command;
use serde_json::Value;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// The shipped domain, relative to a case folder (`tests/bad/NAME/`).
const SHIPPED_DOMAIN: &str = "../../../domains/minitaur.c3";
/// No run may take longer than this: a run that does is killed and the test fails.
const TIMEOUT: Duration = Duration::from_secs(60);

struct Run {
    args: Vec<String>,
    code: i32,
    stdout: String,
    stderr: String,
    elapsed: Duration,
    /// CPU time of the run (user and system), where the platform tells.
    cpu: Option<Duration>,
}

impl Run {
    /// How long the run took: its CPU time if known (the wall-clock time depends on how busy
    /// the machine is), else the wall-clock time.
    fn cost(&self) -> Duration {
        self.cpu.unwrap_or(self.elapsed)
    }

    /// The command line and everything it printed, for a snapshot.
    fn transcript(&self) -> String {
        let mut out = format!("$ c3c {}\nexit code: {}\n", self.args.join(" "), self.code);
        if !self.stdout.is_empty() {
            out.push_str("--- stdout\n");
            out.push_str(&self.stdout);
        }
        if !self.stderr.is_empty() {
            out.push_str("--- stderr\n");
            out.push_str(&self.stderr);
        }
        out
    }
}

/// User and system CPU time of the reaped children of this process, on Linux
/// (`/proc/self/stat`, in clock ticks of 1/100 s).
fn children_cpu() -> Option<Duration> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let fields: Vec<&str> = stat.rsplit_once(')')?.1.split_whitespace().collect();
    let ticks = |i: usize| fields.get(i)?.parse::<u64>().ok();
    // Fields 16 and 17 of the file (cutime, cstime); the split starts at field 3.
    Some(Duration::from_millis((ticks(13)? + ticks(14)?) * 10))
}

/// Runs one at a time, so that the CPU time of the children is that of one run.
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// Runs `c3c ARGS` in `dir` and checks what every run must satisfy: it ends by itself within
/// the timeout with an exit code (not a signal), the code is not 3 (internal error), and
/// nothing reports a panic or a bug.
fn c3c(dir: &Path, args: &[&str]) -> Run {
    let _turn = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let cpu_before = children_cpu();
    let start = Instant::now();
    let out = Command::cargo_bin("c3c")
        .expect("the c3c binary")
        .current_dir(dir)
        .args(args)
        .timeout(TIMEOUT)
        .output()
        .expect("c3c runs");
    let elapsed = start.elapsed();
    let cpu = match (cpu_before, children_cpu()) {
        (Some(a), Some(b)) => Some(b.saturating_sub(a)),
        _ => None,
    };
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    let what = format!("`c3c {}` in {}", args.join(" "), dir.display());
    let Some(code) = out.status.code() else {
        panic!(
            "{what} was killed (signal or {TIMEOUT:?} timeout) after {elapsed:?}\nstderr: {stderr}"
        );
    };
    assert_ne!(code, 3, "{what} reported an internal error:\n{stderr}");
    for text in [&stdout, &stderr] {
        assert!(!text.contains("panicked"), "{what} panicked:\n{text}");
        assert!(
            !text.contains("this is a bug"),
            "{what} reported a bug:\n{text}"
        );
    }
    Run {
        args: args.iter().map(|s| s.to_string()).collect(),
        code,
        stdout,
        stderr,
        elapsed,
        cpu,
    }
}

/// `c3c lint --format json`, parsed and checked against the `c3c-diagnostics/1` shape; with
/// the cost of the run.
fn lint_json(dir: &Path, files: &[&str]) -> (Value, Duration) {
    let mut args = vec!["lint"];
    args.extend_from_slice(files);
    args.extend_from_slice(&["--format", "json"]);
    let run = c3c(dir, &args);
    let doc: Value = serde_json::from_str(&run.stdout)
        .unwrap_or_else(|e| panic!("lint --format json is not JSON ({e}):\n{}", run.stdout));
    assert_eq!(doc["format"], "c3c-diagnostics/1");
    let diags = doc["diagnostics"].as_array().expect("a diagnostics array");
    assert_eq!(
        run.code,
        expected_lint_code(&doc),
        "lint exit code:\n{}",
        run.stdout
    );
    for d in diags {
        let code = d["code"].as_str().expect("a code");
        assert!(
            code.len() == 5 && (code.starts_with('E') || code.starts_with('W')),
            "bad code {code}"
        );
        assert!(
            d["name"].as_str().is_some_and(|n| !n.is_empty()),
            "a name: {d}"
        );
        assert!(
            d["message"].as_str().is_some_and(|m| !m.is_empty()),
            "a message: {d}"
        );
        let severity = d["severity"].as_str().expect("a severity");
        assert!(severity == "error" || severity == "warning");
        if let Some(loc) = d["location"].as_object() {
            assert!(loc["file"].as_str().is_some_and(|f| !f.is_empty()));
            assert!(loc["line"].as_u64().is_some_and(|l| l >= 1));
            assert!(loc["column"].as_u64().is_some_and(|c| c >= 1));
        }
    }
    (doc, run.cost())
}

/// Every diagnostic of the JSON report that has a location appears in the human output as a
/// `--> file:line:col` line, in the same order.
fn assert_locations_shown(human: &str, json: &Value) {
    let shown: Vec<&str> = human
        .lines()
        .filter_map(|l| l.trim_start().strip_prefix("--> "))
        .collect();
    let expected: Vec<String> = json["diagnostics"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|d| d["location"].as_object())
        .map(|l| {
            format!(
                "{}:{}:{}",
                l["file"].as_str().unwrap_or(""),
                l["line"],
                l["column"]
            )
        })
        .collect();
    assert_eq!(
        shown, expected,
        "`--> file:line:col` lines of the human output:\n{human}"
    );
    let headers = human
        .lines()
        .filter(|l| l.starts_with("error[") || l.starts_with("warning["))
        .count();
    assert_eq!(
        headers,
        json["diagnostics"].as_array().map_or(0, Vec::len),
        "one header per diagnostic:\n{human}"
    );
}

fn codes_of(json: &Value) -> BTreeSet<String> {
    json["diagnostics"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|d| d["code"].as_str().map(str::to_string))
        .collect()
}

/// What `lint` must exit with, given its report: 2 if a file cannot be read (E0001: missing, a
/// directory, not UTF-8), 1 if there is an error, else 0 (warnings do not fail the exit code
/// unless denied).
fn expected_lint_code(json: &Value) -> i32 {
    let codes = codes_of(json);
    let errors = json["diagnostics"]
        .as_array()
        .into_iter()
        .flatten()
        .any(|d| d["severity"] == "error");
    if codes.contains("E0001") {
        2
    } else if errors {
        1
    } else {
        0
    }
}

/// What `plan` must exit with, given the lint report: 2 if the files have errors, 1 if they
/// are valid but the goal is provably unreachable (the planner says infeasible), 0 or 1 if
/// there are only warnings (the planner runs).
fn expected_plan_codes(json: &Value) -> &'static [i32] {
    let errors: Vec<&str> = json["diagnostics"]
        .as_array()
        .into_iter()
        .flatten()
        .filter(|d| d["severity"] == "error")
        .filter_map(|d| d["code"].as_str())
        .collect();
    if errors.iter().any(|c| *c != "E0300") {
        &[2]
    } else if !errors.is_empty() {
        &[1]
    } else {
        &[0, 1]
    }
}

/// Lints (and, with a problem, plans) one case in `dir`; snapshots the human output under
/// `name`; returns the codes reported and the cost of the slowest run (see [`Run::cost`]).
fn check_case(
    name: &str,
    dir: &Path,
    domain: &str,
    problem: Option<&str>,
) -> (BTreeSet<String>, Duration) {
    let mut files = vec![domain];
    files.extend(problem);
    let mut args = vec!["lint"];
    args.extend_from_slice(&files);
    let lint = c3c(dir, &args);
    assert!(lint.stdout.ends_with('\n'), "output ends with a newline");
    let (json, json_cost) = lint_json(dir, &files);
    let want = expected_lint_code(&json);
    assert!(
        !codes_of(&json).is_empty(),
        "case `{name}` has no findings:\n{}",
        lint.transcript()
    );
    assert_eq!(
        lint.code,
        want,
        "lint of case `{name}`:\n{}",
        lint.transcript()
    );
    assert_locations_shown(&lint.stdout, &json);
    let mut slowest = lint.cost().max(json_cost);
    insta::assert_snapshot!(format!("lint-{name}"), lint.transcript());
    if let Some(problem) = problem {
        let plan = c3c(dir, &["plan", domain, problem, "--timeout", "20"]);
        slowest = slowest.max(plan.cost());
        let allowed = expected_plan_codes(&json);
        assert!(
            allowed.contains(&plan.code),
            "plan of case `{name}` exited {}, expected one of {allowed:?}:\n{}",
            plan.code,
            plan.transcript()
        );
        if plan.code == 2 {
            // The same diagnostics as lint, on stderr.
            assert!(plan.stdout.is_empty(), "no plan output on input errors");
            assert!(
                plan.stderr.contains("error["),
                "plan reports the errors:\n{}",
                plan.stderr
            );
            insta::assert_snapshot!(format!("plan-{name}"), plan.transcript());
        } else {
            // The planner ran: its statistics vary, its verdict does not.
            let verdict = plan.stdout.lines().next().unwrap_or("");
            let want = if plan.code == 0 {
                ": solved"
            } else {
                ": infeasible"
            };
            assert!(verdict.ends_with(want), "plan of `{name}`: {verdict}");
        }
    }
    (codes_of(&json), slowest)
}

fn corpus_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("bad")
}

/// The case folders of `tests/bad/`, sorted.
fn corpus() -> Vec<(String, PathBuf)> {
    let mut cases: Vec<(String, PathBuf)> = std::fs::read_dir(corpus_dir())
        .expect("tests/bad exists")
        .filter_map(Result::ok)
        .filter(|e| e.path().is_dir())
        .map(|e| (e.file_name().to_string_lossy().into_owned(), e.path()))
        .collect();
    cases.sort();
    cases
}

/// A fresh folder under the system temporary directory, removed when dropped.
struct TempCase(PathBuf);

impl TempCase {
    fn new(name: &str) -> TempCase {
        let dir =
            std::env::temp_dir().join(format!("c3c-bad-inputs-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("create a temporary folder");
        TempCase(dir)
    }
    fn write(&self, file: &str, bytes: impl AsRef<[u8]>) {
        std::fs::write(self.0.join(file), bytes).expect("write a generated case");
    }
}

impl Drop for TempCase {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

#[test]
fn corpus_cases() {
    let cases = corpus();
    assert!(
        cases.len() >= 30,
        "the corpus has {} cases, fewer than 30",
        cases.len()
    );
    let mut seen: BTreeSet<String> = BTreeSet::new();
    let mut times = vec![];
    for (name, dir) in &cases {
        let has_domain = dir.join("domain.c3").is_file();
        let has_problem = dir.join("problem.c3").is_file();
        assert!(
            has_domain || has_problem,
            "case `{name}` has neither domain.c3 nor problem.c3"
        );
        let domain = if has_domain {
            "domain.c3"
        } else {
            SHIPPED_DOMAIN
        };
        let (codes, slowest) = check_case(name, dir, domain, has_problem.then_some("problem.c3"));
        assert!(
            slowest < Duration::from_secs(10),
            "case `{name}` took {slowest:?}"
        );
        seen.extend(codes);
        times.push((slowest, name.clone()));
    }
    times.sort();
    for (t, name) in times.iter().rev().take(5) {
        eprintln!("slowest run: {name} {t:?}");
    }
    // Every lint the corpus is meant to cover is exercised by at least one case.
    let required = [
        ("E0002", "syntax error"),
        ("E0003", "unbalanced parentheses"),
        ("E0005", "malformed form"),
        ("E0006", "unknown keyword"),
        ("E0007", "empty file"),
        ("E0009", "a bad inline allow comment"),
        ("E0010", "a classical PDDL file"),
        ("E0100", "unknown name with a did-you-mean"),
        ("E0101", "wrong arity"),
        ("E0102", "type error"),
        ("E0103", "unknown provider"),
        ("E0104", "duplicate declaration"),
        ("E0105", "problem naming another domain"),
        ("E0106", "uncertifiable certified fact"),
        ("E0107", "continuous parameter without a sampler"),
        ("E0108", "bad effect"),
        ("E0109", "bad world binding"),
        ("E0200", "degenerate polygon"),
        ("E0201", "self-intersecting polygon"),
        ("E0202", "body starting in collision"),
        ("E0203", "body off its support"),
        ("E0204", "bad world entry"),
        ("E0300", "goal unreachable by the relaxed analysis"),
        ("W0001", "sampler output not certified"),
        ("W0002", "unused sampler"),
        ("W0003", "parameter never constrained"),
        ("W0004", "variable never written"),
        ("W0005", "variable never read"),
        ("W0006", "action that can never apply"),
        ("W0007", "unused contract"),
    ];
    for (code, what) in required {
        assert!(
            seen.contains(code),
            "no case of the corpus exercises {code} ({what})"
        );
    }
}

#[test]
fn json_reports_code_name_and_location() {
    let bad = corpus_dir();
    // (case, code, name, file, line, column, text the help must contain)
    let expect = [
        (
            "unknown-variable",
            "E0100",
            "unknown-name",
            "domain.c3",
            25,
            27,
            "did you mean `on`?",
        ),
        (
            "unknown-parameter",
            "E0100",
            "unknown-name",
            "domain.c3",
            32,
            34,
            "did you mean `?from`?",
        ),
        (
            "unknown-provider",
            "E0103",
            "unknown-provider",
            "domain.c3",
            12,
            15,
            "did you mean `motion`?",
        ),
        (
            "wrong-arity-contract",
            "E0101",
            "wrong-arity",
            "domain.c3",
            27,
            23,
            "`reachable` takes",
        ),
        (
            "unknown-goal-object",
            "E0100",
            "unknown-name",
            "problem.c3",
            6,
            6,
            "did you mean `static`?",
        ),
        (
            "problem-other-domain",
            "E0105",
            "domain-mismatch",
            "problem.c3",
            3,
            12,
            "",
        ),
    ];
    for (case, code, name, file, line, column, help) in expect {
        let dir = bad.join(case);
        let domain = if dir.join("domain.c3").is_file() {
            "domain.c3"
        } else {
            SHIPPED_DOMAIN
        };
        let mut files = vec![domain];
        if dir.join("problem.c3").is_file() {
            files.push("problem.c3");
        }
        let (doc, _) = lint_json(&dir, &files);
        let d = &doc["diagnostics"][0];
        assert_eq!(d["code"], code, "{case}: {d}");
        assert_eq!(d["name"], name, "{case}: {d}");
        assert_eq!(d["severity"], "error", "{case}: {d}");
        assert_eq!(d["location"]["file"], file, "{case}: {d}");
        assert_eq!(d["location"]["line"], line, "{case}: {d}");
        assert_eq!(d["location"]["column"], column, "{case}: {d}");
        assert!(
            d["help"].as_str().unwrap_or("").contains(help),
            "{case}: {d}"
        );
        assert!(
            doc["errors"].as_u64().is_some_and(|e| e >= 1),
            "{case}: {doc}"
        );
    }
    // The declaration a wrong call is checked against is a related location.
    let (doc, _) = lint_json(&bad.join("wrong-arity-contract"), &["domain.c3"]);
    let related = &doc["diagnostics"][0]["related"][0];
    assert_eq!(related["line"], 10, "{doc}");
    assert_eq!(related["message"], "`reachable` is declared here");
    // A warning of the domain, found with the problem; the inline-allowed W0002 is left out.
    let (doc, _) = lint_json(
        &bad.join("action-never-applicable"),
        &["domain.c3", "problem.c3"],
    );
    assert_eq!(
        doc["diagnostics"].as_array().map(Vec::len),
        Some(1),
        "{doc}"
    );
    let d = &doc["diagnostics"][0];
    assert_eq!(d["code"], "W0006");
    assert_eq!(d["name"], "action-never-applicable");
    assert_eq!(d["severity"], "warning");
    assert_eq!(d["location"]["file"], "domain.c3");
    assert_eq!(doc["errors"], 0);
    // A warning of the shipped domain's world, seen from a problem folder.
    let (doc, _) = lint_json(
        &bad.join("heading-in-degrees"),
        &[SHIPPED_DOMAIN, "problem.c3"],
    );
    let d = &doc["diagnostics"][0];
    assert_eq!(d["code"], "E0204");
    assert_eq!(d["severity"], "warning");
    assert_eq!(d["location"]["file"], "problem.c3");
    assert!(d["help"].as_str().unwrap_or("").contains("1.5708"), "{doc}");
}

#[test]
fn binary_garbage() {
    let case = TempCase::new("binary-garbage");
    // A plausible start, then bytes that are not UTF-8, NULs and control characters.
    let mut bytes = b"(define (domain garbage)\n  (:requirements :c3)\n  ".to_vec();
    let mut x: u32 = 12345;
    for _ in 0..4096 {
        x = x.wrapping_mul(1_103_515_245).wrapping_add(12345);
        bytes.push((x >> 16) as u8);
    }
    bytes[51] = 0xff;
    case.write("domain.c3", &bytes);
    check_case("binary-garbage", &case.0, "domain.c3", None);
    // The same garbage as a problem (next to a copy of the shipped domain, so that the
    // paths in the snapshot do not depend on where the repository is).
    case.write("problem.c3", &bytes);
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("domains")
        .join("minitaur.c3");
    case.write(
        "minitaur.c3",
        std::fs::read(shipped).expect("the shipped domain"),
    );
    check_case(
        "binary-garbage-problem",
        &case.0,
        "minitaur.c3",
        Some("problem.c3"),
    );
}

#[test]
fn control_characters() {
    let case = TempCase::new("control-characters");
    case.write(
        "domain.c3",
        "(define (domain ctl)\n  (:requirements :c3)\u{1}\u{7}\n  (:types\tcrate - movable))\n",
    );
    check_case("control-characters", &case.0, "domain.c3", None);
}

#[test]
fn nested_parentheses() {
    let case = TempCase::new("nested-parentheses");
    let mut text = String::from("; 10,000 nested lists\n");
    text.push_str(&"(".repeat(10_000));
    text.push_str(&")".repeat(10_000));
    text.push('\n');
    case.write("domain.c3", &text);
    check_case("nested-10000-parentheses", &case.0, "domain.c3", None);
    // Never closed.
    case.write("domain.c3", "(".repeat(10_000));
    check_case("nested-10000-unclosed", &case.0, "domain.c3", None);
}

#[test]
fn long_line() {
    let case = TempCase::new("long-line");
    // A 1 MB line with an unknown character in the middle: the snippet shows a window of it.
    let mut text = String::from("(define (domain long) (:requirements :c3)");
    for i in 0..40_000 {
        text.push_str(&format!(" (:types t{i} - movable)"));
        if i == 20_000 {
            text.push_str(" @");
        }
    }
    text.push_str(")\n");
    case.write("domain.c3", &text);
    let (_, t) = check_case("long-line", &case.0, "domain.c3", None);
    assert!(
        t < Duration::from_secs(10),
        "a run on a 1 MB line took {t:?}"
    );
}

#[test]
fn many_errors() {
    let case = TempCase::new("many-errors");
    // 20,000 forms after the definition: the first hundred are shown, the rest counted.
    let mut text = String::from("(define (domain many) (:requirements :c3))\n");
    for i in 0..20_000 {
        text.push_str(&format!("(stray {i})\n"));
    }
    case.write("domain.c3", &text);
    check_case("many-errors", &case.0, "domain.c3", None);
}

#[test]
fn fifty_megabytes() {
    let case = TempCase::new("fifty-megabytes");
    // The small walking domain with tens of thousands of contracts and actions: 50 MB, valid
    // but for an unknown contract halfway and an unknown provider at the end.
    let mut text = String::with_capacity(51 << 20);
    text.push_str(
        "; 50 MB, generated by tests/bad_inputs.rs\n(define (domain huge)\n  (:requirements :c3)\n  (:variables\n    (pose ?b - (either robot movable)) - pose :world pose\n    (on ?b - (either robot movable)) - body :world support)\n  (:sampler spot :inputs (?r - robot ?s - body) :outputs (?p - pose) :provider placement\n    :certified (fits-0 ?r ?s ?p))\n  (:action jump :parameters (?r - robot ?from - body ?to - body ?p - pose)\n    :sample ((?p (spot ?r ?to)))\n    :requirement (and (= (on ?r) ?from) (fits-0 ?r ?to ?p))\n    :effect (and (assign (on ?r) ?to) (assign (pose ?r) ?p)))\n",
    );
    let mut i = 0;
    while text.len() < 50_000_000 {
        let called = if i == 100_000 {
            format!("fits-{i}x")
        } else {
            format!("fits-{i}")
        };
        text.push_str(&format!(
            "  (:contract fits-{i}\n    :parameters (?b - (either robot movable) ?s - body ?p - pose)\n    :provider within)\n  (:action move-{i}\n    :parameters (?r - robot ?s - body ?p - pose)\n    :sample ((?p (spot ?r ?s)))\n    :requirement (and (= (on ?r) ?s) ({called} ?r ?s ?p))\n    :effect (assign (pose ?r) ?p))\n"
        ));
        i += 1;
    }
    text.push_str("  (:contract last :parameters (?r - robot ?s - body ?a - pose ?b - pose) :provider motoin))\n");
    assert!(text.len() >= 50_000_000);
    case.write("domain.c3", &text);
    drop(text);
    let start = Instant::now();
    let (codes, slowest) = check_case("fifty-megabytes", &case.0, "domain.c3", None);
    eprintln!(
        "50 MB file: two lints (human, JSON) in {:?}, the slower {slowest:?}{}",
        start.elapsed(),
        if children_cpu().is_some() {
            " of CPU"
        } else {
            ""
        }
    );
    assert!(
        codes.contains("E0100") && codes.contains("E0103"),
        "{codes:?}"
    );
    // Not a speed test (speed belongs in benchmarks: about 4 s of CPU on an idle 2-core
    // machine, 10 s when it is loaded): only a guard against a hang.
    assert!(
        slowest < Duration::from_secs(60),
        "a lint of a 50 MB file took {slowest:?}"
    );
}

#[test]
fn unreadable_paths() {
    let case = TempCase::new("unreadable-paths");
    std::fs::create_dir_all(case.0.join("folder.c3")).expect("a folder");
    for (name, args) in [
        ("missing-file", vec!["lint", "missing.c3"]),
        ("directory", vec!["lint", "folder.c3"]),
    ] {
        let run = c3c(&case.0, &args);
        assert_eq!(
            run.code,
            2,
            "a file that cannot be read is an input error:\n{}",
            run.transcript()
        );
        insta::assert_snapshot!(format!("lint-{name}"), run.transcript());
    }
    let run = c3c(&case.0, &["plan", "missing.c3", "folder.c3"]);
    assert_eq!(run.code, 2, "{}", run.transcript());
    insta::assert_snapshot!("plan-missing-files", run.transcript());
}

/// The shipped domain and toy problem, copied into a temporary case (relative paths).
fn toy_case(name: &str) -> TempCase {
    let case = TempCase::new(name);
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for (from, to) in [
        ("domains/minitaur.c3", "minitaur.c3"),
        ("problems/toy.c3", "toy.c3"),
    ] {
        case.write(to, std::fs::read(root.join(from)).expect("a shipped file"));
    }
    case
}

/// Every numeric argument outside its documented range (docs/cli.md, "Argument ranges") is a
/// usage error (exit 2) that names the argument, before any planning: no panic
/// (`--timeout 1e20` overflowed a `Duration`), no wrapped product (`--unknown-random` of
/// `u64::MAX`), no 100,000 threads, no hour-long generation.
#[test]
fn argument_ranges() {
    let case = toy_case("argument-ranges");
    let d = "minitaur.c3";
    let p = "toy.c3";
    let cases: &[(&[&str], &str)] = &[
        (&["plan", d, p, "--timeout", "1e20"], "--timeout"),
        (&["plan", d, p, "--timeout", "0"], "--timeout"),
        (&["plan", d, p, "--timeout", "nan"], "--timeout"),
        (
            &["plan", d, p, "--initial-samples", "100000000"],
            "--initial-samples",
        ),
        (
            &["plan", d, p, "--initial-samples", "0"],
            "--initial-samples",
        ),
        (&["plan", d, p, "--weight=-1"], "--weight"),
        (
            &["run", d, p, "--unknown-random", "18446744073709551615"],
            "--unknown-random",
        ),
        (
            &["run", d, p, "--unknown-random", "100000"],
            "--unknown-random",
        ),
        (&["run", d, p, "--timeout", "1e20"], "--timeout"),
        (&["run", d, p, "--sim-limit", "1e300"], "--sim-limit"),
        (&["run", d, p, "--max-replans", "1000000"], "--max-replans"),
        (&["bench", d, p, "--jobs", "100000"], "--jobs"),
        (&["bench", d, p, "--jobs", "0"], "--jobs"),
        (&["bench", d, p, "--seeds", "100000000000"], "--seeds"),
        (&["bench", "known", "--jobs", "100000"], "--jobs"),
        (&["bench", "known", "--timeout", "1e20"], "--timeout"),
        (
            &["bench", "execute", "--cylinders", "100000"],
            "--cylinders",
        ),
        (
            &["bench", "reactive", "--steps", "1000000000000"],
            "--steps",
        ),
        (&["bench", "conditioning", "--step", "1e-9"], "--step"),
        (&["gen", "known", "--obstacles", "1000"], "--obstacles"),
    ];
    for (args, flag) in cases {
        let run = c3c(&case.0, args);
        assert_eq!(run.code, 2, "{}", run.transcript());
        assert!(
            run.stderr.contains(&format!("'{flag} ")) && run.stderr.contains("must be"),
            "the error names {flag} and its range:\n{}",
            run.transcript()
        );
    }
    let run = c3c(&case.0, &["plan", d, p, "--timeout", "1e20"]);
    insta::assert_snapshot!("args-timeout-1e20", run.transcript());
}

/// `:cost (* 1e308 1e308)` has no finite value: planning stops, unsolved, with a reason that
/// names the action and the range, and the JSON never says `"cost": null`.
#[test]
fn cost_overflow() {
    let case = toy_case("cost-overflow");
    let domain = std::fs::read_to_string(case.0.join("minitaur.c3")).expect("domain");
    // The first action with this effect line is `move`.
    let marked = "    :effect (assign (pose ?r) ?p))\n";
    assert!(
        domain.contains(marked),
        "the move action of the shipped domain"
    );
    case.write(
        "minitaur.c3",
        domain.replacen(
            marked,
            "    :effect (assign (pose ?r) ?p)\n    :cost (* 1e308 1e308))\n",
            1,
        ),
    );
    let run = c3c(
        &case.0,
        &["plan", "minitaur.c3", "toy.c3", "--format", "json"],
    );
    assert_eq!(run.code, 1, "{}", run.transcript());
    let doc: Value = serde_json::from_str(&run.stdout).expect("c3c-plan/1 JSON");
    assert_eq!(doc["status"], "unsolved");
    let reason = doc["reason"].as_str().unwrap_or_default();
    assert!(
        reason.contains("`(* 1e308 1e308)` of `move` is inf") && reason.contains("1e15"),
        "{reason}"
    );
    assert!(!run.stdout.contains("null,\n  \"cost\"") && !run.stdout.contains("\"cost\": null"));
}

/// An action that changes the robot's support with no requirement on where it lands: the
/// search enforces the world invariants the validator checks, so the plan it returns (if any)
/// re-validates; never the internal error "the plan found failed re-validation".
#[test]
fn support_change_without_requirement() {
    let case = toy_case("support-change");
    let domain = std::fs::read_to_string(case.0.join("minitaur.c3")).expect("domain");
    let body = domain.trim_end().strip_suffix(')').expect("a domain form");
    case.write(
        "minitaur.c3",
        format!(
            "{body}\n  (:action hop\n    :parameters (?r - robot ?from - body ?to - body)\n    :requirement (and (= (on ?r) ?from) (= (holding ?r) none))\n    :effect (assign (on ?r) ?to)))\n"
        ),
    );
    for mode in ["global", "local"] {
        let run = c3c(
            &case.0,
            &[
                "plan",
                "minitaur.c3",
                "toy.c3",
                "--contracts",
                mode,
                "--format",
                "json",
                "-o",
                "plan.json",
            ],
        );
        assert!(run.code == 0 || run.code == 1, "{}", run.transcript());
        if run.code == 0 {
            let check = c3c(&case.0, &["validate", "minitaur.c3", "toy.c3", "plan.json"]);
            assert_eq!(check.code, 0, "{}", check.transcript());
        }
    }
}

/// A 20,000-vertex region (validation is a sweep, not all pairs of edges) lints; a 5,000-vertex
/// obstacle is refused with the vertex cap of bodies instead of a freespace that takes minutes
/// and gigabytes. (Bounded by the runs' 60 s guard, not timed.)
#[test]
fn many_vertices() {
    let case = toy_case("many-vertices");
    let toy = std::fs::read_to_string(case.0.join("toy.c3")).expect("toy");
    let ring = |n: usize, c: [f64; 2], r: f64| -> String {
        let pts: Vec<String> = (0..n)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / n as f64;
                let rr = if i % 2 == 0 { r } else { r * 1.01 };
                format!("({:.6} {:.6})", c[0] + rr * a.cos(), c[1] + rr * a.sin())
            })
            .collect();
        format!("({})", pts.join(" "))
    };
    let region = toy.replace(
        "(robot minitaur",
        &format!(
            "(region area :on ground :polygon {})\n    (robot minitaur",
            ring(20_000, [5.0, 3.0], 2.5)
        ),
    );
    case.write("region.c3", region);
    let run = c3c(&case.0, &["lint", "minitaur.c3", "region.c3"]);
    assert_eq!(run.code, 0, "{}", run.transcript());
    let obstacle = toy.replace(
        ":pose (4.5 3.8 0) :box (1.5 1.2)",
        &format!(":polygon {}", ring(5_000, [4.5, 3.8], 0.7)),
    );
    case.write("obstacle.c3", obstacle);
    let run = c3c(&case.0, &["lint", "minitaur.c3", "obstacle.c3"]);
    assert_eq!(run.code, 1, "{}", run.transcript());
    assert!(
        run.stdout
            .contains("`obstacle` has 5000 vertices: the polygon of a surface, static or movable body has at most 256"),
        "{}",
        run.transcript()
    );
}
