//! The reader: gives the s-expression tree the shape of a domain or a problem.
//!
//! It reports every malformed form it finds (and skips it) rather than stopping at the first.

use super::ast::*;
use super::sexp::{self, Sexp, SexpKind};
use super::{FileId, Span};
use crate::diagnostics::{codes, did_you_mean, Diagnostic, Diagnostics, Label};

/// Reads one source text into a domain or a problem.
///
/// The text is read one section at a time ([`sexp::Sections`]): each section's tree is dropped
/// once its AST is built, so that a large file is never held as one tree. The diagnostics are
/// those of reading the whole tree: a syntax error, or a classical PDDL file, is the only one;
/// else the forms after the definition come first, then the definition's, in order.
pub fn read_file(file: FileId, text: &str) -> Result<File, Diagnostics> {
    let mut diags = Diagnostics::default();
    let mut stream = match sexp::Sections::new(file, text) {
        Ok(s) => s,
        Err(d) => {
            diags.push(*d);
            return Err(diags);
        }
    };
    let head = stream.head();
    // What `pddl::detect` looks at, kept while the sections go by.
    let mut pddl = super::pddl::Sketch::default();
    let mut read = Diagnostics::default();
    let mut result = None;
    if let Some(head) = &head {
        let mut r = Reader { diags: &mut read };
        let mut sections = std::iter::from_fn(|| {
            let s = stream.next_item()?;
            pddl.keep(&s);
            Some(s)
        });
        result = r.file(head, &mut sections);
        // The items the reader did not look at still count for `pddl::detect`.
        sections.for_each(drop);
    }
    let (first, extras) = match stream.finish() {
        Ok(spans) => spans,
        Err(d) => {
            diags.push(*d);
            return Err(diags);
        }
    };
    // A classical PDDL file: one diagnostic that says so, not one per PDDL section.
    if let Some(d) = head.as_ref().and_then(|h| pddl.detect(h)) {
        diags.push(d);
        return Err(diags);
    }
    let Some(first) = first else {
        diags.push(empty_file(file, text));
        return Err(diags);
    };
    for extra in extras {
        diags.push(malformed(
            extra,
            "a .c3 file holds exactly one `(define ...)`",
            "unexpected form after the definition",
        ));
    }
    diags.extend(read);
    let result = result.map(|f| match f {
        File::Domain(d) => File::Domain(Domain { span: first, ..d }),
        File::Problem(p) => File::Problem(Problem { span: first, ..p }),
    });
    match result {
        Some(f) if !diags.has_errors() => Ok(f),
        _ => Err(diags),
    }
}

/// The error for a file without forms: it points at the first line that is not blank (a
/// comment), or at the start.
fn empty_file(file: FileId, text: &str) -> Diagnostic {
    let (span, label) = match text
        .lines()
        .scan(0, |at, l| {
            let start = *at;
            *at += l.len() + 1;
            Some((start, l))
        })
        .find(|(_, l)| !l.trim().is_empty())
    {
        Some((start, l)) => (
            Span::new(
                file,
                start + (l.len() - l.trim_start().len()),
                start + l.trim_end().len(),
            ),
            "only comments and blank lines",
        ),
        None => (Span::new(file, 0, 0), "the file is empty"),
    };
    Diagnostic::error(
        codes::EMPTY_FILE,
        "empty file: expected `(define (domain NAME) ...)` or `(define (problem NAME) ...)`",
        Label::new(span, label),
    )
    .with_help("a .c3 file holds one domain or one problem")
}

struct Reader<'a> {
    diags: &'a mut Diagnostics,
}

fn malformed(span: Span, message: impl Into<String>, label: impl Into<String>) -> Diagnostic {
    Diagnostic::error(codes::MALFORMED, message, Label::new(span, label))
}

impl Reader<'_> {
    fn err(&mut self, d: Diagnostic) {
        self.diags.push(d);
    }

    /// The definition, from the head of the first form (`define` and the header) and the
    /// items after it. Its span is the head's (set by [`read_file`] once the form is read).
    fn file(&mut self, first: &Sexp, sections: impl Iterator<Item = Sexp>) -> Option<File> {
        let first_span = first.span;
        let items = match &first.kind {
            SexpKind::List(items) => items,
            _ => {
                self.err(malformed(
                    first_span,
                    format!("expected `(define ...)`, found {}", first.describe()),
                    "expected `(define ...)`",
                ));
                return None;
            }
        };
        if items.first().and_then(Sexp::as_symbol) != Some("define") {
            self.err(malformed(
                items.first().map(|s| s.span).unwrap_or(first_span),
                "a .c3 file must start with `(define (domain NAME) ...)` or `(define (problem NAME) ...)`",
                "expected `define`",
            ));
            return None;
        }
        let header = items.get(1).and_then(Sexp::as_list);
        let (kind, name) = match header {
            Some([k, n]) => match (k.as_symbol(), &n.kind) {
                (Some(k), SexpKind::Symbol(n)) => (
                    k.to_string(),
                    Ident {
                        name: n.clone(),
                        span: items[1].as_list().map(|l| l[1].span).unwrap_or(first_span),
                    },
                ),
                _ => {
                    self.err(malformed(
                        items[1].span,
                        "expected `(domain NAME)` or `(problem NAME)`",
                        "malformed header",
                    ));
                    return None;
                }
            },
            _ => {
                self.err(malformed(
                    items.get(1).map(|s| s.span).unwrap_or(first_span),
                    "expected `(domain NAME)` or `(problem NAME)` after `define`",
                    "malformed header",
                ));
                return None;
            }
        };
        let kind_span = header.map(|h| h[0].span).unwrap_or(first_span);
        match kind.as_str() {
            "domain" => self.domain(name, sections, first_span).map(File::Domain),
            "problem" => self.problem(name, sections, first_span).map(File::Problem),
            other => {
                let span = kind_span;
                let mut d = malformed(
                    span,
                    format!("unknown definition kind `{other}`"),
                    "expected `domain` or `problem`",
                );
                if let Some(s) = did_you_mean(other, ["domain", "problem"]) {
                    d = d.with_help(format!("did you mean `{s}`?"));
                }
                self.err(d);
                None
            }
        }
    }

    // ----------------------------------------------------------------------------- domains

    fn domain(
        &mut self,
        name: Ident,
        sections: impl Iterator<Item = Sexp>,
        span: Span,
    ) -> Option<Domain> {
        let mut d = Domain {
            name,
            requirements: vec![],
            types: vec![],
            variables: vec![],
            contracts: vec![],
            samplers: vec![],
            actions: vec![],
            span,
        };
        for sec in sections {
            let Some((kw, rest)) = self.section(&sec) else {
                continue;
            };
            match kw.as_str() {
                "requirements" => {
                    for r in rest {
                        match &r.kind {
                            SexpKind::Keyword(k) => d.requirements.push(Ident {
                                name: k.clone(),
                                span: r.span,
                            }),
                            _ => self.err(malformed(
                                r.span,
                                "requirements are `:keywords`",
                                "expected a `:keyword`",
                            )),
                        }
                    }
                }
                "types" => self.types(rest, sec.span, &mut d.types),
                "variables" => self.variables(rest, &mut d.variables),
                "contract" => {
                    if let Some(c) = self.contract(rest, sec.span) {
                        d.contracts.push(c)
                    }
                }
                "sampler" => {
                    if let Some(s) = self.sampler(rest, sec.span) {
                        d.samplers.push(s)
                    }
                }
                "action" => {
                    if let Some(a) = self.action(rest, sec.span) {
                        d.actions.push(a)
                    }
                }
                _ => self.unknown_keyword(
                    kw_span(&sec),
                    &kw,
                    &[
                        "requirements",
                        "types",
                        "variables",
                        "contract",
                        "sampler",
                        "action",
                    ],
                    "domain section",
                ),
            }
        }
        Some(Domain {
            requirements: exact(d.requirements),
            types: exact(d.types),
            variables: exact(d.variables),
            contracts: exact(d.contracts),
            samplers: exact(d.samplers),
            actions: exact(d.actions),
            ..d
        })
    }

    /// `(:keyword rest...)` → (keyword, rest)
    fn section<'s>(&mut self, sec: &'s Sexp) -> Option<(String, &'s [Sexp])> {
        match sec.as_list() {
            Some([head, rest @ ..]) if head.as_keyword().is_some() => {
                Some((head.as_keyword().unwrap_or_default().to_string(), rest))
            }
            _ => {
                self.err(malformed(
                    sec.span,
                    format!(
                        "expected a section `(:keyword ...)`, found {}",
                        sec.describe()
                    ),
                    "expected `(:keyword ...)`",
                ));
                None
            }
        }
    }

    /// `what` says where: "domain section", "keyword in action `move`".
    fn unknown_keyword(&mut self, span: Span, kw: &str, allowed: &[&str], what: &str) {
        let message = match what.strip_prefix("keyword ") {
            Some(place) => format!("unknown keyword `:{kw}` {place}"),
            None => format!("unknown {what} `:{kw}`"),
        };
        let mut d = Diagnostic::error(
            codes::UNKNOWN_KEYWORD,
            message,
            Label::new(span, "not known here"),
        );
        match did_you_mean(kw, allowed.iter().copied()) {
            Some(s) => d = d.with_help(format!("did you mean `:{s}`?")),
            None => {
                let list: Vec<String> = allowed.iter().map(|a| format!("`:{a}`")).collect();
                d = d.with_help(format!("expected one of {}", list.join(", ")));
            }
        }
        self.err(d);
    }

    fn ident(&mut self, s: &Sexp, what: &str) -> Option<Ident> {
        match &s.kind {
            SexpKind::Symbol(n) => Some(Ident {
                name: n.clone(),
                span: s.span,
            }),
            _ => {
                self.err(malformed(
                    s.span,
                    format!("expected {what}, found {}", s.describe()),
                    format!("expected {what}"),
                ));
                None
            }
        }
    }

    fn type_expr(&mut self, s: &Sexp) -> Option<TypeExpr> {
        match &s.kind {
            SexpKind::Symbol(n) => Some(TypeExpr {
                names: vec![Ident {
                    name: n.clone(),
                    span: s.span,
                }],
                span: s.span,
            }),
            SexpKind::List(items) if items.first().and_then(Sexp::as_symbol) == Some("either") => {
                let mut names = Vec::with_capacity(items.len() - 1);
                for it in &items[1..] {
                    names.push(self.ident(it, "a type name")?);
                }
                if names.is_empty() {
                    self.err(malformed(
                        s.span,
                        "`(either)` needs at least one type",
                        "empty union",
                    ));
                    return None;
                }
                Some(TypeExpr {
                    names,
                    span: s.span,
                })
            }
            _ => {
                self.err(malformed(
                    s.span,
                    format!("expected a type, found {}", s.describe()),
                    "expected a type name or `(either T ...)`",
                ));
                None
            }
        }
    }

    /// `?a ?b - T ?c - U`
    fn params(&mut self, s: &Sexp) -> Option<Vec<Param>> {
        let Some(items) = s.as_list() else {
            self.err(malformed(
                s.span,
                format!(
                    "expected a parameter list `(?x - type ...)`, found {}",
                    s.describe()
                ),
                "expected `(?x - type ...)`",
            ));
            return None;
        };
        let mut out = vec![];
        let mut pending: Vec<Ident> = vec![];
        let mut i = 0;
        while i < items.len() {
            let it = &items[i];
            match &it.kind {
                SexpKind::Variable(v) => {
                    pending.push(Ident {
                        name: v.clone(),
                        span: it.span,
                    });
                    i += 1;
                }
                SexpKind::Symbol(dash) if &**dash == "-" => {
                    let Some(ty_s) = items.get(i + 1) else {
                        self.err(malformed(
                            it.span,
                            "expected a type after `-`",
                            "missing type",
                        ));
                        return None;
                    };
                    if pending.is_empty() {
                        self.err(malformed(
                            it.span,
                            "`-` must follow one or more `?parameters`",
                            "no parameter before this",
                        ));
                        return None;
                    }
                    let ty = self.type_expr(ty_s)?;
                    for p in pending.drain(..) {
                        let span = p.span.join(ty.span);
                        out.push(Param {
                            name: p,
                            ty: ty.clone(),
                            span,
                        });
                    }
                    i += 2;
                }
                _ => {
                    self.err(malformed(
                        it.span,
                        format!("expected a `?parameter`, found {}", it.describe()),
                        "expected `?name`",
                    ));
                    return None;
                }
            }
        }
        if let Some(p) = pending.first() {
            self.err(
                malformed(
                    p.span,
                    format!("parameter `?{}` has no type", p.name),
                    "missing `- type`",
                )
                .with_help("write `?name - type`, e.g. `?b - body`"),
            );
            return None;
        }
        Some(exact(out))
    }

    fn types(&mut self, rest: &[Sexp], span: Span, out: &mut Vec<TypeDecl>) {
        let mut pending: Vec<Ident> = vec![];
        let mut i = 0;
        while i < rest.len() {
            if rest[i].as_symbol() == Some("-") {
                let Some(parent) = rest.get(i + 1).and_then(|s| self.type_expr(s)) else {
                    self.err(malformed(
                        rest[i].span,
                        "expected a parent type after `-`",
                        "missing type",
                    ));
                    return;
                };
                for n in pending.drain(..) {
                    out.push(TypeDecl {
                        name: n,
                        parent: parent.clone(),
                    });
                }
                i += 2;
            } else {
                if let Some(id) = self.ident(&rest[i], "a type name") {
                    pending.push(id);
                }
                i += 1;
            }
        }
        if let Some(p) = pending.first() {
            self.err(
                malformed(
                    p.span.join(span),
                    format!("type `{}` has no parent type", p.name),
                    "missing `- parent`",
                )
                .with_help("declare types as `name - parent`, e.g. `crate - movable`"),
            );
        }
    }

    fn variables(&mut self, rest: &[Sexp], out: &mut Vec<VariableDecl>) {
        let mut i = 0;
        while i < rest.len() {
            let head = &rest[i];
            if let Some(k) = head.as_keyword() {
                // A misspelt `:world` after a declaration: skip it and its value.
                self.unknown_keyword(head.span, k, &["world"], "keyword in `(:variables ...)`");
                i += 2;
                continue;
            }
            let Some(items) = head.as_list() else {
                self.err(malformed(
                    head.span,
                    format!(
                        "expected a variable `(name ?x - type ...)`, found {}",
                        head.describe()
                    ),
                    "expected `(name ?params) - type`",
                ));
                i += 1;
                continue;
            };
            let Some(name) = items.first().and_then(|n| self.ident(n, "a variable name")) else {
                if items.is_empty() {
                    self.err(malformed(
                        head.span,
                        "a variable declaration needs a name",
                        "empty",
                    ));
                }
                i += 1;
                continue;
            };
            let params = {
                let fake = Sexp {
                    kind: SexpKind::List(items[1..].to_vec()),
                    span: head.span,
                };
                self.params(&fake).unwrap_or_default()
            };
            i += 1;
            if rest.get(i).and_then(Sexp::as_symbol) != Some("-") {
                self.err(
                    malformed(
                        head.span,
                        format!("variable `{}` has no value type", name.name),
                        "expected `- type` after this",
                    )
                    .with_help(
                        "write `(name ?x - type) - value-type`, e.g. `(on ?b - movable) - body`",
                    ),
                );
                continue;
            }
            let Some(value) = rest.get(i + 1).and_then(|s| self.type_expr(s)) else {
                if rest.get(i + 1).is_none() {
                    self.err(malformed(
                        rest[i].span,
                        "expected a value type after `-`",
                        "missing type",
                    ));
                }
                i += 2;
                continue;
            };
            i += 2;
            let mut world = None;
            let mut end = value.span;
            if rest.get(i).and_then(Sexp::as_keyword) == Some("world") {
                world = rest
                    .get(i + 1)
                    .and_then(|s| self.ident(s, "a world binding name"));
                if let Some(w) = &world {
                    end = w.span;
                }
                i += 2;
            }
            out.push(VariableDecl {
                span: head.span.join(end),
                name,
                params,
                value,
                world,
            });
        }
    }

    /// `:key value` pairs after the name of a `:contract`, `:sampler` or `:action`.
    fn keyed<'s>(
        &mut self,
        rest: &'s [Sexp],
        allowed: &[&str],
        what: &str,
    ) -> Vec<(String, Span, &'s Sexp)> {
        let mut out = vec![];
        let mut i = 0;
        while i < rest.len() {
            let Some(k) = rest[i].as_keyword() else {
                self.err(malformed(
                    rest[i].span,
                    format!(
                        "expected a `:keyword` in {what}, found {}",
                        rest[i].describe()
                    ),
                    "expected `:keyword value`",
                ));
                i += 1;
                continue;
            };
            if !allowed.contains(&k) {
                self.unknown_keyword(rest[i].span, k, allowed, &format!("keyword in {what}"));
            }
            match rest.get(i + 1) {
                Some(v) if v.as_keyword().is_none() => {
                    out.push((k.to_string(), rest[i].span, v));
                    i += 2;
                }
                _ => {
                    self.err(malformed(
                        rest[i].span,
                        format!("`:{k}` needs a value"),
                        "missing value",
                    ));
                    i += 1;
                }
            }
        }
        out
    }

    fn require<'s>(
        &mut self,
        keyed: &[(String, Span, &'s Sexp)],
        key: &str,
        at: Span,
        what: &str,
    ) -> Option<&'s Sexp> {
        match keyed.iter().find(|(k, _, _)| k == key) {
            Some((_, _, v)) => Some(v),
            None => {
                self.err(malformed(
                    at,
                    format!("{what} is missing `:{key}`"),
                    format!("this needs `:{key}`"),
                ));
                None
            }
        }
    }

    fn contract(&mut self, rest: &[Sexp], span: Span) -> Option<ContractDecl> {
        let name = self.ident(rest.first()?, "a contract name")?;
        let kv = self.keyed(
            &rest[1..],
            &["parameters", "provider"],
            &format!("contract `{}`", name.name),
        );
        let what = format!("contract `{}`", name.name);
        let params = self
            .require(&kv, "parameters", name.span, &what)
            .and_then(|s| self.params(s));
        let provider = self
            .require(&kv, "provider", name.span, &what)
            .and_then(|s| self.ident(s, "a provider name"));
        Some(ContractDecl {
            name,
            params: params?,
            provider: provider?,
            span,
        })
    }

    fn sampler(&mut self, rest: &[Sexp], span: Span) -> Option<SamplerDecl> {
        let name = self.ident(rest.first()?, "a sampler name")?;
        let kv = self.keyed(
            &rest[1..],
            &["inputs", "outputs", "provider", "certified"],
            &format!("sampler `{}`", name.name),
        );
        let what = format!("sampler `{}`", name.name);
        let inputs = self
            .require(&kv, "inputs", name.span, &what)
            .and_then(|s| self.params(s));
        let outputs = self
            .require(&kv, "outputs", name.span, &what)
            .and_then(|s| self.params(s));
        let provider = self
            .require(&kv, "provider", name.span, &what)
            .and_then(|s| self.ident(s, "a provider name"));
        let certified = match kv.iter().find(|(k, _, _)| k == "certified") {
            Some((_, _, v)) => self
                .conditions(v)
                .into_iter()
                .filter_map(|c| match c {
                    Condition::Call(c) => Some(c),
                    other => {
                        self.err(malformed(
                            other.span(),
                            "a certified fact is a contract call",
                            "expected `(contract args...)`",
                        ));
                        None
                    }
                })
                .collect(),
            None => vec![],
        };
        Some(SamplerDecl {
            certified: exact(certified),
            name,
            inputs: inputs?,
            outputs: outputs?,
            provider: provider?,
            span,
        })
    }

    fn action(&mut self, rest: &[Sexp], span: Span) -> Option<ActionDecl> {
        let name = self.ident(rest.first()?, "an action name")?;
        let kv = self.keyed(
            &rest[1..],
            &[
                "parameters",
                "sample",
                "requirement",
                "precondition",
                "effect",
                "cost",
            ],
            &format!("action `{}`", name.name),
        );
        let what = format!("action `{}`", name.name);
        let params = self
            .require(&kv, "parameters", name.span, &what)
            .and_then(|s| self.params(s));
        let mut samples = vec![];
        if let Some((_, _, s)) = kv.iter().find(|(k, _, _)| k == "sample") {
            samples = self.samples(s);
        }
        let mut requirement = vec![];
        for (k, _, v) in &kv {
            if k == "requirement" || k == "precondition" {
                requirement.extend(self.conditions(v));
            }
        }
        let mut effects = vec![];
        if let Some((_, _, s)) = kv.iter().find(|(k, _, _)| k == "effect") {
            effects = self.effects(s);
        }
        let cost = kv
            .iter()
            .find(|(k, _, _)| k == "cost")
            .and_then(|(_, _, v)| self.expr(v));
        Some(ActionDecl {
            name,
            params: params?,
            samples: exact(samples),
            requirement: exact(requirement),
            effects: exact(effects),
            cost,
            span,
        })
    }

    fn samples(&mut self, s: &Sexp) -> Vec<SampleBinding> {
        let Some(items) = s.as_list() else {
            self.err(malformed(
                s.span,
                "`:sample` takes a list of `(?param (sampler args...))`",
                "expected a list",
            ));
            return vec![];
        };
        // A single binding `(?p (sampler ...))` or a list of them.
        let is_single = matches!(items.first().map(|i| &i.kind), Some(SexpKind::Variable(_)));
        let bindings: Vec<&Sexp> = if is_single {
            vec![s]
        } else {
            items.iter().collect()
        };
        let mut out = vec![];
        for b in bindings {
            let Some([outs, call]) = b.as_list() else {
                self.err(malformed(
                    b.span,
                    "a sample binding is `(?param (sampler args...))`",
                    "malformed binding",
                ));
                continue;
            };
            let outputs: Vec<Ident> = match &outs.kind {
                SexpKind::Variable(v) => vec![Ident {
                    name: v.clone(),
                    span: outs.span,
                }],
                SexpKind::List(vs) => vs
                    .iter()
                    .filter_map(|v| match &v.kind {
                        SexpKind::Variable(n) => Some(Ident {
                            name: n.clone(),
                            span: v.span,
                        }),
                        _ => None,
                    })
                    .collect(),
                _ => vec![],
            };
            let outputs = exact(outputs);
            if outputs.is_empty() {
                self.err(malformed(
                    outs.span,
                    "expected the `?parameter` the sampler assigns",
                    "expected `?name`",
                ));
                continue;
            }
            let Some(call) = self.call(call) else {
                continue;
            };
            out.push(SampleBinding {
                outputs,
                call,
                span: b.span,
            });
        }
        out
    }

    fn call(&mut self, s: &Sexp) -> Option<Call> {
        match s.as_list() {
            Some([head, args @ ..]) if head.as_symbol().is_some() => {
                let name = self.ident(head, "a name")?;
                let mut out = Vec::with_capacity(args.len());
                for a in args {
                    out.push(self.expr(a)?);
                }
                Some(Call {
                    name,
                    args: out,
                    span: s.span,
                })
            }
            _ => {
                self.err(malformed(
                    s.span,
                    format!("expected a call `(name args...)`, found {}", s.describe()),
                    "expected `(name args...)`",
                ));
                None
            }
        }
    }

    fn expr(&mut self, s: &Sexp) -> Option<Expr> {
        match &s.kind {
            SexpKind::Variable(v) => Some(Expr::Param(Ident {
                name: v.clone(),
                span: s.span,
            })),
            SexpKind::Symbol(n) => Some(Expr::Name(Ident {
                name: n.clone(),
                span: s.span,
            })),
            SexpKind::Number(n) => {
                if n.is_finite() {
                    Some(Expr::Number(*n, s.span))
                } else {
                    self.err(malformed(
                        s.span,
                        "number out of range",
                        "not a finite number",
                    ));
                    None
                }
            }
            SexpKind::List(items)
                if matches!(items.first().map(|i| &i.kind), Some(SexpKind::Number(_))) =>
            {
                self.pose_literal(s).map(|p| Expr::Pose(p, s.span))
            }
            SexpKind::List(_) => self.call(s).map(|c| Expr::Call(Box::new(c))),
            SexpKind::Keyword(k) => {
                self.err(malformed(
                    s.span,
                    format!("unexpected keyword `:{k}` where a value was expected"),
                    "expected a value",
                ));
                None
            }
        }
    }

    fn numbers(&mut self, s: &Sexp, n: usize, what: &str) -> Option<Vec<f64>> {
        let Some(items) = s.as_list() else {
            self.err(malformed(
                s.span,
                format!(
                    "expected {what}: a list of {n} numbers, found {}",
                    s.describe()
                ),
                format!("expected {n} numbers"),
            ));
            return None;
        };
        // The first item that is not a finite number, if any, is the one to point at.
        if let Some(bad) = items
            .iter()
            .find(|i| !matches!(i.kind, SexpKind::Number(x) if x.is_finite()))
        {
            let found = match bad.kind {
                SexpKind::Number(_) => "a number out of range".to_string(),
                _ => bad.describe(),
            };
            self.err(malformed(
                bad.span,
                format!("expected {what}: a list of {n} numbers, found {found} in it"),
                "not a number",
            ));
            return None;
        }
        if items.len() != n {
            self.err(malformed(
                s.span,
                format!(
                    "expected {what}: a list of {n} numbers, found {}",
                    crate::diagnostics::plural(items.len(), "number")
                ),
                format!("expected {n} numbers"),
            ));
            return None;
        }
        Some(
            items
                .iter()
                .filter_map(|i| match i.kind {
                    SexpKind::Number(x) => Some(x),
                    _ => None,
                })
                .collect(),
        )
    }

    fn pose_literal(&mut self, s: &Sexp) -> Option<[f64; 3]> {
        let items = s.as_list().unwrap_or_default();
        if items.len() == 2 {
            let v = self.numbers(s, 2, "a position (x y)")?;
            return Some([v[0], v[1], 0.0]);
        }
        let v = self.numbers(s, 3, "a pose (x y theta)")?;
        Some([v[0], v[1], v[2]])
    }

    fn conditions(&mut self, s: &Sexp) -> Vec<Condition> {
        let Some(items) = s.as_list() else {
            self.err(malformed(
                s.span,
                format!("expected a condition, found {}", s.describe()),
                "expected `(...)`",
            ));
            return vec![];
        };
        if items.first().and_then(Sexp::as_symbol) == Some("and") {
            return items[1..].iter().flat_map(|c| self.conditions(c)).collect();
        }
        if items.is_empty() {
            return vec![];
        }
        self.condition(s).into_iter().collect()
    }

    fn condition(&mut self, s: &Sexp) -> Option<Condition> {
        let items = s.as_list()?;
        let head = items.first().and_then(Sexp::as_symbol);
        match head {
            Some("=") | Some("distinct") => {
                if items.len() != 3 {
                    self.err(malformed(
                        s.span,
                        format!("`{}` takes exactly two values", head.unwrap_or("=")),
                        "expected `(= a b)`",
                    ));
                    return None;
                }
                let a = self.expr(&items[1])?;
                let b = self.expr(&items[2])?;
                Some(if head == Some("=") {
                    Condition::Eq(a, b, s.span)
                } else {
                    Condition::Neq(a, b, s.span)
                })
            }
            Some("not") => {
                let inner = items.get(1).filter(|_| items.len() == 2);
                match inner.and_then(|i| self.condition(i)) {
                    Some(Condition::Eq(a, b, _)) => Some(Condition::Neq(a, b, s.span)),
                    Some(_) => {
                        self.err(malformed(
                            s.span,
                            "`not` applies only to equalities: `(not (= a b))`",
                            "negated contract",
                        ));
                        None
                    }
                    None => {
                        if inner.is_none() {
                            self.err(malformed(
                                s.span,
                                "`not` takes one condition",
                                "expected `(not (= a b))`",
                            ));
                        }
                        None
                    }
                }
            }
            Some("or") | Some("imply") | Some("forall") | Some("exists") | Some("when") => {
                self.err(
                    malformed(s.span, format!("`{}` is not supported in C3 requirements", head.unwrap_or_default()), "unsupported connective")
                        .with_help("requirements are conjunctions of equalities and contract calls; split disjunctions into separate actions"),
                );
                None
            }
            _ => self.call(s).map(Condition::Call),
        }
    }

    fn effects(&mut self, s: &Sexp) -> Vec<Effect> {
        let Some(items) = s.as_list() else {
            self.err(malformed(
                s.span,
                "expected an effect `(assign (var args) value)`",
                "expected `(assign ...)`",
            ));
            return vec![];
        };
        match items.first().and_then(Sexp::as_symbol) {
            Some("and") => items[1..].iter().flat_map(|e| self.effects(e)).collect(),
            Some("assign") => {
                if items.len() != 3 {
                    self.err(malformed(
                        s.span,
                        "`assign` takes a state variable and a value",
                        "expected `(assign (var args) value)`",
                    ));
                    return vec![];
                }
                let Some(target) = self.call(&items[1]) else {
                    return vec![];
                };
                let Some(value) = self.expr(&items[2]) else {
                    return vec![];
                };
                vec![Effect {
                    target,
                    value,
                    span: s.span,
                }]
            }
            None if items.is_empty() => vec![],
            _ => {
                self.err(
                    malformed(
                        s.span,
                        "expected an effect `(assign (var args) value)`",
                        "not an effect",
                    )
                    .with_help("C3 effects assign state variables: `(assign (pose ?r) ?p)`"),
                );
                vec![]
            }
        }
    }

    // ----------------------------------------------------------------------------- problems

    fn problem(
        &mut self,
        name: Ident,
        sections: impl Iterator<Item = Sexp>,
        span: Span,
    ) -> Option<Problem> {
        let mut domain = None;
        let mut world = vec![];
        let mut init = vec![];
        let mut goal = vec![];
        let mut goal_seen = false;
        for sec in sections {
            let Some((kw, rest)) = self.section(&sec) else {
                continue;
            };
            match kw.as_str() {
                "domain" => match rest {
                    [d] => domain = self.ident(d, "a domain name"),
                    _ => self.err(malformed(
                        sec.span,
                        "expected `(:domain NAME)`",
                        "malformed",
                    )),
                },
                // The largest sections: each item's tree is freed once it is read.
                "world" => {
                    world.reserve_exact(rest.len());
                    for e in items_of(sec) {
                        if let Some(entry) = self.world_entry(&e) {
                            world.push(entry);
                        }
                    }
                }
                "init" => {
                    init.reserve_exact(rest.len());
                    for f in items_of(sec) {
                        if let Some(fact) = self.init_fact(&f) {
                            init.push(fact);
                        }
                    }
                }
                "goal" => {
                    goal_seen = true;
                    for g in rest {
                        goal.extend(self.conditions(g));
                    }
                }
                _ => self.unknown_keyword(
                    kw_span(&sec),
                    &kw,
                    &["domain", "world", "init", "goal"],
                    "problem section",
                ),
            }
        }
        if !goal_seen {
            self.err(malformed(
                name.span,
                format!("problem `{}` has no `(:goal ...)`", name.name),
                "declare a goal",
            ));
        }
        let Some(domain) = domain else {
            self.err(malformed(
                name.span,
                format!("problem `{}` does not name its domain", name.name),
                "add `(:domain NAME)`",
            ));
            return None;
        };
        Some(Problem {
            name,
            domain,
            world: exact(world),
            init: exact(init),
            goal: exact(goal),
            span,
        })
    }

    fn world_entry(&mut self, s: &Sexp) -> Option<WorldEntry> {
        let Some(items) = s.as_list() else {
            self.err(malformed(
                s.span,
                format!(
                    "expected a world entry `(kind NAME :key value ...)`, found {}",
                    s.describe()
                ),
                "expected `(kind NAME ...)`",
            ));
            return None;
        };
        let kind = self.ident(items.first()?, "a world entry kind")?;
        let Some(name_s) = items.get(1) else {
            self.err(malformed(
                s.span,
                format!("`{}` needs a name", kind.name),
                "missing name",
            ));
            return None;
        };
        let name = self.ident(name_s, "a name")?;
        let mut attrs = vec![];
        let mut i = 2;
        while i < items.len() {
            let SexpKind::Keyword(shared) = &items[i].kind else {
                self.err(malformed(
                    items[i].span,
                    format!(
                        "expected a `:key` in world entry `{}`, found {}",
                        name.name,
                        items[i].describe()
                    ),
                    "expected `:key value`",
                ));
                i += 1;
                continue;
            };
            let k: &str = shared;
            let key = Ident {
                name: shared.clone(),
                span: items[i].span,
            };
            let Some(v) = items.get(i + 1) else {
                self.err(malformed(
                    items[i].span,
                    format!("`:{k}` needs a value"),
                    "missing value",
                ));
                break;
            };
            let value = match (k, &v.kind) {
                ("polygon", _) => self.polygon(v).map(|p| AttrValue::Shape(Shape::Polygon(p))),
                ("box", _) => self.numbers(v, 2, "a box size (width height)").map(|n| {
                    AttrValue::Shape(Shape::Box {
                        width: n[0],
                        height: n[1],
                    })
                }),
                ("disk", SexpKind::Number(r)) => Some(AttrValue::Shape(Shape::Disk { radius: *r })),
                ("pose", _) => self.pose_literal(v).map(AttrValue::Pose),
                (_, SexpKind::Number(n)) if n.is_finite() => Some(AttrValue::Number(*n)),
                (_, SexpKind::Symbol(n)) => Some(AttrValue::Name(Ident {
                    name: n.clone(),
                    span: v.span,
                })),
                _ if !WORLD_ATTRIBUTES.contains(&k) => {
                    // An unknown attribute with a list value: say so rather than "wrong value".
                    // The attributes of this kind of entry, when it is a built-in kind (a
                    // declared subtype is only known to the checker).
                    let allowed = attributes_of(&kind.name).unwrap_or(WORLD_ATTRIBUTES);
                    let what = format!("keyword for a `{}` entry", kind.name);
                    self.unknown_keyword(items[i].span, k, allowed, &what);
                    None
                }
                _ => {
                    self.err(malformed(
                        v.span,
                        format!("`:{k}` takes a number or a name, found {}", v.describe()),
                        "unexpected value",
                    ));
                    None
                }
            };
            if let Some(value) = value {
                attrs.push(Attr {
                    key,
                    value,
                    span: items[i].span.join(v.span),
                });
            }
            i += 2;
        }
        Some(WorldEntry {
            kind,
            name,
            attrs: exact(attrs),
            span: s.span,
        })
    }

    fn polygon(&mut self, s: &Sexp) -> Option<Vec<([f64; 2], Span)>> {
        let Some(items) = s.as_list() else {
            self.err(malformed(
                s.span,
                "a polygon is a list of points `((x y) ...)`",
                "expected `((x y) ...)`",
            ));
            return None;
        };
        let mut out = Vec::with_capacity(items.len());
        for p in items {
            let v = self.numbers(p, 2, "a point (x y)")?;
            out.push(([v[0], v[1]], p.span));
        }
        Some(out)
    }

    fn init_fact(&mut self, s: &Sexp) -> Option<InitFact> {
        match s.as_list() {
            Some([eq, target, value]) if eq.as_symbol() == Some("=") => {
                let target = self.call(target)?;
                let value = self.expr(value)?;
                Some(InitFact {
                    target,
                    value,
                    span: s.span,
                })
            }
            _ => {
                self.err(
                    malformed(
                        s.span,
                        "an initial fact is `(= (variable args) value)`",
                        "expected `(= (var args) value)`",
                    )
                    .with_help("e.g. `(= (holding minitaur) none)`"),
                );
                None
            }
        }
    }
}

/// The attributes a world entry of a built-in kind takes (`None` for a declared subtype, which
/// only the checker can resolve). The reader's hints and the checker use this one table.
pub fn attributes_of(kind: &str) -> Option<&'static [&'static str]> {
    Some(match kind {
        "surface" => &["z", "pose", "polygon", "box", "disk"],
        "static" | "movable" => &["on", "z", "pose", "polygon", "box", "disk"],
        "region" => &["on", "pose", "polygon", "box", "disk"],
        "robot" => &[
            "on",
            "pose",
            "radius",
            "max-jump-height",
            "max-jump-distance",
            "holding",
        ],
        _ => return None,
    })
}

/// Every attribute some world entry takes (the checker says which entry takes which).
const WORLD_ATTRIBUTES: &[&str] = &[
    "on",
    "z",
    "pose",
    "polygon",
    "box",
    "disk",
    "radius",
    "max-jump-height",
    "max-jump-distance",
    "holding",
];

/// The items of a section `(:keyword items...)`, by value.
fn items_of(sec: Sexp) -> std::iter::Skip<std::vec::IntoIter<Sexp>> {
    match sec.kind {
        SexpKind::List(items) => items.into_iter().skip(1),
        _ => Vec::new().into_iter().skip(1),
    }
}

/// `v` without spare capacity: the AST's lists live as long as the AST.
fn exact<T>(mut v: Vec<T>) -> Vec<T> {
    v.shrink_to_fit();
    v
}

fn kw_span(sec: &Sexp) -> Span {
    sec.as_list()
        .and_then(|l| l.first())
        .map(|s| s.span)
        .unwrap_or(sec.span)
}
