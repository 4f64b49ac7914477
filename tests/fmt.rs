//! `c3c fmt`: idempotent and meaning-preserving on every `.c3` file of the repository and on
//! generated problems (the formatted file checks to the same model, with the same diagnostics,
//! and compiles to the same instance), and `--check` exits 1 with a diff.

mod support;

use c3c::driver::{self, Loaded};
use c3c::syntax::format::{format, same_trees};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn c3_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    entries.sort();
    for e in entries {
        if e.is_dir() {
            c3_files(&e, out);
        } else if e.extension().is_some_and(|x| x == "c3") {
            out.push(e);
        }
    }
}

fn repository_files() -> Vec<PathBuf> {
    let mut out = vec![];
    for d in ["domains", "problems", "tests"] {
        c3_files(&root().join(d), &mut out);
    }
    out
}

/// Debug text with every span removed (formatting moves spans, nothing else), and the type
/// table's name index (a hash map, printed in no fixed order; it is derived from the names).
fn without_spans(s: &str) -> String {
    let mut out = String::new();
    let mut rest = s;
    while let Some(at) = rest.find("index: {") {
        out.push_str(&rest[..at]);
        let after = &rest[at..];
        rest = &after[after.find('}').map_or(after.len(), |e| e + 1)..];
    }
    out.push_str(rest);
    let s = std::mem::take(&mut out);
    let mut rest = s.as_str();
    while let Some(at) = rest.find("Span { file: ") {
        out.push_str(&rest[..at]);
        let after = &rest[at..];
        let end = after.find('}').map_or(after.len(), |e| e + 1);
        out.push_str("Span");
        rest = &after[end..];
    }
    out.push_str(rest);
    out
}

/// What a domain and a problem mean: the diagnostics (code and message), the checked model
/// and, when it compiles, the instance's ground actions, pruned groundings and initial state.
fn meaning(l: &Loaded) -> String {
    let mut s = String::new();
    for d in &l.diagnostics {
        s.push_str(&format!("{} {}\n", d.code.code, d.message));
    }
    s.push_str(&without_spans(&format!(
        "{:?}\n{:?}\n",
        l.domain, l.problem
    )));
    if let Ok(inst) = l.instance() {
        s.push_str(&without_spans(&format!(
            "{:?}\n{:?}\n{:?}\n",
            inst.actions,
            inst.pruned(),
            inst.init
        )));
        for d in driver::instance_lints(&inst) {
            s.push_str(&format!("{} {}\n", d.code.code, d.message));
        }
    }
    s
}

/// Asserts two meanings equal, showing where they first differ.
fn same_meaning(a: &str, b: &str, what: &str) {
    if a == b {
        return;
    }
    let at = a.chars().zip(b.chars()).take_while(|(x, y)| x == y).count();
    let show = |s: &str| {
        s.chars()
            .skip(at.saturating_sub(200))
            .take(400)
            .collect::<String>()
    };
    panic!(
        "{what}: the meaning changed at character {at}:\n{}\n---\n{}",
        show(a),
        show(b)
    );
}

fn formatted(text: &str) -> String {
    format(0, text).unwrap_or_else(|d| panic!("format failed: {}", d.message))
}

#[test]
fn formatting_is_idempotent_and_keeps_the_tree_on_every_repository_file() {
    let files = repository_files();
    assert!(files.len() > 50, "found only {} .c3 files", files.len());
    let mut formatted_count = 0;
    for f in &files {
        let text = std::fs::read_to_string(f).expect("readable");
        let Ok(before) = c3c::syntax::sexp::parse(0, &text) else {
            // The syntax-error corpus: fmt refuses it with the parse error.
            assert!(format(0, &text).is_err(), "{}", f.display());
            continue;
        };
        let once = formatted(&text);
        let twice = formatted(&once);
        assert_eq!(once, twice, "not idempotent: {}", f.display());
        let after = c3c::syntax::sexp::parse(0, &once).expect("formatted text parses");
        assert!(same_trees(&before, &after), "tree changed: {}", f.display());
        // Every comment is kept, in order.
        let comments = |t: &str| -> Vec<String> {
            t.lines()
                .filter_map(|l| l.find(';').map(|i| l[i..].trim_end().to_string()))
                .collect()
        };
        assert_eq!(
            comments(&text),
            comments(&once),
            "comments changed: {}",
            f.display()
        );
        assert!(once.lines().all(|l| l == l.trim_end()), "{}", f.display());
        formatted_count += 1;
    }
    assert!(formatted_count > 50);
}

/// The domain a repository problem is checked with: `domain.c3` next to it, else the domain
/// of that name in `domains/` or `tests/domains/`.
fn domain_for(problem: &Path, text: &str) -> Option<PathBuf> {
    let local = problem.with_file_name("domain.c3");
    if local.is_file() && local != problem {
        return Some(local);
    }
    let at = text.find("(:domain")?;
    let name: String = text[at + 8..]
        .trim_start()
        .chars()
        .take_while(|c| !c.is_whitespace() && *c != ')')
        .collect();
    ["domains", "tests/domains"]
        .iter()
        .map(|d| root().join(d).join(format!("{name}.c3")))
        .find(|p| p.is_file())
}

#[test]
fn formatting_keeps_the_meaning_of_every_domain_and_problem_pair() {
    let mut pairs = 0;
    let mut compiled = 0;
    for f in repository_files() {
        let text = std::fs::read_to_string(&f).expect("readable");
        if format(0, &text).is_err() || !text.contains("(problem ") {
            continue;
        }
        let Some(dpath) = domain_for(&f, &text) else {
            continue;
        };
        let dtext = std::fs::read_to_string(&dpath).expect("readable");
        if format(0, &dtext).is_err() {
            continue;
        }
        let before = driver::load_text(("d.c3", &dtext), Some(("p.c3", &text)));
        let after = driver::load_text(
            ("d.c3", &formatted(&dtext)),
            Some(("p.c3", &formatted(&text))),
        );
        same_meaning(
            &meaning(&before),
            &meaning(&after),
            &f.display().to_string(),
        );
        pairs += 1;
        compiled += usize::from(before.instance().is_ok());
    }
    assert!(pairs >= 30, "only {pairs} pairs");
    assert!(compiled >= 10, "only {compiled} pairs compile");
}

#[test]
fn formatting_keeps_the_meaning_of_generated_problems() {
    let domain = c3c::MINITAUR_DOMAIN;
    let mut problems = vec![];
    for seed in 0..3 {
        problems.push(c3c::scenarios::known_environment(12, seed));
        if let Ok(p) = c3c::scenarios::doorways(3, 3, seed) {
            problems.push(p);
        }
    }
    for p in &problems {
        let once = formatted(p);
        assert_eq!(formatted(&once), once);
        let before = driver::load_text(("d.c3", domain), Some(("p.c3", p)));
        let after = driver::load_text(("d.c3", &formatted(domain)), Some(("p.c3", &once)));
        assert!(before.instance().is_ok(), "a generated problem compiles");
        same_meaning(&meaning(&before), &meaning(&after), "a generated problem");
    }
}

#[test]
fn check_exits_1_with_a_diff_and_fmt_writes_the_formatted_file() {
    let dir = std::env::temp_dir().join(format!("c3c-fmt-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let file = dir.join("p.c3");
    let messy = "(define (problem p) (:domain minitaur)\n(:world (surface ground :z 0 :box (4 4))) ; the floor\n   (:goal (= (on minitaur) ground)))\n";
    std::fs::write(&file, messy).expect("write");
    let out = support::run::c3c_output(&["fmt", "--check", file.to_str().unwrap_or_default()]);
    assert_eq!(out.status.code(), Some(1));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("+++ ") && stdout.contains("-   (:goal (= (on minitaur) ground)))"),
        "{stdout}"
    );
    assert_eq!(
        std::fs::read_to_string(&file).expect("read"),
        messy,
        "--check writes nothing"
    );
    let out = support::run::c3c_output(&["fmt", file.to_str().unwrap_or_default()]);
    assert_eq!(out.status.code(), Some(0));
    let text = std::fs::read_to_string(&file).expect("read");
    assert_eq!(
        text,
        "(define (problem p)\n  (:domain minitaur)\n  (:world (surface ground :z 0 :box (4 4))) ; the floor\n  (:goal (= (on minitaur) ground)))\n"
    );
    let out = support::run::c3c_output(&["fmt", "--check", file.to_str().unwrap_or_default()]);
    assert_eq!(out.status.code(), Some(0));
    // A file that does not parse: exit 2 with the parse error, the file untouched.
    std::fs::write(&file, "(define (problem p)").expect("write");
    let out = support::run::c3c_output(&["fmt", file.to_str().unwrap_or_default()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("E0003"));
    let _ = std::fs::remove_dir_all(&dir);
}
