//! W0002 `unused-sampler`: one lint rule (see [`super`] for how rules are declared and run).

use super::Usage;
use c3c_syntax::ast;
use c3c_syntax::diagnostics::{codes, Diagnostic, Diagnostics, Label};

declare_lint! {
    /// **What it finds.** A sampler that no action's `:sample` calls.
    ///
    /// **Why.** Dead declaration, often a misspelt binding or a forgotten action.
    ///
    /// **Example.**
    /// ```lisp
    /// (:sampler spare :inputs (?r - robot ?s - body) :outputs (?p - pose)
    ///   :provider placement :certified (fits ?r ?s ?p))     ; W0002
    /// ```
    ///
    /// **Instead.** Use it in a `:sample` binding, or remove it.
    pub RULE = codes::UNUSED_SAMPLER;
}

/// Run on each declared sampler (as written, so that an action rejected for an error does not
/// make what it samples from look unused).
pub fn check(s: &ast::SamplerDecl, usage: &Usage, diags: &mut Diagnostics) {
    if !usage.sampled.contains(s.name.as_str()) {
        diags.push(Diagnostic::warning(
            RULE.code,
            format!("sampler `{}` is never used", s.name.name),
            Label::new(s.name.span, "no action samples from it"),
        ));
    }
}
