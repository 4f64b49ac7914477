//! W0001 `uncertified-sampler-output`: one lint rule (see [`super`] for how rules are declared and run).

use crate::signature::Slot;
use crate::types::Ty;
use crate::Certified;
use c3c_syntax::diagnostics::{codes, Diagnostic, Diagnostics, Label};
use c3c_syntax::Span;

declare_lint! {
    /// **What it finds.** A sampler output that no `:certified` fact mentions.
    ///
    /// **Why.** Nothing is known about the samples, so every requirement condition on them is checked
    /// during search; and the certificate documents what the sampler is for.
    ///
    /// **Example.**
    /// ```lisp
    /// (:sampler spot :inputs (?r - robot ?s - body) :outputs (?p - pose)
    ///   :provider placement)                      ; W0001 on ?p
    /// ```
    /// (Here also `W0007` for `fits`, which only the certificate used.)
    ///
    /// **Instead.** `:certified (fits ?r ?s ?p)`, with the fact its provider guarantees.
    pub RULE = codes::UNCERTIFIED_OUTPUT;
}

/// Run by the checker on each sampler it accepts, once its certified facts are checked (only
/// if all of them checked: a fact that failed may have mentioned an output).
pub fn check(
    sampler: &str,
    outputs: &[(String, Ty, Span)],
    certified: &[Certified],
    diags: &mut Diagnostics,
) {
    for (oi, (n, _, sp)) in outputs.iter().enumerate() {
        if !certified.iter().any(|c| c.args.contains(&Slot::Out(oi))) {
            diags.push(
                Diagnostic::warning(
                    RULE.code,
                    format!("output `?{n}` of sampler `{sampler}` is not mentioned by any certified fact"),
                    Label::new(*sp, "uncertified output"),
                )
                .with_help("declare what the samples satisfy with `:certified (...)`, so that actions can rely on it without checking it"),
            );
        }
    }
}
