//! Recognises a classical PDDL domain or problem, so that the reader reports one `E0010
//! pddl-file` diagnostic showing how its predicates, objects and effects map to `.c3`, instead
//! of one error per PDDL section.
//!
//! A domain is PDDL when it has a `(:predicates ...)` section, or `(:requirements ...)` naming
//! anything but `:c3` and no `(:variables ...)`. A problem is PDDL when it has an
//! `(:objects ...)` section, or an `(:init ...)` fact that is not `(= ...)`, and no
//! `(:world ...)`.

use crate::diagnostics::{codes, Diagnostic, Label};
use crate::sexp::{Sexp, SexpKind};

/// How many examples of each kind the diagnostic shows.
const SHOWN: usize = 3;

/// The s-expression as written (normalised spacing).
fn show(s: &Sexp) -> String {
    match &s.kind {
        SexpKind::List(items) => {
            let parts: Vec<String> = items.iter().map(show).collect();
            format!("({})", parts.join(" "))
        }
        SexpKind::Symbol(x) => x.to_string(),
        SexpKind::Keyword(k) => format!(":{k}"),
        SexpKind::Variable(v) => format!("?{v}"),
        SexpKind::Number(n) => format!("{n}"),
    }
}

/// The sections `(:KEY ...)` of a `define`, by keyword.
fn section<'a>(forms: &'a [Sexp], key: &str) -> Option<&'a Sexp> {
    forms.iter().find(|f| {
        f.as_list()
            .and_then(|l| l.first())
            .and_then(Sexp::as_keyword)
            == Some(key)
    })
}

fn items(s: &Sexp) -> &[Sexp] {
    s.as_list().map_or(&[], |l| &l[1..])
}

/// A PDDL parameter list `?a ?b - t ?c` as (name, type) pairs (`object` when untyped).
fn typed(list: &[Sexp]) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = vec![];
    let mut pending = 0;
    let mut i = 0;
    while i < list.len() {
        match &list[i].kind {
            SexpKind::Symbol(dash) if &**dash == "-" => {
                let ty = list.get(i + 1).map_or("object".to_string(), show);
                let n = out.len();
                for p in &mut out[n - pending..] {
                    p.1 = ty.clone();
                }
                pending = 0;
                i += 2;
                continue;
            }
            SexpKind::Variable(v) => {
                out.push((format!("?{v}"), "object".to_string()));
                pending += 1;
            }
            SexpKind::Symbol(v) => {
                out.push((v.to_string(), "object".to_string()));
                pending += 1;
            }
            _ => {}
        }
        i += 1;
    }
    out
}

/// The `.c3` state variable for a PDDL predicate `(P args)`: its last argument becomes the
/// value (for a predicate true of one value at a time); with fewer than two arguments, a
/// `real` flag (1 true, 0 false).
fn variable_for(pred: &Sexp) -> Option<String> {
    let l = pred.as_list()?;
    let name = l.first()?.as_symbol()?;
    let params = typed(&l[1..]);
    let decl = |ps: &[(String, String)]| -> String {
        ps.iter()
            .map(|(n, t)| format!(" {n} - {t}"))
            .collect::<String>()
    };
    Some(match params.split_last() {
        Some((last, rest)) if !rest.is_empty() => {
            format!("({name}{}) - {}", decl(rest), last.1)
        }
        _ => format!("({name}{}) - real", decl(&params)),
    })
}

/// A PDDL atom `(P a b)` as the `.c3` equality on its state variable.
fn atom_as_fact(atom: &Sexp) -> Option<String> {
    let l = atom.as_list()?;
    let name = l.first()?.as_symbol()?;
    let args: Vec<String> = l[1..].iter().map(show).collect();
    Some(match args.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("(= ({name} {}) {last})", rest.join(" ")),
        _ => format!(
            "(= ({name}{}) 1)",
            args.iter().map(|a| format!(" {a}")).collect::<String>()
        ),
    })
}

/// A PDDL effect literal as the `.c3` effect, or `None` for a deletion that the assignment
/// already implies.
fn effect_as_assign(lit: &Sexp) -> Option<String> {
    let l = lit.as_list()?;
    if l.first().and_then(Sexp::as_symbol) == Some("not") {
        let atom = l.get(1)?.as_list()?;
        let name = atom.first()?.as_symbol()?;
        if atom.len() <= 2 {
            let args: String = atom[1..].iter().map(|a| format!(" {}", show(a))).collect();
            return Some(format!("(assign ({name}{args}) 0)"));
        }
        return None;
    }
    let name = l.first()?.as_symbol()?;
    let args: Vec<String> = l[1..].iter().map(show).collect();
    Some(match args.split_last() {
        Some((last, rest)) if !rest.is_empty() => {
            format!("(assign ({name} {}) {last})", rest.join(" "))
        }
        _ => format!(
            "(assign ({name}{}) 1)",
            args.iter().map(|a| format!(" {a}")).collect::<String>()
        ),
    })
}

/// The literals of a PDDL condition or effect (`(and ...)` flattened).
fn literals(s: &Sexp) -> Vec<&Sexp> {
    match s.as_list() {
        Some(l) if l.first().and_then(Sexp::as_symbol) == Some("and") => {
            l[1..].iter().flat_map(literals).collect()
        }
        Some(l) if !l.is_empty() => vec![s],
        _ => vec![],
    }
}

/// The value after `:key` in a flat list of keyword-value pairs.
fn keyword_value<'a>(l: &'a [Sexp], key: &str) -> Option<&'a Sexp> {
    l.iter()
        .position(|x| x.as_keyword() == Some(key))
        .and_then(|i| l.get(i + 1))
}

/// The `E0010` diagnostic if the top-level form is a classical PDDL domain or problem.
/// What [`detect`] looks at in the items of a `define` after its header, kept while a file is
/// read one item at a time: the first section of each key it reads, cut to what it reads.
#[derive(Default)]
pub struct Sketch {
    kept: Vec<Sexp>,
}

impl Sketch {
    /// Keeps what [`detect`] would read of `item`.
    pub fn keep(&mut self, item: &Sexp) {
        let Some(l) = item.as_list() else { return };
        let Some(key) = l.first().and_then(Sexp::as_keyword) else {
            return;
        };
        if section(&self.kept, key).is_some() {
            return;
        }
        let rest = &l[1..];
        let kept: Vec<Sexp> = match key {
            "objects" | "action" => rest.to_vec(),
            "variables" | "world" => vec![],
            "predicates" => rest.iter().take(SHOWN).cloned().collect(),
            "requirements" => rest
                .iter()
                .filter(|k| k.as_keyword() != Some("c3"))
                .take(1)
                .cloned()
                .collect(),
            "init" => rest
                .iter()
                .filter(|f| {
                    f.as_list()
                        .and_then(|l| l.first())
                        .and_then(Sexp::as_symbol)
                        != Some("=")
                })
                .take(SHOWN)
                .cloned()
                .collect(),
            _ => return,
        };
        self.kept.push(Sexp {
            kind: SexpKind::List(std::iter::once(l[0].clone()).chain(kept).collect()),
            span: item.span,
        });
    }

    /// [`detect`] of the first form, given as its head (`define` and the header) with the
    /// items kept.
    pub fn detect(&self, head: &Sexp) -> Option<Diagnostic> {
        let l = head.as_list()?;
        let form = Sexp {
            kind: SexpKind::List(l.iter().take(2).chain(&self.kept).cloned().collect()),
            span: head.span,
        };
        detect(&form)
    }
}

pub fn detect(form: &Sexp) -> Option<Diagnostic> {
    let l = form.as_list()?;
    if l.first()?.as_symbol()? != "define" {
        return None;
    }
    let head = l.get(1)?.as_list()?;
    let kind = head.first()?.as_symbol()?;
    let body = &l[2..];
    match kind {
        "domain" => domain(body),
        "problem" => problem(body),
        _ => None,
    }
}

fn domain(body: &[Sexp]) -> Option<Diagnostic> {
    let predicates = section(body, "predicates");
    let foreign_requirements = section(body, "requirements").filter(|r| {
        items(r).iter().any(|k| k.as_keyword() != Some("c3"))
            && section(body, "variables").is_none()
    });
    let at = predicates.or(foreign_requirements)?;
    let mut d = Diagnostic::error(
        codes::PDDL_FILE,
        "this is a classical PDDL domain, not a C3 domain",
        Label::new(at.span, "PDDL, not C3"),
    );
    let preds: Vec<&Sexp> = predicates
        .map(|p| items(p).iter().collect())
        .unwrap_or_default();
    let vars: Vec<String> = preds
        .iter()
        .take(SHOWN)
        .filter_map(|p| variable_for(p))
        .collect();
    if !vars.is_empty() {
        d = d.with_note(format!(
            "predicates become state variables in `(:variables ...)`, the last argument the value (one at a time) or a `real` flag: {}",
            preds
                .iter()
                .take(SHOWN)
                .zip(&vars)
                .map(|(p, v)| format!("`{}` -> `{v}`", show(p)))
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    let actions: Vec<&[Sexp]> = body
        .iter()
        .filter_map(Sexp::as_list)
        .filter(|a| a.first().and_then(Sexp::as_keyword) == Some("action"))
        .collect();
    if let Some(a) = actions.first() {
        let name = a.get(1).map_or(String::new(), show);
        if let Some(pre) = keyword_value(a, "precondition") {
            let facts: Vec<String> = literals(pre)
                .into_iter()
                .take(SHOWN)
                .filter_map(atom_as_fact)
                .collect();
            if !facts.is_empty() {
                d = d.with_note(format!(
                    "preconditions become `:requirement (and ...)` equalities: in `{name}`, {}",
                    facts
                        .iter()
                        .map(|f| format!("`{f}`"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ));
            }
        }
        if let Some(eff) = keyword_value(a, "effect") {
            let lits = literals(eff);
            let shown: Vec<String> = lits
                .iter()
                .take(2 * SHOWN)
                .map(|lit| match effect_as_assign(lit) {
                    Some(x) => format!("`{}` -> `{x}`", show(lit)),
                    None => format!(
                        "`{}` -> nothing (the assignment replaces the old value)",
                        show(lit)
                    ),
                })
                .collect();
            if !shown.is_empty() {
                d = d.with_note(format!(
                    "effects become `(assign (VAR args) VALUE)`: in `{name}`, {}",
                    shown.join(", ")
                ));
            }
        }
    }
    Some(d.with_help(
        "a C3 domain has `(:variables ...)` compared with `=`, contracts bound to geometric providers, samplers and actions; see docs/language.md, and domains/minitaur.c3 for a complete one",
    ))
}

fn problem(body: &[Sexp]) -> Option<Diagnostic> {
    if section(body, "world").is_some() {
        return None;
    }
    let objects = section(body, "objects");
    let init = section(body, "init");
    let pddl_init: Vec<&Sexp> = init
        .map(|i| {
            items(i)
                .iter()
                .filter(|f| {
                    f.as_list()
                        .and_then(|l| l.first())
                        .and_then(Sexp::as_symbol)
                        != Some("=")
                })
                .collect()
        })
        .unwrap_or_default();
    let at = objects.or_else(|| pddl_init.first().copied())?;
    let mut d = Diagnostic::error(
        codes::PDDL_FILE,
        "this is a classical PDDL problem, not a C3 problem",
        Label::new(at.span, "PDDL, not C3"),
    );
    if let Some(o) = objects {
        let objs = typed(items(o));
        let shown: Vec<String> = objs
            .iter()
            .take(SHOWN)
            .map(|(n, t)| format!("`{n} - {t}`"))
            .collect();
        if !shown.is_empty() {
            d = d.with_note(format!(
                "objects are the entries of `(:world ...)`, each with its geometry (`surface`, `static`, `movable`, `robot`, `region`): {} -> e.g. `(static {} :on ground :z 0.5 :pose (2 0 0) :box (1 1))`",
                shown.join(", "),
                objs.first().map_or("NAME", |o| o.0.as_str())
            ));
        }
    }
    let facts: Vec<String> = pddl_init
        .iter()
        .take(SHOWN)
        .filter_map(|f| atom_as_fact(f).map(|x| format!("`{}` -> `{x}`", show(f))))
        .collect();
    if !facts.is_empty() {
        d = d.with_note(format!(
            "initial facts become `(:init (= (VAR args) VALUE) ...)` for the variables not bound to the world: {}",
            facts.join(", ")
        ));
    }
    Some(d.with_help(
        "a C3 problem has `(:domain NAME)`, `(:world ...)` with the robot, optional `(:init ...)` and `(:goal ...)`; see docs/language.md §7 and problems/toy.c3",
    ))
}
