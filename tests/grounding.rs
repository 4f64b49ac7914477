//! Grounding (`c3c_task::Instance`): the narrowed, indexed grounding keeps exactly the
//! groundings the full cross product would keep, in the same order; pruned groundings and
//! their reasons are rebuilt on demand; the grounding cap is a located diagnostic (E0206).

use c3c::compile::{Instance, Value};
use c3c::driver::{self, InstanceError};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn minitaur() -> String {
    read(&root().join("domains/minitaur.c3"))
}

fn compile(name: &str, problem: &str) -> Instance {
    let domain = minitaur();
    let loaded = driver::load_text(("domains/minitaur.c3", &domain), Some((name, problem)));
    loaded.instance().unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// `n` static boxes on a grid at a 1.8 m pitch (1 m gaps: jumps between neighbours only), as
/// `benches/many_boxes.sh` writes them.
fn boxes(n: usize) -> String {
    let cols = (1..).find(|c| c * c >= n).unwrap_or(1);
    let rows = n.div_ceil(cols);
    let (pitch, x0, y0) = (1.8, 4.0, 1.0);
    let w = x0 + cols as f64 * pitch + 1.0;
    let h = (y0 + rows as f64 * pitch + 1.0).max(8.0);
    let mut s = format!(
        "(define (problem boxes-{n})\n  (:domain minitaur)\n  (:world\n    (surface ground :z 0 :polygon ((0 0) ({w} 0) ({w} {h}) (0 {h})))\n"
    );
    for k in 0..n {
        let (i, j) = (k % cols, k / cols);
        let z = 0.4 + 0.3 * ((i + j) % 3) as f64;
        let (x, y) = (x0 + pitch * (i as f64 + 0.5), y0 + pitch * (j as f64 + 0.5));
        s.push_str(&format!(
            "    (static b{k} :on ground :z {z:.1} :pose ({x} {y} 0) :box (0.8 0.8))\n"
        ));
    }
    s.push_str("    (static goal :on ground :z 1 :pose (1.5 2.6 0) :box (1.2 1.2))\n");
    s.push_str("    (robot minitaur :on ground :pose (1 1 0) :radius 0.25 :max-jump-height 1 :max-jump-distance 1.5))\n  (:goal (= (on minitaur) goal)))\n");
    s
}

/// The number of bindings of action `ai`'s parameters (objects of each discrete parameter's
/// type), as a full cross product would enumerate them.
fn product_size(inst: &Instance, ai: usize) -> usize {
    let types = &inst.domain.types;
    inst.domain.actions[ai]
        .params
        .iter()
        .map(|p| {
            if p.continuous {
                1
            } else {
                inst.problem
                    .objects
                    .iter()
                    .filter(|(_, ty, _)| types.ty_within(ty, &p.ty))
                    .count()
            }
        })
        .product()
}

/// Every binding of the product is either kept (a grounding) or pruned with a reason, never
/// both and never neither; the counts agree with `pruned_count`; kept groundings come in the
/// order of the product (the first parameter slowest), so successors are generated in the
/// order the full cross product gives.
fn assert_grounding_complete(name: &str, inst: &Instance) {
    let pruned = inst.pruned();
    for ai in 0..inst.domain.actions.len() {
        let kept: Vec<&c3c::compile::GroundAction> =
            inst.actions.iter().filter(|g| g.action == ai).collect();
        let cut: Vec<&c3c::compile::Pruned> = pruned.iter().filter(|p| p.action == ai).collect();
        let action = &inst.domain.actions[ai].name;
        assert_eq!(
            kept.len() + cut.len(),
            product_size(inst, ai),
            "{name}: `{action}`: kept and pruned groundings must cover the product"
        );
        assert_eq!(inst.pruned_count(ai), cut.len(), "{name}: `{action}`");
        for g in &kept {
            assert_eq!(inst.why_never(ai, &g.binding), None, "{name}: {}", g.label);
        }
        for p in &cut {
            assert!(!p.reason.is_empty(), "{name}: {} has no reason", p.label);
            assert!(
                !kept.iter().any(|g| g.binding == p.binding),
                "{name}: {} both kept and pruned",
                p.label
            );
            assert_eq!(inst.why_never(ai, &p.binding).as_ref(), Some(&p.reason));
        }
        let objs = |b: &[Value]| -> Vec<usize> { b.iter().filter_map(Value::as_obj).collect() };
        assert!(
            kept.windows(2)
                .all(|w| objs(&w[0].binding) < objs(&w[1].binding)),
            "{name}: `{action}`: groundings out of product order"
        );
    }
}

#[test]
fn shipped_problems_ground_completely_and_in_product_order() {
    let mut files: Vec<PathBuf> = vec![];
    for dir in ["problems", "problems/scale"] {
        for e in std::fs::read_dir(root().join(dir)).expect("problem folder") {
            let p = e.expect("entry").path();
            if p.extension().is_some_and(|x| x == "c3") {
                files.push(p);
            }
        }
    }
    files.sort();
    assert!(files.len() >= 15, "{files:?}");
    for f in files {
        let name = f.display().to_string();
        let inst = compile(&name, &read(&f));
        assert_grounding_complete(&name, &inst);
    }
}

#[test]
fn a_field_of_boxes_grounds_only_neighbouring_jumps_and_explains_the_rest_on_demand() {
    let inst = compile("boxes-100.c3", &boxes(100));
    assert_grounding_complete("boxes-100", &inst);
    let jump = inst
        .domain
        .actions
        .iter()
        .position(|a| a.name == "jump")
        .expect("the domain has `jump`");
    // 101 boxes and the ground: every box to and from the ground, and each box to its (up to
    // four) neighbours within a jump's height; never a diagonal or a farther box.
    let kept = inst.actions.iter().filter(|g| g.action == jump).count();
    assert!(kept <= 2 * 101 + 4 * 101, "{kept} jump groundings");
    assert!(kept >= 2 * 100, "{kept} jump groundings");
    // A jump across the field is pruned, and its reason is worded when asked for.
    let obj = |name: &str| {
        inst.problem
            .objects
            .iter()
            .position(|(n, _, _)| n == name)
            .map(Value::Obj)
            .expect("object")
    };
    let binding = [obj("minitaur"), obj("b0"), obj("b99"), Value::Unset];
    let why = inst.why_never(jump, &binding).expect("pruned");
    assert!(
        why.contains("apart") && why.contains("max-distance"),
        "{why}"
    );
    // A neighbour within reach and height is kept.
    let near = [obj("minitaur"), obj("b0"), obj("b1"), Value::Unset];
    assert_eq!(inst.why_never(jump, &near), None);
    assert!(inst.actions.iter().any(|g| g.binding == near));
}

#[test]
fn the_grounding_cap_is_a_located_error_at_the_action() {
    let case = root().join("tests/bad/too-many-groundings");
    let (domain, problem) = (
        read(&case.join("domain.c3")),
        read(&case.join("problem.c3")),
    );
    let loaded = driver::load_text(("domain.c3", &domain), Some(("problem.c3", &problem)));
    assert!(!loaded.has_errors());
    let Err(InstanceError::TooLarge(d)) = loaded.instance() else {
        panic!("expected E0206");
    };
    assert_eq!(d.code.code, "E0206");
    let label = d.primary.as_ref().expect("located");
    // The label names the action where it is declared.
    let at = &domain[label.span.start..label.span.end];
    assert_eq!(at, "hop");
    assert!(domain[..label.span.start].ends_with("(:action "), "{at}");
    assert!(d.message.contains("`hop`"), "{}", d.message);
}
