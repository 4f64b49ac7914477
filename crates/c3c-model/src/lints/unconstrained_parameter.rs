//! W0003 `unconstrained-parameter`: one lint rule (see [`super`] for how rules are declared and run).

use crate::{ActionParam, CondAt, Sample};
use c3c_syntax::diagnostics::{codes, Diagnostic, Diagnostics, Label};

declare_lint! {
    /// **What it finds.** A discrete (object) parameter of an action that no requirement condition
    /// and no sampler input mentions. Uses in effects or `:cost` do not count.
    ///
    /// **Why.** The action is grounded once for every object of that type, multiplying the
    /// successors without any condition telling the groundings apart.
    ///
    /// **Example.**
    /// ```lisp
    /// (:action move
    ///   :parameters (?r - robot ?s - body ?x - body ?p - pose)   ; W0003 on ?x
    ///   ...)
    /// ```
    ///
    /// **Instead.** Remove the parameter, or constrain it in `:requirement` (e.g. `(= (on ?r) ?x)`).
    pub RULE = codes::UNCONSTRAINED_PARAMETER;
}

/// Run by the checker on each action, after its samples and requirement are checked.
pub fn check(
    action: &str,
    params: &[ActionParam],
    requirement: &[CondAt],
    samples: &[Sample],
    diags: &mut Diagnostics,
) {
    let mut used = vec![false; params.len()];
    let mut mark = |i: usize| {
        if let Some(u) = used.get_mut(i) {
            *u = true;
        }
    };
    for c in requirement {
        for t in c.cond.terms() {
            t.visit_params(&mut mark);
        }
    }
    for s in samples {
        for t in &s.args {
            t.visit_params(&mut mark);
        }
    }
    for (p, used) in params.iter().zip(used) {
        if !p.continuous && !used {
            diags.push(
                Diagnostic::warning(
                    RULE.code,
                    format!("parameter `?{}` of action `{action}` is never constrained", p.name),
                    Label::new(p.span, "no requirement or sampler mentions it"),
                )
                .with_help("the action is grounded for every object of this type; constrain the parameter in `:requirement`"),
            );
        }
    }
}
