//! Library-level tests of the pipeline: declaration order, relaxed analysis, determinism,
//! certified facts and conservative shapes.

use c3c::compile::Instance;
use c3c::contracts::Mode;
use c3c::planning::{Options, Status};
use std::path::Path;

fn compile(domain: &str, problem: &str) -> Instance {
    let loaded = c3c::driver::load_text(("domain.c3", domain), Some(("problem.c3", problem)));
    assert!(
        !loaded.has_errors(),
        "{}",
        c3c::diagnostics::render_human(&loaded.diagnostics, &loaded.sources, false)
    );
    c3c::builtins::compile(loaded.domain.unwrap(), loaded.problem.unwrap()).unwrap()
}

fn shipped(name: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(name)).unwrap()
}

fn plan_steps(inst: &Instance, mode: Mode, seed: u64) -> (Status, Vec<String>, u64) {
    let opts = Options {
        mode,
        seed,
        ..Options::default()
    };
    let (o, errors) = c3c::driver::plan(inst, &opts);
    assert!(errors.is_empty(), "{errors:?}");
    let steps = o
        .steps
        .iter()
        .map(|s| {
            let ga = &inst.actions[s.action];
            let args: Vec<String> = s.params.iter().map(|v| inst.value_text(v)).collect();
            format!("{} {}", inst.domain.actions[ga.action].name, args.join(" "))
        })
        .collect();
    (o.status, steps, o.stats.node_expansions)
}

/// Reverses the order of the top-level sections of a `(define ...)` form, keeping the header.
fn reverse_sections(text: &str) -> String {
    let body_start = text.find("(define").unwrap();
    let src = &text[body_start..];
    // Split the sections of the define: track depth, collect depth-1 forms.
    let bytes = src.as_bytes();
    let (mut depth, mut start, mut forms) = (0i32, None, vec![]);
    let mut in_comment = false;
    for (i, b) in bytes.iter().enumerate() {
        if in_comment {
            in_comment = *b != b'\n';
            continue;
        }
        match b {
            b';' => in_comment = true,
            b'(' => {
                depth += 1;
                if depth == 2 {
                    start = Some(i);
                }
            }
            b')' => {
                if depth == 2 {
                    forms.push(&src[start.unwrap()..=i]);
                }
                depth -= 1;
            }
            _ => {}
        }
    }
    let (header, sections) = forms.split_first().unwrap();
    let mut out = format!("(define {header}\n");
    for s in sections.iter().rev() {
        out.push_str(s);
        out.push('\n');
    }
    out.push(')');
    out
}

#[test]
fn declaration_order_does_not_matter() {
    let domain = shipped("domains/minitaur.c3");
    let problem = shipped("problems/toy.c3");
    let reversed = reverse_sections(&domain);
    assert!(reversed.find("(:action release").unwrap() < reversed.find("(:variables").unwrap());
    let a = compile(&domain, &problem);
    let b = compile(&reversed, &reverse_sections(&problem));
    let (sa, pa, _) = plan_steps(&a, Mode::Global, 3);
    let (sb, pb, _) = plan_steps(&b, Mode::Global, 3);
    assert_eq!(sa, Status::Solved);
    assert_eq!(sb, Status::Solved);
    assert_eq!(pa, pb);
}

#[test]
fn same_seed_same_plan() {
    let inst = compile(&shipped("domains/minitaur.c3"), &shipped("problems/toy.c3"));
    for mode in [Mode::Global, Mode::Local] {
        let first = plan_steps(&inst, mode, 7);
        let second = plan_steps(&inst, mode, 7);
        assert_eq!(first, second);
    }
}

#[test]
fn toy_without_cart_is_proven_infeasible_with_the_reason() {
    let problem = shipped("problems/toy.c3").replace(
        "(movable cart :on ground :z 1 :pose (3 1.5 0) :box (1.2 1.2))",
        "",
    );
    let inst = compile(&shipped("domains/minitaur.c3"), &problem);
    let opts = Options::default();
    let (o, _) = c3c::driver::plan(&inst, &opts);
    assert_eq!(o.status, Status::Infeasible);
    let reason = o.reason.unwrap();
    assert!(
        reason.contains("goal `(= (on minitaur) goal)` is unreachable"),
        "{reason}"
    );
    assert!(reason.contains("height difference 2.000"), "{reason}");
    assert!(
        reason.contains("`obstacle` and `goal` are 2.250 apart"),
        "{reason}"
    );
    assert_eq!(o.stats.node_expansions, 0);
}

#[test]
fn heuristic_counts_the_relaxed_plan_of_the_toy_problem() {
    // grasp and push (the cart must move: it is too far from the goal for a jump), jump onto
    // the cart, jump onto the goal. `release` is not counted: the robot holds nothing at the
    // start, and the relaxation never deletes.
    let inst = compile(&shipped("domains/minitaur.c3"), &shipped("problems/toy.c3"));
    let relax = c3c::compile::relaxed::Relaxation::new(&inst);
    let extra = relax.geometric_pre(&inst, &inst.init, None);
    let h = relax.h(&inst.init, &[false], &extra);
    assert_eq!(h, Some(4.0));
}

#[test]
fn global_needs_fewer_expansions_than_local_on_the_corridor() {
    let inst = compile(
        &shipped("domains/minitaur.c3"),
        &shipped("problems/corridor.c3"),
    );
    let mut global = vec![];
    let mut local = vec![];
    for seed in 0..5 {
        global.push(plan_steps(&inst, Mode::Global, seed).2);
        local.push(plan_steps(&inst, Mode::Local, seed).2);
    }
    global.sort_unstable();
    local.sort_unstable();
    assert!(
        global[2] < local[2],
        "median expansions: global {global:?}, local {local:?}"
    );
}

#[test]
fn disks_in_the_world_are_circumscribed() {
    let inst = compile(
        &shipped("domains/minitaur.c3"),
        &shipped("problems/corridor.c3"),
    );
    let w = &inst.problem.world;
    let pillar = &w.bodies[w.body_index("pillar-a").unwrap()];
    // Every point of the true disk (radius 0.5) lies inside the polygon that stands for it.
    for k in 0..360 {
        let a = (k as f64).to_radians();
        let p = [0.5 * a.cos(), 0.5 * a.sin()];
        assert!(pillar.polygon.contains_point(p), "{p:?}");
    }
}

#[test]
fn a_variable_read_only_by_the_goal_is_read() {
    let domain = shipped("domains/minitaur.c3")
        .replace(
            "(holding ?r - robot) - (either movable none) :world holding)",
            "(holding ?r - robot) - (either movable none) :world holding\n    (last-released ?r - robot) - (either movable none))",
        )
        .replace(
            "    :effect (and (assign (holding ?r) none)\n",
            "    :effect (and (assign (holding ?r) none)\n                 (assign (last-released ?r) ?m)\n",
        );
    assert!(domain.contains("(assign (last-released ?r) ?m)"));
    let problem = shipped("problems/toy.c3").replace(
        "(:goal (= (on minitaur) goal))",
        "(:goal (= (last-released minitaur) cart))",
    );
    let (d, p) = (
        ("domain.c3", domain.as_str()),
        ("problem.c3", problem.as_str()),
    );
    let never_read = |l: &c3c::driver::Loaded| {
        l.diagnostics
            .iter()
            .filter(|x| x.code == c3c::diagnostics::codes::NEVER_READ)
            .count()
    };
    assert_eq!(
        never_read(&c3c::driver::load_text(d, None)),
        1,
        "without a problem, nothing reads it"
    );
    let with_problem = c3c::driver::load_text(d, Some(p));
    assert!(!with_problem.has_errors());
    assert_eq!(never_read(&with_problem), 0, "the goal reads it");
}
