//! W0007 `unused-contract`: one lint rule (see [`super`] for how rules are declared and run).

use super::Usage;
use crate::Contract;
use c3c_syntax::diagnostics::{codes, Diagnostic, Diagnostics, Label};

declare_lint! {
    /// **What it finds.** A contract that no action requirement calls and no sampler certifies.
    /// Contracts bound to the goal-test providers `in-region` and `near` are exempt: they are meant
    /// for problem goals, which the domain check cannot see.
    ///
    /// **Why.** Dead declaration, or a requirement that was meant to use it.
    ///
    /// **Example.**
    /// ```lisp
    /// (:contract free :parameters (?r - robot ?s - body ?p - pose) :provider clear)   ; W0007
    /// ```
    ///
    /// **Instead.** Call it in a `:requirement`, or remove it.
    pub RULE = codes::UNUSED_CONTRACT;
}

/// Run on each accepted contract.
pub fn check(c: &Contract, usage: &Usage, diags: &mut Diagnostics) {
    // Goal tests (e.g. `in-region`) are used by problems, which a domain cannot see.
    if !usage.called.contains(c.name.as_str()) && !c.sig.goal_test {
        diags.push(Diagnostic::warning(
            RULE.code,
            format!("contract `{}` is never called", c.name),
            Label::new(c.span, "no requirement or certified fact calls it"),
        ));
    }
}
