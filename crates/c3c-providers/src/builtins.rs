//! The provider registry: every built-in contract provider and sampler provider, in a fixed
//! order (a checked domain's `provider` ids index these lists). The checker binds `.c3`
//! declarations to the registry's [`catalogue`] by name; the task layer decides and samples
//! through the [`c3c_task::Contract`] and [`c3c_task::Sampler`] traits.
//!
//! Invariant: a provider name appears in Rust only in its provider's file (its signature);
//! adding a provider is one new file in `crates/c3c-providers/src/contracts/` or `crates/c3c-providers/src/samplers/` and one line
//! here. `docs/language.md` section 9 is generated from the signatures
//! ([`providers_markdown`]; a test keeps the committed text current).

use crate::contracts::{
    carry, carry_shape, clear, flight, in_region, jump, motion, near, touching, within,
};
use crate::samplers::{adjacent_placement, contact, landing, placement, region_placement, takeoff};
use c3c_model::signature::{Catalogue, Slot};
use c3c_model::types::{Ty, TypeTable};
use c3c_task::provider::{Contract, Registry, Sampler};

/// Every provider. The order is part of the format of nothing: ids are never stored.
pub static REGISTRY: Registry = Registry {
    contracts: &[
        &motion::Motion as &dyn Contract,
        &carry::Carry,
        &carry_shape::CarryShape,
        &jump::Jump,
        &flight::Flight,
        &clear::Clear,
        &within::Within,
        &touching::Touching,
        &in_region::InRegion,
        &near::Near,
    ],
    samplers: &[
        &placement::Placement as &dyn Sampler,
        &adjacent_placement::AdjacentPlacement,
        &contact::Contact,
        &landing::Landing,
        &takeoff::Takeoff,
        &region_placement::RegionPlacement,
    ],
};

/// Grounds a domain and problem checked against [`catalogue`] with the registry's providers.
pub fn compile(
    domain: c3c_model::Domain,
    problem: c3c_model::problem::Problem,
) -> Result<c3c_task::Instance, c3c_task::CompileError> {
    c3c_task::Instance::compile(domain, problem, REGISTRY)
}

/// [`compile`] within a time budget (see [`c3c_task::Instance::compile_within`]).
pub fn compile_within(
    domain: c3c_model::Domain,
    problem: c3c_model::problem::Problem,
    deadline: c3c_task::Deadline,
) -> Result<c3c_task::Instance, c3c_task::CompileError> {
    c3c_task::Instance::compile_within(domain, problem, REGISTRY, deadline)
}

/// [`compile`] with the static facts of an earlier instance of the same world shared (see
/// [`c3c_task::Instance::compile_sharing`]).
pub fn compile_sharing(
    domain: c3c_model::Domain,
    problem: c3c_model::problem::Problem,
    shared: &std::sync::Arc<c3c_task::Statics>,
) -> Result<c3c_task::Instance, c3c_task::CompileError> {
    c3c_task::Instance::compile_sharing(
        domain,
        problem,
        REGISTRY,
        c3c_task::Deadline::none(),
        Some(shared),
    )
}

/// The signatures of the registry, for the checker.
pub fn catalogue() -> Catalogue {
    REGISTRY.catalogue()
}

fn params_text(types: &TypeTable, params: &[(&str, c3c_model::signature::ArgType)]) -> String {
    params
        .iter()
        .map(|(n, t)| format!("({n} - {})", types.display(&Ty::from_builtins(t))))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The table of contract providers in `docs/language.md` section 9.1, generated from the
/// signatures.
pub fn contracts_markdown() -> String {
    let types = TypeTable::default();
    let mut out = String::new();
    out.push_str("| Provider | Signature | Cost | Mode-dependent | Goal test | Decides |\n");
    out.push_str("|---|---|---|---|---|---|\n");
    for c in REGISTRY.contracts {
        let s = c.signature();
        out.push_str(&format!(
            "| `{}` | `{}` | {} | {} | {} | {} |\n",
            s.name,
            params_text(&types, s.params),
            s.cost.name(),
            if s.mode_dependent { "yes" } else { "no" },
            if s.goal_test { "yes" } else { "no" },
            s.doc
        ));
    }
    out
}

/// The table of sampler providers in `docs/language.md` section 9.2, generated from the
/// signatures.
pub fn samplers_markdown() -> String {
    let types = TypeTable::default();
    let mut out = String::new();
    out.push_str("| Provider | Inputs → outputs | Certifies (the only `:certified` forms accepted) | How it samples |\n");
    out.push_str("|---|---|---|---|\n");
    for smp in REGISTRY.samplers {
        let s = smp.signature();
        let slot = |x: &Slot| match x {
            Slot::In(i) => s.inputs.get(*i).map_or("?", |p| p.0),
            Slot::Out(i) => s.outputs.get(*i).map_or("?", |p| p.0),
        };
        let certifies: Vec<String> = s
            .certifies
            .iter()
            .map(|f| {
                let letter = f
                    .contract
                    .name
                    .chars()
                    .next()
                    .map_or('C', |c| c.to_ascii_uppercase());
                let args: Vec<String> = f.args.iter().map(|x| format!("?{}", slot(x))).collect();
                format!(
                    "`({letter} {})`, `{letter}` bound to `{}`",
                    args.join(" "),
                    f.contract.name
                )
            })
            .collect();
        out.push_str(&format!(
            "| `{}` | `{}` → `{}` | {} | {} |\n",
            s.name,
            params_text(&types, s.inputs),
            params_text(&types, s.outputs),
            certifies.join("; "),
            s.doc
        ));
    }
    out
}

/// The generated blocks of `docs/language.md`: (marker name, text).
pub fn generated_docs() -> Vec<(&'static str, String)> {
    vec![
        ("contract-providers", contracts_markdown()),
        ("sampler-providers", samplers_markdown()),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    #[test]
    fn names_are_unique_and_certificates_resolve() {
        let cat = catalogue();
        let names: HashSet<&str> = cat.contracts.iter().map(|c| c.name).collect();
        assert_eq!(names.len(), cat.contracts.len());
        let names: HashSet<&str> = cat.samplers.iter().map(|c| c.name).collect();
        assert_eq!(names.len(), cat.samplers.len());
        for s in &cat.samplers {
            for f in s.certifies {
                let c = REGISTRY
                    .contract_for(f.contract)
                    .unwrap_or_else(|| panic!("{}: {} not registered", s.name, f.contract.name));
                assert_eq!(c.signature().params.len(), f.args.len(), "{}", s.name);
                for slot in f.args {
                    match slot {
                        Slot::In(i) => assert!(*i < s.inputs.len(), "{}", s.name),
                        Slot::Out(i) => assert!(*i < s.outputs.len(), "{}", s.name),
                    }
                }
            }
        }
    }

    /// `docs/language.md` section 9 holds the generated tables; `UPDATE_DOCS=1` rewrites them.
    #[test]
    fn language_doc_provider_tables_are_current() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/language.md");
        let mut text = std::fs::read_to_string(path).expect("docs/language.md is readable");
        let mut stale = vec![];
        for (name, generated) in generated_docs() {
            let begin = format!(
                "<!-- BEGIN GENERATED {name}: UPDATE_DOCS=1 cargo test -p c3c-providers builtins -->\n"
            );
            let end = format!("<!-- END GENERATED {name} -->");
            let (Some(b), Some(e)) = (text.find(&begin), text.find(&end)) else {
                panic!("docs/language.md lacks the markers of `{name}`");
            };
            let body = format!("\n{generated}\n");
            if text[b + begin.len()..e] != body {
                stale.push(name);
                text = format!("{}{}{}", &text[..b + begin.len()], body, &text[e..]);
            }
        }
        if !stale.is_empty() {
            if std::env::var_os("UPDATE_DOCS").is_some() {
                std::fs::write(path, text).expect("docs/language.md is writable");
            } else {
                panic!(
                    "docs/language.md is out of date ({}): run `UPDATE_DOCS=1 cargo test -p c3c-providers builtins`",
                    stale.join(", ")
                );
            }
        }
    }
}
