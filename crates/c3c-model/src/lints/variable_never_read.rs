//! W0005 `variable-never-read`: one lint rule (see [`super`] for how rules are declared and run).

use super::Usage;
use crate::Variable;
use c3c_syntax::diagnostics::{codes, Diagnostic, Diagnostics, Label};

declare_lint! {
    /// **What it finds.** A state variable not bound to the world that no requirement condition,
    /// sampler input or effect (target argument or value) reads. World-bound variables are exempt
    /// (the providers read them). With a problem (`c3c lint DOMAIN PROBLEM`), a variable its goal
    /// reads is read; on the domain alone, a variable read only by goals is reported, with a note.
    ///
    /// **Why.** Writing a value nothing reads enlarges the state space for nothing: states that differ
    /// only in it are different search nodes.
    ///
    /// **Example.**
    /// ```lisp
    /// (:variables ... (last ?r - robot) - (either body none))
    /// ...
    /// :effect (and (assign (on ?r) ?t) (assign (last ?r) ?f) (assign (pose ?r) ?p))   ; W0005 on `last`
    /// ```
    ///
    /// **Instead.** Read it in a requirement, or remove it.
    pub RULE = codes::NEVER_READ;
}

/// Run on each accepted state variable.
pub fn check(v: &Variable, usage: &Usage, diags: &mut Diagnostics) {
    // World-bound variables are read by the geometry of every contract.
    if !usage.read.contains(v.name.as_str()) && v.world.is_none() {
        diags.push(
            Diagnostic::warning(
                RULE.code,
                format!("state variable `{}` is never read", v.name),
                Label::new(v.span, "no requirement or effect reads it"),
            )
            .with_note("a problem's goal counts as a read: lint the domain with its problem"),
        );
    }
}
