//! W0004 `variable-never-written`: one lint rule (see [`super`] for how rules are declared and run).

use super::Usage;
use crate::{Variable, WorldRole};
use c3c_syntax::diagnostics::{codes, Diagnostic, Diagnostics, Label};

declare_lint! {
    /// **What it finds.** A state variable that no action's effect assigns. The variables bound
    /// to the world's `pose` and `support` are exempt: `E0109` requires them, whether or not the
    /// actions change them (a domain whose robot never changes support still binds `support`).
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
    let required = matches!(v.world, Some(WorldRole::Pose | WorldRole::Support));
    if !usage.written.contains(v.name.as_str()) && !required {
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
