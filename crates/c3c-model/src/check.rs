//! Checks a domain AST into a [`Domain`], and resolves terms and conditions (shared with the
//! problem checker).

use super::signature::{self, Catalogue, Slot};
use super::types::{builtin_id, Builtin, Ty, TypeTable};
use super::*;
use crate::lints;
use c3c_syntax::ast;
use c3c_syntax::diagnostics::{codes, did_you_mean, plural, Diagnostic, Diagnostics, Label};
use std::collections::{HashMap, HashSet};
use std::sync::Arc;

/// Names visible to a term: action parameters and (in problems) objects.
pub struct Scope<'a> {
    pub params: &'a [(String, Ty, Span)],
    pub objects: &'a [(String, Ty, Span)],
    pub what: &'a str,
}

pub struct Checker<'d> {
    pub types: &'d TypeTable,
    /// The providers declarations can be bound to.
    pub catalogue: &'d Catalogue,
    pub variables: &'d [Variable],
    pub contracts: &'d [Contract],
    pub diags: &'d mut Diagnostics,
    /// Names declared but rejected (their declaration had an error, already reported): uses
    /// of them fail quietly instead of cascading into "unknown name" errors.
    pub rejected: HashSet<String>,
    var_index: HashMap<&'d str, usize>,
    contract_index: HashMap<&'d str, usize>,
}

/// `?name` is not a parameter; the suggestion compares names without their `?`.
fn unknown_parameter<'a>(id: &ast::Ident, names: impl Iterator<Item = &'a str>) -> Diagnostic {
    let mut d = Diagnostic::error(
        codes::UNKNOWN_NAME,
        format!("unknown parameter `?{}`", id.name),
        Label::new(id.span, "no parameter of this name"),
    );
    if let Some(s) = did_you_mean(&id.name, names) {
        d = d.with_help(format!("did you mean `?{s}`?"));
    }
    d
}

fn unknown(span: Span, kind: &str, name: &str, candidates: Vec<&str>) -> Diagnostic {
    let mut d = Diagnostic::error(
        codes::UNKNOWN_NAME,
        format!("unknown {kind} `{name}`"),
        Label::new(span, format!("no {kind} of this name")),
    );
    if let Some(s) = did_you_mean(name, candidates.iter().copied()) {
        d = d.with_help(format!("did you mean `{s}`?"));
    }
    d
}

impl<'d> Checker<'d> {
    pub fn new(
        types: &'d TypeTable,
        catalogue: &'d Catalogue,
        variables: &'d [Variable],
        contracts: &'d [Contract],
        diags: &'d mut Diagnostics,
    ) -> Checker<'d> {
        let mut var_index = HashMap::new();
        for (i, v) in variables.iter().enumerate() {
            var_index.entry(v.name.as_str()).or_insert(i);
        }
        let mut contract_index = HashMap::new();
        for (i, c) in contracts.iter().enumerate() {
            contract_index.entry(c.name.as_str()).or_insert(i);
        }
        Checker {
            types,
            catalogue,
            variables,
            contracts,
            diags,
            rejected: HashSet::new(),
            var_index,
            contract_index,
        }
    }

    fn variable(&self, name: &str) -> Option<usize> {
        self.var_index.get(name).copied()
    }

    fn contract(&self, name: &str) -> Option<usize> {
        self.contract_index.get(name).copied()
    }

    pub fn resolve_type(&mut self, t: &ast::TypeExpr) -> Option<Ty> {
        let mut out = vec![];
        for n in &t.names {
            match self.types.lookup(&n.name) {
                Some(id) => out.push(id),
                None => {
                    self.diags.push(unknown(
                        n.span,
                        "type",
                        &n.name,
                        self.types.names().collect(),
                    ));
                    return None;
                }
            }
        }
        out.sort_unstable();
        out.dedup();
        let ty = Ty(out);
        // Every member counts: `(either robot pose)` is neither an object nor a pose.
        if let Some(why) = self.types.mixed_union(&ty) {
            self.diags.push(
                Diagnostic::error(codes::TYPE_MISMATCH, why, Label::new(t.span, "this union"))
                    .with_help(
                        "a union combines object types (and `none`); `pose` and `real` stand alone",
                    ),
            );
            return None;
        }
        Some(ty)
    }

    pub fn params(&mut self, ps: &[ast::Param], what: &str) -> Option<Vec<(String, Ty, Span)>> {
        let mut out: Vec<(String, Ty, Span)> = vec![];
        let mut ok = true;
        for p in ps {
            if let Some((_, _, first)) = out.iter().find(|(n, _, _)| **n == *p.name.name) {
                self.diags.push(
                    Diagnostic::error(
                        codes::DUPLICATE,
                        format!("parameter `?{}` is declared twice in {what}", p.name.name),
                        Label::new(p.name.span, "declared again here"),
                    )
                    .with_secondary(Label::new(*first, "first declared here")),
                );
                ok = false;
                continue;
            }
            match self.resolve_type(&p.ty) {
                Some(ty) => out.push((p.name.name.to_string(), ty, p.name.span)),
                None => ok = false,
            }
        }
        ok.then_some(out)
    }

    /// Resolves a term and returns it with its type.
    pub fn term(&mut self, e: &ast::Expr, scope: &Scope) -> Option<(Term, Ty)> {
        match e {
            ast::Expr::Param(id) => match scope.params.iter().position(|(n, _, _)| **n == *id.name)
            {
                Some(i) => Some((Term::Param(i), scope.params[i].1.clone())),
                None => {
                    self.diags.push(unknown_parameter(
                        id,
                        scope.params.iter().map(|(n, _, _)| n.as_str()),
                    ));
                    None
                }
            },
            ast::Expr::Name(id) if &*id.name == "none" => Some((Term::None, Ty::of(Builtin::None))),
            ast::Expr::Name(id) => match scope.objects.iter().position(|(n, _, _)| **n == *id.name)
            {
                Some(i) => Some((Term::Object(i), scope.objects[i].1.clone())),
                None if self.rejected.contains(&*id.name) => None,
                None => {
                    let mut d = unknown(
                        id.span,
                        "object",
                        &id.name,
                        scope.objects.iter().map(|(n, _, _)| n.as_str()).collect(),
                    );
                    if d.help.is_none() && scope.params.iter().any(|(n, _, _)| **n == *id.name) {
                        d = d.with_help(format!(
                            "parameters start with `?`: did you mean `?{}`?",
                            id.name
                        ));
                    } else if d.help.is_none() && scope.objects.is_empty() {
                        d = d.with_help("a domain knows no objects: use a `?parameter` or `none`");
                    }
                    self.diags.push(d);
                    None
                }
            },
            ast::Expr::Number(n, _) => Some((Term::Number(*n), Ty::of(Builtin::Real))),
            ast::Expr::Pose(p, _) => Some((
                Term::Pose(Pose::new(p[0], p[1], p[2])),
                Ty::of(Builtin::Pose),
            )),
            ast::Expr::Call(c) => self.call_term(c, scope),
        }
    }

    /// Resolves a call used as a value (what [`Checker::term`] does with an `Expr::Call`).
    pub fn call_term(&mut self, c: &ast::Call, scope: &Scope) -> Option<(Term, Ty)> {
        if let Some(vi) = self.variable(&c.name.name) {
            let variables = self.variables;
            let v = &variables[vi];
            let args = self.args(c, &v.signature, "state variable", v.span, scope)?;
            return Some((Term::Var(vi, args), v.value.clone()));
        }
        if let Some(f) = signature::function(&c.name.name) {
            let expected: Vec<(String, Ty)> = f
                .params
                .iter()
                .map(|t| (String::new(), Ty::from_builtins(t)))
                .collect();
            let args = self.args_builtin(c, &expected, "function", scope)?;
            return Some((Term::Func(f.func, args), Ty::of(f.result)));
        }
        if let Some(ci) = self.contract(&c.name.name) {
            self.diags.push(
                Diagnostic::error(
                    codes::TYPE_MISMATCH,
                    format!("contract `{}` is a condition, not a value", c.name.name),
                    Label::new(c.name.span, "used as a value here"),
                )
                .with_secondary(Label::new(
                    self.contracts[ci].span,
                    format!("`{}` is declared here", c.name.name),
                )),
            );
            return None;
        }
        if self.rejected.contains(&*c.name.name) {
            return None;
        }
        let mut cands: Vec<&str> = self.variables.iter().map(|v| v.name.as_str()).collect();
        cands.extend(signature::FUNCTIONS.iter().map(|f| f.name));
        self.diags.push(unknown(
            c.name.span,
            "state variable or function",
            &c.name.name,
            cands,
        ));
        None
    }

    /// `(?r - robot ?s - body)`, or `(robot body)` for unnamed parameters.
    fn signature_text(&self, expected: &[(String, Ty)]) -> String {
        let parts: Vec<String> = expected
            .iter()
            .map(|(n, t)| {
                if n.is_empty() {
                    self.types.display(t)
                } else {
                    format!("?{n} - {}", self.types.display(t))
                }
            })
            .collect();
        format!("({})", parts.join(" "))
    }

    fn arity_error(&self, c: &ast::Call, expected: &[(String, Ty)], kind: &str) -> Diagnostic {
        let given = c.args.len();
        Diagnostic::error(
            codes::WRONG_ARITY,
            format!(
                "{kind} `{}` takes {}, but {given} {} given",
                c.name.name,
                plural(expected.len(), "argument"),
                if given == 1 { "was" } else { "were" }
            ),
            Label::new(c.span, format!("{} here", plural(given, "argument"))),
        )
        .with_help(format!(
            "`{}` takes {}",
            c.name.name,
            self.signature_text(expected)
        ))
    }

    fn args_builtin(
        &mut self,
        c: &ast::Call,
        expected: &[(String, Ty)],
        kind: &str,
        scope: &Scope,
    ) -> Option<Vec<Term>> {
        if c.args.len() != expected.len() {
            let d = self.arity_error(c, expected, kind);
            self.diags.push(d);
            return None;
        }
        self.typed_args(c, expected, scope, None)
    }

    /// Checks arity and argument types of a call against a declaration.
    pub fn args(
        &mut self,
        c: &ast::Call,
        expected: &[(String, Ty)],
        kind: &str,
        decl: Span,
        scope: &Scope,
    ) -> Option<Vec<Term>> {
        if c.args.len() != expected.len() {
            let d = self
                .arity_error(c, expected, kind)
                .with_secondary(Label::new(
                    decl,
                    format!("`{}` is declared here", c.name.name),
                ));
            self.diags.push(d);
            return None;
        }
        self.typed_args(c, expected, scope, Some(decl))
    }

    /// Argument types; each mismatch also points at the declaration `decl` when there is one.
    fn typed_args(
        &mut self,
        c: &ast::Call,
        expected: &[(String, Ty)],
        scope: &Scope,
        decl: Option<Span>,
    ) -> Option<Vec<Term>> {
        let mut out = vec![];
        let mut ok = true;
        for (i, (a, (pname, ety))) in c.args.iter().zip(expected).enumerate() {
            match self.term(a, scope) {
                Some((t, ty)) => {
                    if !self.types.ty_within(&ty, ety) {
                        let which = if pname.is_empty() {
                            format!("argument {}", i + 1)
                        } else {
                            format!("argument {} (`?{pname}`)", i + 1)
                        };
                        let mut d = Diagnostic::error(
                            codes::TYPE_MISMATCH,
                            format!(
                                "{which} of `{}` must be {}, but this is {}",
                                c.name.name,
                                self.types.display(ety),
                                self.types.display(&ty)
                            ),
                            Label::new(a.span(), format!("this is {}", self.types.display(&ty))),
                        );
                        if let Some(decl) = decl {
                            d = d.with_secondary(Label::new(
                                decl,
                                format!(
                                    "`{}` is declared here, with {}",
                                    c.name.name,
                                    self.signature_text(expected)
                                ),
                            ));
                        }
                        self.diags.push(d);
                        ok = false;
                    }
                    out.push(t);
                }
                None => ok = false,
            }
        }
        ok.then_some(out)
    }

    pub fn condition(&mut self, c: &ast::Condition, scope: &Scope) -> Option<CondAt> {
        let span = c.span();
        match c {
            ast::Condition::Eq(a, b, _) | ast::Condition::Neq(a, b, _) => {
                let (ta, tya) = self.term(a, scope)?;
                let (tb, tyb) = self.term(b, scope)?;
                if !self.types.ty_overlaps(&tya, &tyb) {
                    self.diags.push(
                        Diagnostic::error(
                            codes::TYPE_MISMATCH,
                            format!(
                                "cannot compare {} with {}: the two sides can never be equal",
                                self.types.display(&tya),
                                self.types.display(&tyb)
                            ),
                            Label::new(b.span(), format!("this is {}", self.types.display(&tyb))),
                        )
                        .with_secondary(Label::new(
                            a.span(),
                            format!("this is {}", self.types.display(&tya)),
                        )),
                    );
                    return None;
                }
                let cond = if matches!(c, ast::Condition::Eq(..)) {
                    Cond::Eq(ta, tb)
                } else {
                    Cond::Neq(ta, tb)
                };
                Some(CondAt { cond, span })
            }
            ast::Condition::Call(call) => {
                let Some(ci) = self.contract(&call.name.name) else {
                    if self.rejected.contains(&*call.name.name) {
                        return None;
                    }
                    if self.variable(&call.name.name).is_some() {
                        self.diags.push(
                            Diagnostic::error(
                                codes::TYPE_MISMATCH,
                                format!(
                                    "state variable `{}` is a value, not a condition",
                                    call.name.name
                                ),
                                Label::new(call.span, "used as a condition here"),
                            )
                            .with_help(format!("compare it: `(= ({} ...) VALUE)`", call.name.name)),
                        );
                    } else {
                        let mut d = unknown(
                            call.name.span,
                            "contract",
                            &call.name.name,
                            self.contracts.iter().map(|k| k.name.as_str()).collect(),
                        );
                        if d.help.is_none() && self.catalogue.contract(&call.name.name).is_some() {
                            d = d.with_help(format!(
                                "`{0}` is a contract provider: declare a contract bound to it, `(:contract NAME :parameters (...) :provider {0})`, and call that",
                                call.name.name
                            ));
                        }
                        self.diags.push(d);
                    }
                    return None;
                };
                let contracts = self.contracts;
                let k = &contracts[ci];
                let args = self.args(call, &k.params, "contract", k.span, scope)?;
                Some(CondAt {
                    cond: Cond::Contract(ci, args),
                    span,
                })
            }
        }
    }
}

fn duplicate(kind: &str, name: &str, span: Span, first: Span) -> Diagnostic {
    Diagnostic::error(
        codes::DUPLICATE,
        format!("{kind} `{name}` is declared twice"),
        Label::new(span, "declared again here"),
    )
    .with_secondary(Label::new(first, "first declared here"))
}

fn unknown_provider(id: &ast::Ident, kind: &str, names: Vec<&str>) -> Diagnostic {
    let mut d = Diagnostic::error(
        codes::UNKNOWN_PROVIDER,
        format!("unknown {kind} provider `{}`", id.name),
        Label::new(id.span, "no built-in provider of this name"),
    );
    d = match did_you_mean(&id.name, names.iter().copied()) {
        Some(s) => d.with_help(format!("did you mean `{s}`?")),
        None => d.with_help(format!(
            "the built-in {kind} providers are: {}",
            names.join(", ")
        )),
    };
    d
}

/// Checks a domain. Returns the model (if no errors) and every diagnostic (errors and lints).
///
/// The phases follow the order in which declarations can refer to each other: types, state
/// variables (and their world bindings), contracts, samplers (which call contracts), actions
/// (which call all of them); then the usage lints.
///
/// The AST is taken by value so that its parts are freed as soon as they are checked: each
/// contract and each action once checked (what the usage lints need of an action is noted
/// first); and once the domain has an error no action's model is kept, since no model will be
/// returned.
pub fn check_domain(d: ast::Domain, catalogue: &Catalogue) -> (Option<Domain>, Diagnostics) {
    let mut diags = Diagnostics::default();
    let types = check_types(&d, &mut diags);
    // Names whose declaration was rejected (the error is reported once, at the declaration).
    let mut rejected: HashSet<String> = HashSet::new();
    let variables = check_variables(&d, &types, catalogue, &mut rejected, &mut diags);
    let ast::Domain {
        name,
        contracts: contract_decls,
        samplers: sampler_decls,
        actions: action_decls,
        ..
    } = d;
    let contracts = check_contracts(
        contract_decls,
        &types,
        catalogue,
        &variables,
        &mut rejected,
        &mut diags,
    );
    let samplers = check_samplers(
        &sampler_decls,
        &types,
        catalogue,
        &variables,
        &contracts,
        &mut rejected,
        &mut diags,
    );
    let mut usage = lints::Usage::default();
    for s in &sampler_decls {
        usage.sampler(s);
    }
    let actions = check_actions(
        action_decls,
        &types,
        catalogue,
        &variables,
        &contracts,
        &samplers,
        rejected,
        &mut usage,
        &mut diags,
    );
    lints::usage_lints(&sampler_decls, &usage, &contracts, &variables, &mut diags);

    if diags.has_errors() {
        return (None, diags);
    }
    (
        Some(Domain {
            name: name.name.to_string(),
            name_span: name.span,
            catalogue: catalogue.clone(),
            types,
            variables,
            contracts,
            samplers,
            actions,
        }),
        diags,
    )
}

/// Types first: `(:types a - b)` in any order.
fn check_types(d: &ast::Domain, diags: &mut Diagnostics) -> TypeTable {
    let mut types = TypeTable::default();
    let mut pending: Vec<&ast::TypeDecl> = d.types.iter().collect();
    for td in &pending {
        if let Some(existing) = types.lookup(&td.name.name) {
            match types.span(existing) {
                Some(first) => diags.push(duplicate("type", &td.name.name, td.name.span, first)),
                None => diags.push(Diagnostic::error(
                    codes::DUPLICATE,
                    format!(
                        "type `{}` is built in and cannot be redeclared",
                        td.name.name
                    ),
                    Label::new(td.name.span, "redeclared here"),
                )),
            }
            continue;
        }
        types.add(&td.name.name, Some(td.name.span));
    }
    pending.retain(|td| {
        types
            .lookup(&td.name.name)
            .is_some_and(|i| types.span(i) == Some(td.name.span))
    });
    for td in pending {
        // Every pending name was added above.
        let Some(id) = types.lookup(&td.name.name) else {
            continue;
        };
        if td.parent.names.len() != 1 {
            diags.push(Diagnostic::error(
                codes::TYPE_MISMATCH,
                "a type has exactly one parent type",
                Label::new(td.parent.span, "expected one type name"),
            ));
            continue;
        }
        let pn = &td.parent.names[0];
        match types.lookup(&pn.name) {
            Some(p) if types.is_subtype(p, id) => diags.push(Diagnostic::error(
                codes::TYPE_MISMATCH,
                format!("type `{}` cannot be its own ancestor", td.name.name),
                Label::new(pn.span, "this makes a cycle"),
            )),
            Some(p) if !types.is_object_type(p) || p == builtin_id(Builtin::Robot) => {
                diags.push(Diagnostic::error(
                    codes::TYPE_MISMATCH,
                    format!("`{}` cannot have subtypes", pn.name),
                    Label::new(
                        pn.span,
                        "only body, surface, static, movable and region take subtypes",
                    ),
                ))
            }
            Some(p) => types.set_parent(id, p),
            None => diags.push(unknown(pn.span, "type", &pn.name, types.names().collect())),
        }
    }
    types
}

/// State variables, then their `:world` bindings. A variable bound with the wrong signature is
/// rejected: its uses, written for the signature the binding needs, would only repeat the error.
fn check_variables(
    d: &ast::Domain,
    types: &TypeTable,
    catalogue: &Catalogue,
    rejected: &mut HashSet<String>,
    diags: &mut Diagnostics,
) -> Vec<Variable> {
    let mut variables: Vec<Variable> = vec![];
    {
        let mut ck = Checker::new(types, catalogue, &[], &[], diags);
        let mut seen: HashMap<&str, Span> = HashMap::new();
        for v in &d.variables {
            if let Some(first) = seen.get(v.name.as_str()) {
                ck.diags.push(duplicate(
                    "state variable",
                    &v.name.name,
                    v.name.span,
                    *first,
                ));
                continue;
            }
            seen.insert(&v.name.name, v.name.span);
            let Some(params) = ck.params(&v.params, &format!("state variable `{}`", v.name.name))
            else {
                rejected.insert(v.name.name.to_string());
                continue;
            };
            let Some(value) = ck.resolve_type(&v.value) else {
                rejected.insert(v.name.name.to_string());
                continue;
            };
            for (n, t, s) in &params {
                if !ck.types.all_objects(t) {
                    ck.diags.push(Diagnostic::error(
                        codes::TYPE_MISMATCH,
                        format!(
                            "state variables are indexed by objects, but `?{n}` is {}",
                            ck.types.display(t)
                        ),
                        Label::new(*s, "not an object type"),
                    ));
                }
            }
            let world = match &v.world {
                Some(w) => match WorldRole::parse(&w.name) {
                    Some(r) => Some(r),
                    None => {
                        ck.diags.push(unknown(
                            w.span,
                            "world binding",
                            &w.name,
                            WorldRole::NAMES.to_vec(),
                        ));
                        None
                    }
                },
                None => None,
            };
            variables.push(Variable {
                name: v.name.name.to_string(),
                signature: params
                    .iter()
                    .map(|(n, t, _)| (n.clone(), t.clone()))
                    .collect(),
                params: params.into_iter().map(|(_, t, _)| t).collect(),
                value,
                world,
                span: v.name.span,
            });
        }
    }
    for name in check_world_bindings(types, &variables, d, diags) {
        variables.retain(|v| v.name != name);
        rejected.insert(name);
    }
    variables
}

/// Contracts: each bound to a built-in provider whose signature its parameters fit.
fn check_contracts(
    decls: Vec<ast::ContractDecl>,
    types: &TypeTable,
    catalogue: &Catalogue,
    variables: &[Variable],
    rejected: &mut HashSet<String>,
    diags: &mut Diagnostics,
) -> Vec<Contract> {
    let mut contracts: Vec<Contract> = vec![];
    {
        let mut ck = Checker::new(types, catalogue, variables, &[], diags);
        let mut seen: HashMap<Arc<str>, Span> = HashMap::new();
        // Each declaration is freed once checked.
        for c in decls {
            if let Some(first) = seen.get(c.name.as_str()) {
                ck.diags
                    .push(duplicate("contract", &c.name.name, c.name.span, *first));
                continue;
            }
            seen.insert(c.name.name.clone(), c.name.span);
            let Some((provider, sig)) = catalogue.contract(&c.provider.name) else {
                ck.diags.push(unknown_provider(
                    &c.provider,
                    "contract",
                    catalogue.contracts.iter().map(|s| s.name).collect(),
                ));
                rejected.insert(c.name.name.to_string());
                continue;
            };
            let Some(params) = ck.params(&c.params, &format!("contract `{}`", c.name.name)) else {
                rejected.insert(c.name.name.to_string());
                continue;
            };
            if !signature_fits(
                &mut ck,
                &params,
                sig.params,
                &c.name,
                &c.provider,
                "contract",
                c.span,
            ) {
                rejected.insert(c.name.name.to_string());
                continue;
            }
            contracts.push(Contract {
                name: c.name.name.to_string(),
                params: params.into_iter().map(|(n, t, _)| (n, t)).collect(),
                provider,
                sig,
                span: c.name.span,
            });
        }
    }
    contracts
}

/// Samplers: each bound to a built-in provider, inputs and outputs fitting its signature, and
/// certifying only facts the provider guarantees.
fn check_samplers(
    decls: &[ast::SamplerDecl],
    types: &TypeTable,
    catalogue: &Catalogue,
    variables: &[Variable],
    contracts: &[Contract],
    rejected: &mut HashSet<String>,
    diags: &mut Diagnostics,
) -> Vec<Sampler> {
    let mut samplers: Vec<Sampler> = vec![];
    {
        let mut ck = Checker::new(types, catalogue, variables, contracts, diags);
        ck.rejected = std::mem::take(rejected);
        let mut seen: HashMap<&str, Span> = HashMap::new();
        for s in decls {
            if let Some(first) = seen.get(s.name.as_str()) {
                ck.diags
                    .push(duplicate("sampler", &s.name.name, s.name.span, *first));
                continue;
            }
            seen.insert(&s.name.name, s.name.span);
            let Some((provider, sig)) = catalogue.sampler(&s.provider.name) else {
                ck.diags.push(unknown_provider(
                    &s.provider,
                    "sampler",
                    catalogue.samplers.iter().map(|s| s.name).collect(),
                ));
                ck.rejected.insert(s.name.name.to_string());
                continue;
            };
            let what = format!("sampler `{}`", s.name.name);
            let (Some(inputs), Some(outputs)) =
                (ck.params(&s.inputs, &what), ck.params(&s.outputs, &what))
            else {
                ck.rejected.insert(s.name.name.to_string());
                continue;
            };
            if let Some((n, _, sp)) = inputs
                .iter()
                .find(|(n, _, _)| outputs.iter().any(|(m, _, _)| m == n))
            {
                ck.diags.push(Diagnostic::error(
                    codes::DUPLICATE,
                    format!(
                        "`?{n}` is both an input and an output of sampler `{}`",
                        s.name.name
                    ),
                    Label::new(*sp, "declared as input here"),
                ));
                ck.rejected.insert(s.name.name.to_string());
                continue;
            }
            if !signature_fits(
                &mut ck,
                &inputs,
                sig.inputs,
                &s.name,
                &s.provider,
                "sampler (inputs)",
                s.span,
            ) || !signature_fits(
                &mut ck,
                &outputs,
                sig.outputs,
                &s.name,
                &s.provider,
                "sampler (outputs)",
                s.span,
            ) {
                ck.rejected.insert(s.name.name.to_string());
                continue;
            }
            // Certified facts: each must be guaranteed by the provider.
            let (certified, all_checked) =
                check_certificates(&mut ck, s, sig, &inputs, &outputs, contracts);
            // A fact that failed to check may have mentioned an output: no warning then.
            if all_checked {
                lints::uncertified_sampler_output::check(
                    &s.name.name,
                    &outputs,
                    &certified,
                    ck.diags,
                );
            }
            samplers.push(Sampler {
                name: s.name.name.to_string(),
                inputs: inputs.into_iter().map(|(n, t, _)| (n, t)).collect(),
                outputs: outputs.into_iter().map(|(n, t, _)| (n, t)).collect(),
                provider,
                sig,
                certified,
                span: s.name.span,
            });
        }
        *rejected = std::mem::take(&mut ck.rejected);
    }
    samplers
}

/// Actions, each checked by [`check_action`].
/// Checks the actions one at a time, each freed once checked (after `usage` has noted what it
/// uses). Once there is an error (in this phase or before) no model is kept.
#[allow(clippy::too_many_arguments)] // the declarations checked so far, each its own table
fn check_actions(
    decls: Vec<ast::ActionDecl>,
    types: &TypeTable,
    catalogue: &Catalogue,
    variables: &[Variable],
    contracts: &[Contract],
    samplers: &[Sampler],
    rejected: HashSet<String>,
    usage: &mut lints::Usage,
    diags: &mut Diagnostics,
) -> Vec<Action> {
    let mut actions: Vec<Action> = vec![];
    {
        let mut ck = Checker::new(types, catalogue, variables, contracts, diags);
        ck.rejected = rejected;
        let mut failed = ck.diags.has_errors();
        let mut seen: HashMap<Arc<str>, Span> = HashMap::new();
        for a in decls {
            usage.action(&a);
            if let Some(first) = seen.get(a.name.as_str()) {
                ck.diags
                    .push(duplicate("action", &a.name.name, a.name.span, *first));
                failed = true;
                continue;
            }
            let act = check_action(&mut ck, &a, samplers);
            seen.insert(a.name.name, a.name.span);
            failed = failed || ck.diags.has_errors();
            match act {
                Some(act) if !failed => actions.push(act),
                _ => {}
            }
            if failed && !actions.is_empty() {
                actions = vec![];
            }
        }
    }
    actions.shrink_to_fit();
    actions
}

/// The certified facts of a sampler, each of which its provider must guarantee; and whether
/// every fact checked (a fact that failed may have mentioned an output).
fn check_certificates(
    ck: &mut Checker,
    s: &ast::SamplerDecl,
    sig: &signature::SamplerSig,
    inputs: &[(String, Ty, Span)],
    outputs: &[(String, Ty, Span)],
    contracts: &[Contract],
) -> (Vec<Certified>, bool) {
    let mut certified = vec![];
    let mut all_checked = true;
    let all: Vec<(String, Ty, Span)> = inputs.iter().chain(outputs.iter()).cloned().collect();
    for fact in &s.certified {
        let scope = Scope {
            params: &all,
            objects: &[],
            what: "sampler",
        };
        let Some(CondAt {
            cond: Cond::Contract(ci, args),
            ..
        }) = ck.condition(&ast::Condition::Call(fact.clone()), &scope)
        else {
            all_checked = false;
            continue;
        };
        let mut slots = vec![];
        let mut ok = true;
        for a in &args {
            match a {
                Term::Param(i) if *i < inputs.len() => slots.push(Slot::In(*i)),
                Term::Param(i) => slots.push(Slot::Out(*i - inputs.len())),
                _ => ok = false,
            }
        }
        let kind = contracts[ci].sig;
        let guaranteed = ok
            && sig
                .certifies
                .iter()
                .any(|f| f.contract.name == kind.name && f.args == slots.as_slice());
        if !guaranteed {
            all_checked = false;
            let offers: Vec<String> = sig
                .certifies
                .iter()
                .map(|f| {
                    let args: Vec<String> = f
                        .args
                        .iter()
                        .map(|x| match x {
                            Slot::In(i) => inputs
                                .get(*i)
                                .map(|p| format!("?{}", p.0))
                                .unwrap_or_default(),
                            Slot::Out(i) => outputs
                                .get(*i)
                                .map(|p| format!("?{}", p.0))
                                .unwrap_or_default(),
                        })
                        .collect();
                    let provider = f.contract.name;
                    match contracts.iter().find(|c| c.sig.name == provider) {
                        Some(c) => format!("`({} {})`", c.name, args.join(" ")),
                        None => format!(
                            "`(C {})` for a contract C bound to provider `{provider}`",
                            args.join(" ")
                        ),
                    }
                })
                .collect();
            ck.diags.push(
                Diagnostic::error(
                    codes::BAD_CERTIFICATE,
                    format!(
                        "sampler provider `{}` does not guarantee `{}`",
                        sig.name,
                        fact_text(fact)
                    ),
                    Label::new(fact.span, "not certified by the provider"),
                )
                .with_secondary(Label::new(
                    s.provider.span,
                    format!("`{}` is chosen here", sig.name),
                ))
                .with_note(format!(
                    "`{}` is bound to the `{}` contract provider",
                    contracts[ci].name, kind.name
                ))
                .with_help(format!(
                    "`{}` certifies only {}",
                    sig.name,
                    offers.join(", ")
                )),
            );
            continue;
        }
        certified.push(Certified {
            contract: ci,
            args: slots,
        });
    }
    (certified, all_checked)
}

/// `(name args...)` as written, for messages.
fn fact_text(c: &ast::Call) -> String {
    let mut out = format!("({}", c.name.name);
    for a in &c.args {
        out.push(' ');
        match a {
            ast::Expr::Param(i) => out.push_str(&format!("?{}", i.name)),
            ast::Expr::Name(i) => out.push_str(&i.name),
            ast::Expr::Number(n, _) => out.push_str(&n.to_string()),
            ast::Expr::Pose(p, _) => out.push_str(&format!("({} {} {})", p[0], p[1], p[2])),
            ast::Expr::Call(c) => out.push_str(&fact_text(c)),
        }
    }
    out.push(')');
    out
}

/// A declared signature must fit the provider's: same arity, each declared type within the
/// provider's expected type.
fn signature_fits(
    ck: &mut Checker,
    params: &[(String, Ty, Span)],
    expected: &[(&str, signature::ArgType)],
    name: &ast::Ident,
    provider: &ast::Ident,
    kind: &str,
    decl: Span,
) -> bool {
    let expected_text: Vec<String> = expected
        .iter()
        .map(|(n, t)| format!("?{n} - {}", ck.types.display(&Ty::from_builtins(t))))
        .collect();
    if params.len() != expected.len() {
        ck.diags.push(
            Diagnostic::error(
                codes::WRONG_ARITY,
                format!(
                    "{kind} `{}` declares {}, but provider `{}` takes {}",
                    name.name,
                    plural(params.len(), "parameter"),
                    provider.name,
                    expected.len()
                ),
                Label::new(
                    name.span,
                    format!("{} declared", plural(params.len(), "parameter")),
                ),
            )
            .with_secondary(Label::new(provider.span, "provider chosen here"))
            .with_help(format!(
                "`{}` takes ({})",
                provider.name,
                expected_text.join(" ")
            )),
        );
        let _ = decl;
        return false;
    }
    let mut ok = true;
    for ((n, t, s), (en, et)) in params.iter().zip(expected) {
        let ety = Ty::from_builtins(et);
        if !ck.types.ty_within(t, &ety) {
            ck.diags.push(
                Diagnostic::error(
                    codes::TYPE_MISMATCH,
                    format!(
                        "parameter `?{n}` is {}, but provider `{}` expects {} for `{en}`",
                        ck.types.display(t),
                        provider.name,
                        ck.types.display(&ety)
                    ),
                    Label::new(*s, format!("declared {}", ck.types.display(t))),
                )
                .with_secondary(Label::new(provider.span, "provider chosen here")),
            );
            ok = false;
        }
    }
    ok
}

/// Checks the `:world` bindings; returns the variables bound with the wrong signature.
fn check_world_bindings(
    types: &TypeTable,
    vars: &[Variable],
    d: &ast::Domain,
    diags: &mut Diagnostics,
) -> Vec<String> {
    let mut bad = vec![];
    let agent = Ty::from_builtins(&[Builtin::Robot, Builtin::Movable]);
    for role in [WorldRole::Pose, WorldRole::Support, WorldRole::Holding] {
        let bound: Vec<&Variable> = vars.iter().filter(|v| v.world == Some(role)).collect();
        let role_name = match role {
            WorldRole::Pose => "pose",
            WorldRole::Support => "support",
            WorldRole::Holding => "holding",
        };
        if bound.len() > 1 {
            diags.push(
                Diagnostic::error(
                    codes::WORLD_BINDING,
                    format!("two state variables are bound to the world's `{role_name}`"),
                    Label::new(bound[1].span, "bound again here"),
                )
                .with_secondary(Label::new(bound[0].span, "first bound here")),
            );
        }
        let Some(v) = bound.first() else {
            if role != WorldRole::Holding {
                diags.push(
                    Diagnostic::error(
                        codes::WORLD_BINDING,
                        format!("no state variable is bound to the world's `{role_name}`"),
                        Label::new(d.name.span, "in this domain"),
                    )
                    .with_help(match role {
                        WorldRole::Pose => {
                            "declare e.g. `(pose ?b - (either robot movable)) - pose :world pose`"
                        }
                        _ => {
                            "declare e.g. `(on ?b - (either robot movable)) - body :world support`"
                        }
                    }),
                );
            }
            continue;
        };
        let (want_param, want_value, text) = match role {
            WorldRole::Pose => (
                agent.clone(),
                Ty::of(Builtin::Pose),
                "`(NAME ?b - (either robot movable)) - pose`",
            ),
            WorldRole::Support => (
                agent.clone(),
                Ty::of(Builtin::Body),
                "`(NAME ?b - (either robot movable)) - body`",
            ),
            WorldRole::Holding => (
                Ty::of(Builtin::Robot),
                Ty::from_builtins(&[Builtin::Movable, Builtin::None]),
                "`(NAME ?r - robot) - (either movable none)`",
            ),
        };
        let ok = v.params.len() == 1
            && types.ty_within(&v.params[0], &want_param)
            && types.ty_within(&v.value, &want_value);
        if !ok {
            diags.push(Diagnostic::error(
                codes::WORLD_BINDING,
                format!(
                    "state variable `{}` cannot be bound to the world's `{role_name}`",
                    v.name
                ),
                Label::new(v.span, format!("expected the signature {text}")),
            ));
            bad.push(v.name.clone());
        }
    }
    bad
}

/// Checks an action: its parameters, `:sample` bindings, requirement, effects and cost (each
/// part goes on after an error, so one run reports them all), then its lints.
fn check_action(ck: &mut Checker, a: &ast::ActionDecl, samplers: &[Sampler]) -> Option<Action> {
    let what = format!("action `{}`", a.name.name);
    let params = ck.params(&a.params, &what)?;
    let scope_params = params.clone();
    let scope = Scope {
        params: &scope_params,
        objects: &[],
        what: &what,
    };
    let mut ok = true;
    let (samples, bound, failed) = check_samples(ck, a, &params, &scope, samplers, &mut ok);
    let out_params = check_params(ck, a, &params, &bound, &failed, &mut ok);
    // Requirement.
    let mut requirement = vec![];
    for c in &a.requirement {
        match ck.condition(c, &scope) {
            Some(c) => requirement.push(c),
            None => ok = false,
        }
    }
    let effects = check_effects(ck, a, &scope, &mut ok);
    let cost = check_cost(ck, a, &scope, &mut ok);
    lints::unconstrained_parameter::check(
        &a.name.name,
        &out_params,
        &requirement,
        &samples,
        ck.diags,
    );
    if !ok {
        return None;
    }
    Some(Action {
        name: a.name.name.to_string(),
        params: out_params,
        samples,
        requirement,
        effects,
        cost,
        span: a.name.span,
    })
}

/// The `:sample` bindings; also which parameters they bind (and where) and which belong to
/// bindings that failed to check (not reported as unsampled as well).
#[allow(clippy::type_complexity)]
fn check_samples(
    ck: &mut Checker,
    a: &ast::ActionDecl,
    params: &[(String, Ty, Span)],
    scope: &Scope,
    samplers: &[Sampler],
    ok: &mut bool,
) -> (Vec<Sample>, HashMap<usize, Span>, HashSet<usize>) {
    let mut samples = vec![];
    let mut bound: HashMap<usize, Span> = HashMap::new();
    let mut failed: HashSet<usize> = HashSet::new();
    for b in &a.samples {
        let outputs_of_b = b
            .outputs
            .iter()
            .filter_map(|o| params.iter().position(|(n, _, _)| **n == *o.name));
        let Some(si) = samplers.iter().position(|s| *s.name == *b.call.name.name) else {
            if !ck.rejected.contains(&*b.call.name.name) {
                ck.diags.push(unknown(
                    b.call.name.span,
                    "sampler",
                    &b.call.name.name,
                    samplers.iter().map(|s| s.name.as_str()).collect(),
                ));
            }
            failed.extend(outputs_of_b);
            *ok = false;
            continue;
        };
        let s = &samplers[si];
        let Some(args) = ck.args(&b.call, &s.inputs, "sampler", s.span, scope) else {
            failed.extend(outputs_of_b);
            *ok = false;
            continue;
        };
        if b.outputs.len() != s.outputs.len() {
            ck.diags.push(
                Diagnostic::error(
                    codes::WRONG_ARITY,
                    format!(
                        "sampler `{}` has {}, but {} {} them",
                        s.name,
                        plural(s.outputs.len(), "output"),
                        plural(b.outputs.len(), "parameter"),
                        if b.outputs.len() == 1 {
                            "receives"
                        } else {
                            "receive"
                        }
                    ),
                    Label::new(b.span, "in this binding"),
                )
                .with_secondary(Label::new(s.span, format!("`{}` is declared here", s.name))),
            );
            failed.extend(outputs_of_b);
            *ok = false;
            continue;
        }
        let mut outputs = vec![];
        for (o, (_, oty)) in b.outputs.iter().zip(&s.outputs) {
            let Some(pi) = params.iter().position(|(n, _, _)| **n == *o.name) else {
                ck.diags.push(unknown_parameter(
                    o,
                    params.iter().map(|(n, _, _)| n.as_str()),
                ));
                *ok = false;
                continue;
            };
            if let Some(first) = bound.get(&pi) {
                ck.diags.push(
                    Diagnostic::error(
                        codes::DUPLICATE,
                        format!("parameter `?{}` is sampled twice", o.name),
                        Label::new(o.span, "sampled again here"),
                    )
                    .with_secondary(Label::new(*first, "first sampled here")),
                );
                *ok = false;
                continue;
            }
            if !ck.types.ty_within(oty, &params[pi].1) {
                ck.diags.push(Diagnostic::error(
                    codes::TYPE_MISMATCH,
                    format!(
                        "sampler `{}` yields {}, but `?{}` is {}",
                        s.name,
                        ck.types.display(oty),
                        o.name,
                        ck.types.display(&params[pi].1)
                    ),
                    Label::new(
                        o.span,
                        format!("`?{}` is {}", o.name, ck.types.display(&params[pi].1)),
                    ),
                ));
                *ok = false;
                failed.insert(pi);
                continue;
            }
            bound.insert(pi, o.span);
            outputs.push(pi);
        }
        samples.push(Sample {
            sampler: si,
            args,
            outputs,
            span: b.span,
        });
    }
    (samples, bound, failed)
}

/// The parameters: continuous ones must be sampled, discrete ones must not.
fn check_params(
    ck: &mut Checker,
    a: &ast::ActionDecl,
    params: &[(String, Ty, Span)],
    bound: &HashMap<usize, Span>,
    failed: &HashSet<usize>,
    ok: &mut bool,
) -> Vec<ActionParam> {
    let mut out_params = vec![];
    for (i, (n, t, s)) in params.iter().enumerate() {
        let continuous = ck.types.is_continuous(t);
        if continuous && !bound.contains_key(&i) && !failed.contains(&i) {
            ck.diags.push(
                Diagnostic::error(
                    codes::UNSAMPLED_PARAMETER,
                    format!(
                        "continuous parameter `?{n}` of action `{}` has no sampler",
                        a.name.name
                    ),
                    Label::new(*s, "never sampled"),
                )
                .with_help(format!(
                    "bind it in `:sample`, e.g. `:sample ((?{n} (SAMPLER args...)))`"
                )),
            );
            *ok = false;
        }
        if !continuous && bound.contains_key(&i) {
            ck.diags.push(Diagnostic::error(
                codes::TYPE_MISMATCH,
                format!("discrete parameter `?{n}` cannot be sampled"),
                Label::new(*s, format!("`?{n}` is {}", ck.types.display(t))),
            ));
            *ok = false;
        }
        out_params.push(ActionParam {
            name: n.clone(),
            ty: t.clone(),
            continuous,
            span: *s,
        });
    }
    out_params
}

/// The effects: each assigns a state variable a value of its type, at most once.
fn check_effects(
    ck: &mut Checker,
    a: &ast::ActionDecl,
    scope: &Scope,
    ok: &mut bool,
) -> Vec<Effect> {
    let mut effects: Vec<Effect> = vec![];
    for e in &a.effects {
        let Some(vi) = ck.variable(&e.target.name.name) else {
            if ck.rejected.contains(&*e.target.name.name) {
                *ok = false;
                continue;
            }
            let mut d = unknown(
                e.target.name.span,
                "state variable",
                &e.target.name.name,
                ck.variables.iter().map(|v| v.name.as_str()).collect(),
            );
            if signature::function(&e.target.name.name).is_some()
                || ck.contracts.iter().any(|c| *c.name == *e.target.name.name)
            {
                d = Diagnostic::error(
                    codes::BAD_EFFECT,
                    format!(
                        "`{}` is not a state variable and cannot be assigned",
                        e.target.name.name
                    ),
                    Label::new(e.target.name.span, "not assignable"),
                );
            }
            ck.diags.push(d);
            *ok = false;
            continue;
        };
        let variables = ck.variables;
        let var = &variables[vi];
        let vspan = var.span;
        let vty = var.value.clone();
        let Some(args) = ck.args(&e.target, &var.signature, "state variable", vspan, scope) else {
            *ok = false;
            continue;
        };
        let Some((value, ty)) = ck.term(&e.value, scope) else {
            *ok = false;
            continue;
        };
        if !ck.types.ty_within(&ty, &vty) {
            ck.diags.push(
                Diagnostic::error(
                    codes::TYPE_MISMATCH,
                    format!(
                        "`{}` holds {}, but this value is {}",
                        e.target.name.name,
                        ck.types.display(&vty),
                        ck.types.display(&ty)
                    ),
                    Label::new(e.value.span(), format!("this is {}", ck.types.display(&ty))),
                )
                .with_secondary(Label::new(
                    vspan,
                    format!("`{}` is declared here", e.target.name.name),
                )),
            );
            *ok = false;
            continue;
        }
        if let Some(prev) = effects.iter().find(|x| x.var == vi && x.args == args) {
            ck.diags.push(
                Diagnostic::error(
                    codes::BAD_EFFECT,
                    format!("`{}` is assigned twice by one action", e.target.name.name),
                    Label::new(e.span, "assigned again here"),
                )
                .with_secondary(Label::new(prev.span, "first assigned here")),
            );
            *ok = false;
            continue;
        }
        effects.push(Effect {
            var: vi,
            args,
            value,
            span: e.span,
        });
    }
    effects
}

/// The `:cost`, a real number.
fn check_cost(ck: &mut Checker, a: &ast::ActionDecl, scope: &Scope, ok: &mut bool) -> Option<Term> {
    match &a.cost {
        Some(c) => match ck.term(c, scope) {
            Some((t, ty)) if ck.types.ty_within(&ty, &Ty::of(Builtin::Real)) => Some(t),
            Some((_, ty)) => {
                ck.diags.push(Diagnostic::error(
                    codes::TYPE_MISMATCH,
                    format!(
                        "an action cost is a real number, but this is {}",
                        ck.types.display(&ty)
                    ),
                    Label::new(c.span(), "not a number"),
                ));
                *ok = false;
                None
            }
            None => {
                *ok = false;
                None
            }
        },
        None => None,
    }
}
