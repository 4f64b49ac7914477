//! Every committed fuzz finding (`fuzz/regressions/`, see `fuzz/README.md`) as a regular test:
//! each runs through the real `c3c` binary and must keep the exit-code contract: `lint` exits
//! 0, 1 or 2 and `plan` (small budget) 0, 1 or 2, never 3 (internal error: a checked domain
//! that does not compile, a plan that fails re-validation), never a signal, nothing says
//! `panicked` or `this is a bug`.
//!
//! Layout: `fuzz/regressions/TARGET/NAME.c3` is one input file (a problem of the shipped
//! domain, and also a domain on its own); `fuzz/regressions/TARGET/NAME/domain.c3` with
//! `problem.c3` is a pair (what `render-input` writes for the structure-aware targets).

use assert_cmd::Command;
use std::path::{Path, PathBuf};
use std::time::Duration;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn check(dir: &Path, args: &[&str], allowed: &[i32]) {
    let out = Command::cargo_bin("c3c")
        .expect("the c3c binary")
        .current_dir(dir)
        .args(args)
        .timeout(Duration::from_secs(60))
        .output()
        .expect("c3c runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    let stdout = String::from_utf8_lossy(&out.stdout);
    let code = out.status.code();
    assert!(
        code.is_some_and(|c| allowed.contains(&c)),
        "c3c {} in {} exited {code:?} (allowed {allowed:?}):\n{stdout}\n{stderr}",
        args.join(" "),
        dir.display()
    );
    for bad in ["panicked", "this is a bug", "internal error"] {
        assert!(
            !stderr.contains(bad) && !stdout.contains(bad),
            "c3c {} in {}: {bad}:\n{stderr}",
            args.join(" "),
            dir.display()
        );
    }
}

/// The cases: (folder to run in, domain file, optional problem file).
fn cases() -> Vec<(PathBuf, String, Option<String>)> {
    let shipped = root().join("domains").join("minitaur.c3");
    let shipped = shipped.to_string_lossy().into_owned();
    let mut out = vec![];
    let Ok(targets) = std::fs::read_dir(root().join("fuzz").join("regressions")) else {
        return out;
    };
    let mut targets: Vec<PathBuf> = targets.filter_map(|e| Some(e.ok()?.path())).collect();
    targets.sort();
    for t in targets.into_iter().filter(|t| t.is_dir()) {
        let Ok(entries) = std::fs::read_dir(&t) else {
            continue;
        };
        let mut entries: Vec<PathBuf> = entries.filter_map(|e| Some(e.ok()?.path())).collect();
        entries.sort();
        for e in entries {
            if e.is_dir() && e.join("problem.c3").is_file() {
                let domain = if e.join("domain.c3").is_file() {
                    "domain.c3".to_string()
                } else {
                    shipped.clone()
                };
                out.push((e, domain, Some("problem.c3".to_string())));
            } else if e.is_file() {
                let dir = t.clone();
                let name = e.file_name().map(|n| n.to_string_lossy().into_owned());
                let Some(name) = name else { continue };
                out.push((dir.clone(), name.clone(), None));
                out.push((dir, shipped.clone(), Some(name)));
            }
        }
    }
    out
}

#[test]
fn committed_fuzz_findings_keep_the_exit_code_contract() {
    let cases = cases();
    assert!(
        cases.len() >= 4,
        "fuzz/regressions/ has the committed findings"
    );
    for (dir, domain, problem) in &cases {
        let mut lint = vec!["lint", domain.as_str()];
        lint.extend(problem.as_deref());
        check(dir, &lint, &[0, 1, 2]);
        if let Some(p) = problem {
            check(
                dir,
                &[
                    "plan",
                    domain,
                    p,
                    "--timeout",
                    "10",
                    "--max-samples",
                    "5000",
                ],
                &[0, 1, 2],
            );
        }
    }
}
