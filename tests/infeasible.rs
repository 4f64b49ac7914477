//! Proofs of "no plan" before and during search (`docs/infeasibility.md`): the problems under
//! `tests/infeasible/` are answered `infeasible` in both contract modes with the reason of the
//! snapshot (those marked `; decided during search` only by the proof refined with what the
//! search learned), and no feasible problem (shipped, fixtures, generated) is ever called
//! infeasible, before search or during it.

use c3c::compile::Instance;
use c3c::contracts::Mode;
use c3c::planning::{Options, Status};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The domain a problem names in a `; domain: FILE` line (relative to the problem), or the
/// shipped Minitaur domain.
fn domain_of(problem: &Path, text: &str) -> (String, String) {
    match text.lines().find_map(|l| l.strip_prefix("; domain: ")) {
        Some(file) => {
            let p = problem.parent().unwrap_or(Path::new(".")).join(file.trim());
            (file.trim().to_string(), read(&p))
        }
        None => (
            "domains/minitaur.c3".into(),
            read(&root().join("domains/minitaur.c3")),
        ),
    }
}

fn compile(domain: (&str, &str), problem: (&str, &str)) -> Instance {
    let loaded = c3c::driver::load_text(domain, Some(problem));
    assert!(
        !loaded.has_errors(),
        "{}: {}",
        problem.0,
        c3c::diagnostics::render_human(&loaded.diagnostics, &loaded.sources, false)
    );
    loaded
        .instance()
        .unwrap_or_else(|e| panic!("{}: {e}", problem.0))
}

fn problems_in(dir: &Path) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "c3"))
        .collect();
    out.sort();
    out
}

#[test]
fn infeasible_problems_are_proved_in_both_modes() {
    let dir = root().join("tests/infeasible");
    let problems = problems_in(&dir);
    assert!(problems.len() >= 15, "{} problems", problems.len());
    let mut report = String::new();
    for path in problems {
        let text = read(&path);
        let name = path
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or("?")
            .to_string();
        let (dname, dtext) = domain_of(&path, &text);
        let inst = compile((&dname, &dtext), (&name, &text));
        // Problems the proof before search cannot decide, and the proof refined with what the
        // search learned does.
        let during = text.lines().any(|l| l == "; decided during search");
        if during {
            assert!(
                c3c::proofs::before_search(&inst).is_none(),
                "{name}: decided before search"
            );
        }
        let mut reasons = vec![];
        for mode in [Mode::Global, Mode::Local] {
            let opts = Options {
                mode,
                // (A search that learns must draw some samples first.)
                max_samples: Some(if during { 2000 } else { 200 }),
                ..Options::default()
            };
            let (outcome, errors) = c3c::driver::plan(&inst, &opts);
            assert!(errors.is_empty(), "{name}: {errors:?}");
            assert_eq!(
                outcome.status,
                Status::Infeasible,
                "{name} ({mode:?}): {:?}",
                outcome.reason
            );
            if during {
                // Decided during search: something was expanded, and no sample cap was hit.
                assert!(outcome.stats.node_expansions > 0, "{name}");
                assert!(outcome.explanation.is_none(), "{name}");
            } else {
                // Decided before search: nothing was expanded.
                assert_eq!(outcome.stats.node_expansions, 0, "{name}");
            }
            let proof = outcome
                .proof
                .clone()
                .unwrap_or_else(|| panic!("{name}: no proof"));
            assert_eq!(proof.modes.len(), 2, "{name}: a proof holds in both modes");
            reasons.push((proof, outcome.reason.unwrap_or_default()));
        }
        assert_eq!(
            reasons[0], reasons[1],
            "{name}: the reason is mode-independent"
        );
        let (proof, reason) = &reasons[0];
        report.push_str(&format!(
            "{name}: {:?}{} about {} (contracts {})\n  {}\n",
            proof.kind,
            if during { " (during search)" } else { "" },
            proof.subject,
            proof.contracts.join(", "),
            reason.replace('\n', "\n  ")
        ));
    }
    insta::assert_snapshot!("infeasible_reasons", report);
}

/// Every feasible problem we have: the shipped ones, the fixtures that plan, and generated ones.
fn feasible_problems() -> Vec<(String, String, String)> {
    let minitaur = read(&root().join("domains/minitaur.c3"));
    let mut out = vec![];
    for p in problems_in(&root().join("problems")) {
        out.push((p.display().to_string(), minitaur.clone(), read(&p)));
    }
    // Fixtures whose plan is expected to be solved (their `cmd` plans with exit 0).
    for entry in problems_in_fixtures() {
        out.push(entry);
    }
    out.push((
        "tests/problems/gap.c3".into(),
        read(&root().join("tests/domains/minitaur-jump-across.c3")),
        read(&root().join("tests/problems/gap.c3")),
    ));
    for obstacles in [0, 3, 6, 10] {
        for seed in 0..3 {
            let text = c3c::scenarios::known_attempt(obstacles, seed, 0);
            out.push((format!("known-{obstacles}-{seed}"), minitaur.clone(), text));
        }
    }
    for doors in [1, 3, 5] {
        for objects in [0, 2, 4] {
            for seed in 0..2 {
                if let Ok(text) = c3c::scenarios::doorways(doors, objects, seed) {
                    out.push((
                        format!("doorways-{doors}-{objects}-{seed}"),
                        minitaur.clone(),
                        text,
                    ));
                }
            }
        }
    }
    out
}

fn problems_in_fixtures() -> Vec<(String, String, String)> {
    let mut out = vec![];
    let dir = root().join("tests/fixtures");
    let mut cases: Vec<PathBuf> = std::fs::read_dir(&dir)
        .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    cases.sort();
    for case in cases {
        let (cmd, problem) = (case.join("cmd"), case.join("problem.c3"));
        if !problem.exists() || !cmd.exists() {
            continue;
        }
        let cmd = read(&cmd);
        let solved = cmd.lines().any(|l| l.starts_with("0 plan"));
        if !solved {
            continue;
        }
        let domain = cmd
            .lines()
            .find_map(|l| l.strip_prefix("domain "))
            .map(|d| read(&root().join(d.trim())))
            .unwrap_or_else(|| read(&root().join("domains/minitaur.c3")));
        out.push((problem.display().to_string(), domain, read(&problem)));
    }
    out
}

#[test]
fn no_feasible_problem_is_proved_infeasible() {
    let all = feasible_problems();
    assert!(all.len() > 40, "{} problems", all.len());
    for (name, domain, problem) in &all {
        let inst = compile(("domain.c3", domain), (name, problem));
        if let Some(o) = c3c::proofs::before_search(&inst) {
            panic!("{name} was proved infeasible: {:?}", o.reason);
        }
        // During search: the refinement with the most a search can hand it (no movable body
        // ever held) proves nothing either, so no search of these problems can end infeasible.
        let movables: Vec<usize> = (0..inst.problem.world.bodies.len())
            .filter(|b| inst.problem.world.bodies[*b].role == c3c::model::world::Role::Movable)
            .collect();
        let refined = c3c::proofs::prove_within(&inst, &movables, c3c::compile::Deadline::none());
        if let Some(o) = refined {
            panic!("{name} was proved infeasible during search: {:?}", o.reason);
        }
    }
}

#[test]
fn near_misses_still_plan() {
    // Just wide enough for the exact disk (0.505 m for 0.5 m): the local sweeps can pass, so no
    // proof may say otherwise; and the kerb the newcomer's Minitaur can jump.
    for (name, text) in [("doorway-gap-0505", DOORWAY_0505), ("jump-kerb", JUMP_KERB)] {
        let domain = read(&root().join("domains/minitaur.c3"));
        let inst = compile(("domain.c3", &domain), (name, text));
        assert!(c3c::proofs::before_search(&inst).is_none(), "{name}");
    }
    let domain = read(&root().join("domains/minitaur.c3"));
    // The kerb, and a 3 m wall with a way around its end (no flight may cross it, but the
    // ledge behind it is reached by walking around, then one jump): both plan, in both modes.
    for (name, text) in [("jump-kerb", JUMP_KERB), ("wall-detour", WALL_DETOUR)] {
        let inst = compile(("domain.c3", &domain), (name, text));
        assert!(c3c::proofs::before_search(&inst).is_none(), "{name}");
        for mode in [Mode::Global, Mode::Local] {
            let opts = Options {
                mode,
                max_samples: Some(4000),
                ..Options::default()
            };
            let (o, errors) = c3c::driver::plan(&inst, &opts);
            assert!(errors.is_empty(), "{name} ({mode:?}): {errors:?}");
            assert_eq!(
                o.status,
                Status::Solved,
                "{name} ({mode:?}): {:?}",
                o.reason
            );
        }
    }
}

const WALL_DETOUR: &str = "(define (problem wall-detour)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (8 0) (8 6) (0 6)))
    (static wall :on ground :z 3 :pose (4 2 0) :box (0.3 4))
    (static ledge :on ground :z 0.8 :pose (4.9 1.5 0) :box (1 1))
    (robot minitaur :on ground :pose (3.3 1.5 0) :radius 0.25
           :max-jump-height 1 :max-jump-distance 1.5))
  (:goal (= (on minitaur) ledge)))";

const DOORWAY_0505: &str = "(define (problem doorway-gap-0505)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (10 0) (10 4) (0 4)))
    (static wall-south :on ground :z 1 :pose (5 0.87375 0) :box (0.2 1.7475))
    (static wall-north :on ground :z 1 :pose (5 3.12625 0) :box (0.2 1.7475))
    (region east-room :on ground :polygon ((7 1) (9 1) (9 3) (7 3)))
    (robot minitaur :on ground :pose (2 2 0) :radius 0.25
           :max-jump-height 0.5 :max-jump-distance 1.5))
  (:goal (in-region minitaur (pose minitaur) east-room)))";

const JUMP_KERB: &str = "(define (problem jump-kerb)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (8 0) (8 4) (0 4)))
    (static wall :on ground :z 0.2 :pose (5.4 2 0) :box (0.2 4))
    (static ledge :on ground :z 0.5 :pose (7 2 0) :box (2 4))
    (robot minitaur :on ground :pose (1 2 0) :radius 0.25
           :max-jump-height 1 :max-jump-distance 1.5))
  (:goal (= (on minitaur) ledge)))";
