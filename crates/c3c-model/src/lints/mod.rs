//! Lint rules: warnings about valid domains that are probably not what was meant. One rule per
//! file, the way Ruff keeps them: the file holds the rule's documentation (what it finds, why,
//! an example, what to do instead) as the doc comment of its [`Lint`] constant, and its check
//! function. [`RULES`] lists them; `docs/lints.md` shows that documentation (a test keeps the
//! two equal) and the codes come from the one code table, [`c3c_syntax::diagnostics::codes`].
//!
//! The checker runs each rule where the rule's subject is checked (so that the diagnostics of
//! one declaration stay together, in source order): [`uncertified_sampler_output`] on each
//! accepted sampler, [`unconstrained_parameter`] on each action, the usage rules after all
//! declarations ([`usage_lints`]). The instance lints (`W0006`, `W0008`, `E0300`) need a compiled
//! problem and live with the instance, not here.

use crate::{Contract, Variable};
use c3c_syntax::ast;
use c3c_syntax::diagnostics::{Code, Diagnostics};
use std::collections::HashSet;
use std::sync::Arc;

/// A lint rule: its code (with its kebab-case name) and its documentation, in Markdown.
#[derive(Clone, Copy, Debug)]
pub struct Lint {
    pub code: Code,
    pub doc: &'static str,
}

impl Lint {
    /// The rule's section of `docs/lints.md`.
    pub fn markdown(&self) -> String {
        let mut out = format!(
            "### {} {}\n\n**Severity:** warning.\n\n",
            self.code.code, self.code.name
        );
        for line in self.doc.lines() {
            out.push_str(line.strip_prefix(' ').unwrap_or(line));
            out.push('\n');
        }
        out
    }
}

/// Declares a rule's [`Lint`] constant from its doc comment (kept as the rule's documentation).
macro_rules! declare_lint {
    ($(#[doc = $doc:literal])* pub $name:ident = $code:expr;) => {
        $(#[doc = $doc])*
        pub const $name: $crate::lints::Lint = $crate::lints::Lint {
            code: $code,
            doc: concat!($($doc, "\n"),*),
        };
    };
}

pub mod suppress;
pub mod uncertified_sampler_output;
pub mod unconstrained_parameter;
pub mod unused_contract;
pub mod unused_sampler;
pub mod variable_never_read;
pub mod variable_never_written;

/// Every lint rule of the domain checker, in code order.
pub const RULES: &[Lint] = &[
    uncertified_sampler_output::RULE,
    unused_sampler::RULE,
    unconstrained_parameter::RULE,
    variable_never_written::RULE,
    variable_never_read::RULE,
    unused_contract::RULE,
];

/// The usage rules, run after every declaration of the domain is checked: on the source (what
/// is used) rather than on the checked model, so that an action rejected for an error does not
/// make what it uses look unused.
pub fn usage_lints(
    samplers: &[ast::SamplerDecl],
    usage: &Usage,
    contracts: &[Contract],
    variables: &[Variable],
    diags: &mut Diagnostics,
) {
    for s in samplers {
        unused_sampler::check(s, usage, diags);
    }
    for c in contracts {
        unused_contract::check(c, usage, diags);
    }
    for v in variables {
        variable_never_written::check(v, usage, diags);
        variable_never_read::check(v, usage, diags);
    }
}

/// The names a domain's samplers and actions use, noted declaration by declaration
/// ([`Usage::sampler`], [`Usage::action`]) so that each declaration's AST can be freed once
/// checked.
#[derive(Default)]
pub struct Usage {
    pub called: HashSet<Arc<str>>,
    pub sampled: HashSet<Arc<str>>,
    pub written: HashSet<Arc<str>>,
    pub read: HashSet<Arc<str>>,
}

/// Adds `name` to `set` (a name shared with the AST: no copy).
fn note(set: &mut HashSet<Arc<str>>, name: &Arc<str>) {
    if !set.contains(name) {
        set.insert(Arc::clone(name));
    }
}

impl Usage {
    /// The contracts a sampler's certified facts call, and the variables they read.
    pub fn sampler(&mut self, s: &ast::SamplerDecl) {
        for f in &s.certified {
            note(&mut self.called, &f.name.name);
            self.reads_in_args(&f.args);
        }
    }

    /// What an action samples, calls, writes and reads.
    pub fn action(&mut self, a: &ast::ActionDecl) {
        for b in &a.samples {
            note(&mut self.sampled, &b.call.name.name);
            self.reads_in_args(&b.call.args);
        }
        for c in &a.requirement {
            match c {
                ast::Condition::Eq(x, y, _) | ast::Condition::Neq(x, y, _) => {
                    self.reads(x);
                    self.reads(y);
                }
                ast::Condition::Call(call) => {
                    note(&mut self.called, &call.name.name);
                    self.reads_in_args(&call.args);
                }
            }
        }
        for e in &a.effects {
            note(&mut self.written, &e.target.name.name);
            self.reads_in_args(&e.target.args);
            self.reads(&e.value);
        }
        if let Some(c) = &a.cost {
            self.reads(c);
        }
    }

    fn reads(&mut self, e: &ast::Expr) {
        if let ast::Expr::Call(c) = e {
            note(&mut self.read, &c.name.name);
            self.reads_in_args(&c.args);
        }
    }

    fn reads_in_args(&mut self, args: &[ast::Expr]) {
        for a in args {
            self.reads(a);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use c3c_syntax::diagnostics::codes;

    #[test]
    fn docs_lints_md_shows_every_rule_as_documented_in_its_file() {
        let docs = include_str!("../../../../docs/lints.md");
        for rule in RULES {
            let section = rule.markdown();
            assert!(
                docs.contains(&section),
                "docs/lints.md must contain, as generated from src/model/lints:\n{section}"
            );
        }
    }

    #[test]
    fn every_warning_code_has_one_rule() {
        // Instance lints, which need a compiled problem (see the module documentation).
        let instance = [codes::NEVER_APPLICABLE, codes::POSE_LITERAL_GOAL];
        for c in codes::ALL.iter().filter(|c| c.code.starts_with('W')) {
            let n = RULES.iter().filter(|r| r.code == *c).count();
            assert_eq!(
                n,
                usize::from(!instance.contains(c)),
                "{} {}: {n} rules",
                c.code,
                c.name
            );
        }
    }
}
