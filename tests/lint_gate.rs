//! `c3c lint` as a CI gate (docs/lints.md): no findings on any shipped or generated
//! domain/problem pair; the three suppression forms (`--allow`/`--deny`, an inline
//! `; c3c: allow(...)` comment, `c3c.toml`), their mistakes located; `--list` without a file.

mod support;
use support::run;

use c3c::driver;
use std::path::{Path, PathBuf};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

struct Run {
    code: Option<i32>,
    stdout: String,
}

fn c3c(args: &[&str]) -> Run {
    let out = run::c3c_output(args);
    Run {
        code: out.status.code(),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
    }
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("lint-gate-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn s(p: &Path) -> &str {
    p.to_str().expect("UTF-8 path")
}

/// Every diagnostic of lint on a pair, as `CODE message` lines.
fn findings(name: &str, problem: &str) -> Vec<String> {
    let domain = std::fs::read_to_string(root().join("domains/minitaur.c3")).expect("domain");
    let mut loaded = driver::load_text(("minitaur.c3", &domain), Some((name, problem)));
    if let Ok(inst) = loaded.instance() {
        loaded.diagnostics.extend(driver::instance_lints(&inst));
    }
    loaded
        .diagnostics
        .iter()
        .map(|d| format!("{} {}", d.code.code, d.message))
        .collect()
}

#[test]
fn every_shipped_pair_lints_with_no_findings_and_exit_0() {
    let mut n = 0;
    for e in std::fs::read_dir(root().join("problems")).expect("problems/") {
        let path = e.expect("entry").path();
        if path.extension().and_then(|x| x.to_str()) != Some("c3") {
            continue;
        }
        let text = std::fs::read_to_string(&path).expect("problem");
        assert_eq!(findings(s(&path), &text), Vec::<String>::new(), "{path:?}");
        let r = c3c(&[
            "lint",
            s(&root().join("domains/minitaur.c3")),
            s(&path),
            "--deny",
            "warnings",
        ]);
        assert_eq!(r.code, Some(0), "{path:?}:\n{}", r.stdout);
        assert_eq!(r.stdout, "no findings\n");
        n += 1;
    }
    assert!(n >= 6, "{n} shipped problems");
}

#[test]
fn every_generated_problem_lints_with_no_findings() {
    let mut problems = vec![("unknown".to_string(), c3c::scenarios::unknown_environment())];
    for doors in [1, 3, 5] {
        for objects in [0, 3, 7] {
            for seed in [0, 1] {
                let text = c3c::scenarios::doorways(doors, objects, seed).expect("doorways");
                problems.push((format!("doorways {doors} {objects} {seed}"), text));
            }
        }
    }
    for obstacles in [0, 5, 10, 20, 50, 100] {
        for seed in [0, 1] {
            let text = c3c::scenarios::known_world(obstacles, seed).expect("known scenario");
            problems.push((format!("known {obstacles} {seed}"), text));
        }
    }
    for (rooms, movables) in [(Some(2), 0), (Some(2), 6), (None, 50), (None, 100)] {
        for seed in [0, 1] {
            let text = c3c::scenarios::namo(rooms, movables, seed).expect("namo scenario");
            problems.push((format!("namo {rooms:?} {movables} {seed}"), text));
        }
    }
    for (name, text) in &problems {
        assert_eq!(findings(name, text), Vec::<String>::new(), "gen {name}");
    }
}

/// A domain with a warning-only problem: `dash` needs a `target` nothing assigns (W0006), the
/// sampler `spare` is unused (W0002).
const DOMAIN: &str = "(define (domain walk)
  (:variables
    (pose ?b - robot) - pose :world pose
    (on ?b - robot) - body   :world support
    (target ?r - robot) - (either region none))
  (:contract fits  :parameters (?r - robot ?s - body ?p - pose) :provider within)
  (:contract reach :parameters (?r - robot ?s - body ?a - pose ?b - pose) :provider motion)
  (:sampler spot :inputs (?r - robot ?s - body) :outputs (?p - pose)
    :provider placement :certified (fits ?r ?s ?p))
  (:sampler spare :inputs (?r - robot ?s - body) :outputs (?p - pose)
    :provider placement :certified (fits ?r ?s ?p))
  (:action move
    :parameters (?r - robot ?s - body ?p - pose)
    :sample ((?p (spot ?r ?s)))
    :requirement (and (= (on ?r) ?s) (reach ?r ?s (pose ?r) ?p))
    :effect (assign (pose ?r) ?p))
  (:action dash
    :parameters (?r - robot ?s - body ?g - region ?p - pose)
    :sample ((?p (spot ?r ?s)))
    :requirement (and (= (on ?r) ?s) (= (target ?r) ?g) (reach ?r ?s (pose ?r) ?p))
    :effect (and (assign (pose ?r) ?p) (assign (target ?r) none))))
";

const PROBLEM: &str = "(define (problem go)
  (:domain walk)
  (:world
    (surface ground :box (10 10))
    (region there :on ground :polygon ((3 3) (4 3) (4 4) (3 4)))
    (robot r1 :on ground :pose (0 0 0) :radius 0.25 :max-jump-height 1 :max-jump-distance 1.5))
  (:init (= (target r1) none))
  (:goal (= (on r1) ground)))
";

/// The headers (`warning[W0006]: ...` up to the colon) of a human report.
fn headers(out: &str) -> Vec<&str> {
    out.lines()
        .filter(|l| l.starts_with("error[") || l.starts_with("warning["))
        .map(|l| l.split(':').next().unwrap_or(l))
        .collect()
}

fn case(name: &str, domain: &str, toml: Option<&str>) -> PathBuf {
    let dir = temp_dir(name);
    std::fs::write(dir.join("d.c3"), domain).expect("write");
    std::fs::write(dir.join("p.c3"), PROBLEM).expect("write");
    if let Some(t) = toml {
        std::fs::write(dir.join("c3c.toml"), t).expect("write");
    }
    dir
}

fn lint(dir: &Path, extra: &[&str]) -> Run {
    let d = dir.join("d.c3");
    let p = dir.join("p.c3");
    let mut args = vec!["lint", s(&d), s(&p)];
    args.extend_from_slice(extra);
    c3c(&args)
}

#[test]
fn warnings_pass_unless_denied_and_flags_allow_or_deny_them() {
    let dir = case("flags", DOMAIN, None);
    let r = lint(&dir, &[]);
    assert_eq!(r.code, Some(0), "{}", r.stdout);
    assert_eq!(headers(&r.stdout), ["warning[W0002]", "warning[W0006]"]);
    assert!(r
        .stdout
        .contains("dash(r1, ground, there) needs (= (target r1) there)"));
    let r = lint(&dir, &["--deny", "warnings"]);
    assert_eq!(r.code, Some(1));
    assert_eq!(headers(&r.stdout), ["error[W0002]", "error[W0006]"]);
    assert!(r
        .stdout
        .contains("a warning made an error by `--deny warnings`"));
    let r = lint(
        &dir,
        &[
            "--deny",
            "warnings",
            "--allow",
            "W0002",
            "--allow",
            "action-never-applicable",
        ],
    );
    assert_eq!((r.code, r.stdout.as_str()), (Some(0), "no findings\n"));
    let r = lint(&dir, &["--deny", "W0006"]);
    assert_eq!(r.code, Some(1));
    assert_eq!(headers(&r.stdout), ["warning[W0002]", "error[W0006]"]);
}

#[test]
fn bad_flags_are_diagnostics_with_a_did_you_mean_and_exit_2() {
    let dir = case("bad-flags", DOMAIN, None);
    let r = lint(
        &dir,
        &["--allow", "W0066", "--allow", "E0300", "--deny", "warnigns"],
    );
    assert_eq!(r.code, Some(2), "{}", r.stdout);
    assert!(r.stdout.contains("error[E0009]: `--allow W0066`: unknown lint code or name `W0066`\n  = help: did you mean `W0006`?"), "{}", r.stdout);
    assert!(r.stdout.contains("error[E0009]: `--allow E0300`: `E0300` is an error (E0300 unreachable-goal): errors cannot be allowed"), "{}", r.stdout);
    assert!(
        r.stdout.contains("did you mean `warnings`?"),
        "{}",
        r.stdout
    );
}

#[test]
fn an_inline_comment_allows_a_warning_on_its_declaration() {
    // At the end of the declaration's first line, and alone on the line before it.
    let domain = DOMAIN
        .replace(
            "(:sampler spare :inputs (?r - robot ?s - body) :outputs (?p - pose)",
            "(:sampler spare :inputs (?r - robot ?s - body) :outputs (?p - pose) ; c3c: allow(W0002)",
        )
        .replace(
            "  (:action dash\n",
            "  ; c3c: allow(action-never-applicable)\n  (:action dash\n",
        );
    let dir = case("inline", &domain, None);
    let r = lint(&dir, &["--deny", "warnings"]);
    assert_eq!((r.code, r.stdout.as_str()), (Some(0), "no findings\n"));
    // On another declaration, it allows nothing here.
    let domain = DOMAIN.replace(
        "  (:action move\n",
        "  (:action move ; c3c: allow(W0002, W0006)\n",
    );
    let dir = case("inline-elsewhere", &domain, None);
    let r = lint(&dir, &[]);
    assert_eq!(headers(&r.stdout), ["warning[W0002]", "warning[W0006]"]);
    // Unknown codes and errors are located in the comment.
    let domain = DOMAIN.replace(
        "  (:action move\n",
        "  (:action move ; c3c: allow(W0060, E0105)\n",
    );
    let dir = case("inline-bad", &domain, None);
    let r = lint(&dir, &[]);
    assert_eq!(r.code, Some(1));
    assert!(
        r.stdout
            .contains("error[E0009]: unknown lint code or name `W0060`\n  --> "),
        "{}",
        r.stdout
    );
    assert!(r.stdout.contains("d.c3:12:30"), "{}", r.stdout);
    assert!(
        r.stdout.contains("errors cannot be allowed"),
        "{}",
        r.stdout
    );
}

#[test]
fn the_project_file_sets_defaults_that_flags_override() {
    let toml = "[lint]\nallow = [\"W0002\"]\ndeny = [\"warnings\"]\n";
    let dir = case("toml", DOMAIN, Some(toml));
    let r = lint(&dir, &[]);
    assert_eq!(r.code, Some(1), "{}", r.stdout);
    assert_eq!(headers(&r.stdout), ["error[W0006]"]);
    assert!(r
        .stdout
        .contains("made an error by `deny = [\"warnings\"]` in `c3c.toml`"));
    let r = lint(&dir, &["--allow", "W0006"]);
    assert_eq!((r.code, r.stdout.as_str()), (Some(0), "no findings\n"));
    let r = lint(&dir, &["--no-config"]);
    assert_eq!(r.code, Some(0));
    assert_eq!(headers(&r.stdout), ["warning[W0002]", "warning[W0006]"]);
    // Found from a subfolder of the domain's folder's parent chain.
    let sub = dir.join("sub");
    std::fs::create_dir_all(&sub).expect("mkdir");
    std::fs::write(sub.join("d.c3"), DOMAIN).expect("write");
    std::fs::write(sub.join("p.c3"), PROBLEM).expect("write");
    let r = lint(&sub, &[]);
    assert_eq!(headers(&r.stdout), ["error[W0006]"]);
    // Mistakes in it are located.
    let dir = case(
        "toml-bad",
        DOMAIN,
        Some("[lint]\nallow = [\"W002\"]\nalow = []\n"),
    );
    let r = lint(&dir, &[]);
    assert_eq!(r.code, Some(1), "{}", r.stdout);
    assert!(r.stdout.contains("error[E0009]"), "{}", r.stdout);
    assert!(r.stdout.contains("c3c.toml:3:1"), "{}", r.stdout);
    let dir = case(
        "toml-bad-code",
        DOMAIN,
        Some("[lint]\nallow = [\"W002\"]\n"),
    );
    let r = lint(&dir, &[]);
    assert!(r.stdout.contains("c3c.toml:2:10"), "{}", r.stdout);
    assert!(r.stdout.contains("did you mean `W0002`?"), "{}", r.stdout);
}

#[test]
fn list_needs_no_file() {
    let r = c3c(&["lint", "--list"]);
    assert_eq!(r.code, Some(0));
    assert!(r
        .stdout
        .lines()
        .any(|l| l.starts_with("E0009  bad-lint-setting")));
    assert!(r
        .stdout
        .lines()
        .any(|l| l.starts_with("W0006  action-never-applicable")));
}
