//! Validation failures as diagnostics (codes `E0400`–`E0404`): the failed condition's span in
//! the domain (or the goal's in the problem), the values involved as notes, the repair advice
//! as help.

use super::{Failure, FailureKind};
use c3c_syntax::diagnostics::{codes, Diagnostic, Label};

/// The diagnostic of one failure (`None` when it has no span to point at).
pub fn diagnostic(f: &Failure) -> Option<Diagnostic> {
    let code = match f.kind {
        FailureKind::Requirement => codes::PLAN_REQUIREMENT,
        FailureKind::Effect => codes::PLAN_EFFECT,
        FailureKind::RecordedState => codes::PLAN_STATE,
        FailureKind::World => codes::PLAN_WORLD,
        FailureKind::Goal => codes::PLAN_GOAL,
    };
    let label = match f.kind {
        FailureKind::Requirement => "this condition fails",
        FailureKind::Effect => "this effect has no value",
        FailureKind::RecordedState | FailureKind::World => "after this action",
        FailureKind::Goal => "this goal fails",
    };
    let mut d = Diagnostic::error(code, f.to_string(), Label::new(f.span?, label));
    if !f.values.is_empty() {
        let vals: Vec<String> = f.values.iter().map(|(k, v)| format!("{k} = {v}")).collect();
        d = d.with_note(format!("values: {}", vals.join(", ")));
    }
    for a in f.advice.iter().skip(1) {
        d = d.with_note(a.clone());
    }
    if let Some(first) = f.advice.first() {
        d = d.with_help(first.clone());
    }
    Some(d)
}
