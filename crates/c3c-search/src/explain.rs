//! The explanation of an `unsolved` run: per action schema, what the search tried and what
//! refused it; the sampler keys that never gave a valid sample, with the certified contract
//! that rejected their candidates; the relaxed status of each goal condition; the best partial
//! plan reached (lowest heuristic) and its state; the budgets that stopped the search.
//!
//! The planner records it ([`crate::planning::Planner::solve`]); this module writes it as the
//! `explanation` of `c3c-plan/1` and as text: a short summary in the default output, in full
//! with `--explain`.

use crate::planning::Budget;
pub use crate::planning::{Explanation, GoalStatus};
use c3c_formats::plan as format;
use c3c_task::Instance;
use std::fmt::Write as _;

/// Sampler keys listed at most; the others are counted.
pub const MAX_SAMPLER_KEYS: usize = 50;

/// The reason that refused the most (ties: the first in name order).
fn most(rejected: &std::collections::BTreeMap<String, u64>) -> Option<String> {
    let mut best: Option<(&String, u64)> = None;
    for (k, n) in rejected {
        if best.is_none_or(|(_, m)| *n > m) {
            best = Some((k, *n));
        }
    }
    best.map(|(k, _)| k.clone())
}

fn budget_doc(b: &Budget) -> format::Budget {
    match *b {
        Budget::Timeout { limit_s, elapsed_s } => format::Budget::Timeout {
            limit_s,
            elapsed_s: (elapsed_s * 1e3).round() / 1e3,
        },
        Budget::Samples(limit) => format::Budget::Samples { limit },
        Budget::SamplesPerKey(limit) => format::Budget::SamplesPerKey { limit },
        Budget::Expansions(limit) => format::Budget::Expansions { limit },
    }
}

/// The explanation as written in `c3c-plan/1`.
pub fn document(inst: &Instance, e: &Explanation) -> format::Explanation {
    let mut order: Vec<usize> = (0..inst.domain.actions.len()).collect();
    order.sort_by(|a, b| {
        inst.domain.actions[*a]
            .name
            .cmp(&inst.domain.actions[*b].name)
    });
    let actions = order
        .into_iter()
        .map(|ai| {
            let t = e.actions.get(ai).cloned().unwrap_or_default();
            format::ActionExplanation {
                action: inst.domain.actions[ai].name.clone(),
                groundings: inst.actions.iter().filter(|g| g.action == ai).count(),
                pruned: inst.pruned_count(ai),
                tried: t.tried,
                generated: t.generated,
                lazy_rejected: t.lazy_rejected,
                most_rejected_by: most(&t.rejected_by),
                rejected_by: t.rejected_by,
            }
        })
        .collect();
    let samplers = e
        .empty_keys
        .iter()
        .take(MAX_SAMPLER_KEYS)
        .map(|k| format::EmptySamplerKey {
            sampler: k.sampler.clone(),
            inputs: k.inputs.iter().map(|v| inst.value_text(v)).collect(),
            calls: k.calls,
            drawn: k.drawn,
            candidates: k.candidates,
            certifying_contract: most(&k.rejected_by),
            rejected_by: k.rejected_by.clone(),
        })
        .collect();
    let best = e.best.as_ref().map(|b| format::PartialPlan {
        h: b.h,
        cost: b.g,
        steps: b
            .steps
            .iter()
            .map(|st| crate::document::step_doc(inst, st))
            .collect(),
        state: crate::document::state_doc(inst, &b.state),
    });
    format::Explanation {
        actions,
        best,
        budgets: e.budgets.iter().map(budget_doc).collect(),
        goals: e
            .goals
            .iter()
            .map(|g| format::GoalStatus {
                goal: g.goal.clone(),
                initially: g.initially,
                in_best: g.in_best,
                relaxed_initial: g.relaxed_initial,
                relaxed_best: g.relaxed_best,
            })
            .collect(),
        groundings_skipped: e.groundings_skipped,
        relaxed: e.relaxed,
        samplers_omitted: e.empty_keys.len().saturating_sub(MAX_SAMPLER_KEYS),
        samplers,
    }
}

fn relaxed_text(h: Option<f64>) -> String {
    match h {
        Some(0.0) => "holds".into(),
        Some(h) => format!("relaxed plan of {h} action(s)"),
        None => "unreachable in the relaxation".into(),
    }
}

fn budget_text(b: &format::Budget) -> String {
    match b {
        format::Budget::Timeout { limit_s, elapsed_s } => {
            format!("timeout ({limit_s} s allowed, {elapsed_s:.3} s used)")
        }
        format::Budget::Samples { limit } => format!("sample cap (--max-samples {limit})"),
        format::Budget::SamplesPerKey { limit } => format!("samples-per-key cap ({limit})"),
        format::Budget::Expansions { limit } => {
            format!("expansion cap (--max-expansions {limit})")
        }
    }
}

/// A step as the text form of plans writes it (arguments in parameter order).
fn step_text(inst: &Instance, st: &crate::planning::Step) -> String {
    let ga = &inst.actions[st.action];
    let name = &inst.domain.actions[ga.action].name;
    let args: Vec<String> = st.params.iter().map(|v| inst.value_text(v)).collect();
    if args.is_empty() {
        format!("({name})")
    } else {
        format!("({name} {})", args.join(" "))
    }
}

/// The short summary of the default text output: budgets, the best partial plan's length and
/// heuristic, the goals not reached, the most refused action. Each line starts with `; `.
pub fn summary_text(e: &format::Explanation) -> String {
    let mut out = String::new();
    let budgets: Vec<String> = e.budgets.iter().map(budget_text).collect();
    let _ = writeln!(
        out,
        "; why: budgets hit: {}",
        if budgets.is_empty() {
            "none (the search space was exhausted)".into()
        } else {
            budgets.join(", ")
        }
    );
    if let Some(b) = &e.best {
        let open: Vec<&str> = e
            .goals
            .iter()
            .filter(|g| !g.in_best)
            .map(|g| g.goal.as_str())
            .collect();
        let _ = writeln!(
            out,
            "; why: best partial plan: {} step(s), h = {}, goals still open: {}",
            b.steps.len(),
            b.h,
            if open.is_empty() {
                "none".to_string()
            } else {
                open.join(", ")
            }
        );
    }
    let refused: Vec<String> = e
        .actions
        .iter()
        .filter_map(|a| {
            let by = a.most_rejected_by.as_ref()?;
            Some(format!("{} by {by} ({})", a.action, a.rejected_by[by]))
        })
        .collect();
    if !refused.is_empty() {
        let _ = writeln!(out, "; why: most refused: {}", refused.join(", "));
    }
    let keys = e.samplers.len() + e.samplers_omitted;
    if keys > 0 {
        let _ = writeln!(out, "; why: {keys} sampler key(s) gave no valid sample");
    }
    let _ = writeln!(out, "; (--explain prints the explanation in full)");
    out
}

/// The explanation in full (`--explain`). Each line starts with `; `.
/// The best state lists only the bodies that moved.
pub fn full_text(inst: &Instance, raw: &Explanation) -> String {
    let e = &document(inst, raw);
    let initial = crate::document::state_doc(inst, &inst.init);
    let mut out = String::new();
    let _ = writeln!(out, "; explanation");
    let budgets: Vec<String> = e.budgets.iter().map(budget_text).collect();
    let _ = writeln!(
        out,
        ";   budgets hit: {}",
        if budgets.is_empty() {
            "none (the search space was exhausted)".into()
        } else {
            budgets.join(", ")
        }
    );
    if e.groundings_skipped > 0 {
        let _ = writeln!(
            out,
            ";   the deadline passed while grounding: {} grounding(s) not made",
            e.groundings_skipped
        );
    }
    if !e.relaxed {
        let _ = writeln!(
            out,
            ";   the budget was spent before the search: the relaxation was not built (no relaxed estimates)"
        );
    }
    let _ = writeln!(out, ";   goals:");
    for g in &e.goals {
        let _ = writeln!(
            out,
            ";     {}: initially {}; in the best partial state {}; from the initial state: {}; from the best state: {}",
            g.goal,
            if g.initially { "holds" } else { "does not hold" },
            if g.in_best { "holds" } else { "does not hold" },
            relaxed_text(g.relaxed_initial),
            relaxed_text(g.relaxed_best),
        );
    }
    let _ = writeln!(
        out,
        ";   actions (groundings kept/pruned, tried, generated, lazily rejected; refusals):"
    );
    for a in &e.actions {
        let refusals: Vec<String> = a
            .rejected_by
            .iter()
            .map(|(k, n)| format!("{k} {n}"))
            .collect();
        let _ = writeln!(
            out,
            ";     {}: {}/{}, tried {}, generated {}, lazily rejected {}; {}{}",
            a.action,
            a.groundings,
            a.pruned,
            a.tried,
            a.generated,
            a.lazy_rejected,
            if refusals.is_empty() {
                "no refusals".to_string()
            } else {
                refusals.join(", ")
            },
            a.most_rejected_by
                .as_ref()
                .map_or(String::new(), |m| format!(" (most: {m})"))
        );
    }
    if e.samplers.is_empty() {
        let _ = writeln!(out, ";   sampler keys without a valid sample: none");
    } else {
        let _ = writeln!(out, ";   sampler keys without a valid sample:");
        for k in &e.samplers {
            let _ = writeln!(
                out,
                ";     {}({}): {} call(s), {} drawn, {} candidate(s), rejected by {}",
                k.sampler,
                k.inputs.join(" "),
                k.calls,
                k.drawn,
                k.candidates,
                k.certifying_contract
                    .as_deref()
                    .unwrap_or("none (no candidate: the sampler's geometry has no room)")
            );
        }
        if e.samplers_omitted > 0 {
            let _ = writeln!(out, ";     ... and {} more", e.samplers_omitted);
        }
    }
    match &e.best {
        None => {
            let _ = writeln!(out, ";   best partial plan: none (nothing was expanded)");
        }
        Some(b) => {
            let _ = writeln!(
                out,
                ";   best partial plan: {} step(s), cost {:.3}, h = {}",
                b.steps.len(),
                b.cost,
                b.h
            );
            for s in raw.best.iter().flat_map(|b| &b.steps) {
                let _ = writeln!(out, ";     {}", step_text(inst, s));
            }
            let r = &b.state.robot;
            let _ = writeln!(
                out,
                ";     state: robot on {} at ({} {} {}){}",
                r.on,
                r.pose[0],
                r.pose[1],
                r.pose[2],
                r.holding
                    .as_ref()
                    .map_or(String::new(), |h| format!(", holding {h}"))
            );
            let moved = b
                .state
                .bodies
                .iter()
                .filter(|(name, body)| initial.bodies.get(*name) != Some(*body));
            for (name, body) in moved {
                let _ = writeln!(
                    out,
                    ";     state: {name} on {} at ({} {} {})",
                    body.on.as_deref().unwrap_or("nothing"),
                    body.pose[0],
                    body.pose[1],
                    body.pose[2]
                );
            }
        }
    }
    out
}
