//! W0004 `variable-never-written`: one lint rule (see [`super`] for how rules are declared and run).

use super::Usage;
use crate::Variable;
use c3c_syntax::diagnostics::{codes, Diagnostic, Diagnostics, Label};

declare_lint! {
    /// **What it finds.** A state variable (world-bound or not) that no action's effect assigns.
    ///
    /// **Why.** A variable that never changes is part of the problem, not of the state.
    ///
    /// **Example.**
    /// ```lisp
    /// (:variables ... (visits ?r - robot) - real)    ; W0004 (and W0005: nothing reads it either)
    /// ```
    ///
    /// **Instead.** Assign it in an effect, or remove it.
    pub RULE = codes::NEVER_WRITTEN;
}

/// Run on each accepted state variable.
pub fn check(v: &Variable, usage: &Usage, diags: &mut Diagnostics) {
    if !usage.written.contains(v.name.as_str()) {
        diags.push(
            Diagnostic::warning(
                RULE.code,
                format!("state variable `{}` is never written", v.name),
                Label::new(v.span, "no effect assigns it"),
            )
            .with_help("a variable that never changes is part of the problem, not of the state"),
        );
    }
}
