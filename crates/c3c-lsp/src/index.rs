//! The names of one `.c3` file: where each is declared and where it is used, read from the
//! s-expression tree by position (so that it works on files the checker rejects).
//!
//! A name lives in one of the namespaces of [`Ns`]: a symbol after `-` or inside `(either ...)`
//! is a type, the head of a list is a call (a state variable, a contract, a sampler or a
//! built-in), the symbol after `:provider` is a provider, a world entry's second element (and
//! the value of `:on`) is a body, `?x` is a parameter of the declaration it is in; any other
//! symbol in an expression is an object (a world body, or `none`).

use c3c_syntax::sexp::{Sexp, SexpKind};
use c3c_syntax::Span;

/// What a name stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Ns {
    Type,
    /// State variables, contracts and samplers (one namespace: all are called `(name args)`).
    Call,
    Action,
    /// World bodies and regions of a problem (`none` and undeclared names resolve to nothing).
    Object,
    /// A `?parameter`, scoped by the span of the declaration it belongs to.
    Param,
    Provider,
}

/// What a declaration declares.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DefKind {
    Type,
    Variable,
    Contract,
    Sampler,
    Action,
    Body,
    Param,
}

impl DefKind {
    pub fn ns(self) -> Ns {
        match self {
            DefKind::Type => Ns::Type,
            DefKind::Variable | DefKind::Contract | DefKind::Sampler => Ns::Call,
            DefKind::Action => Ns::Action,
            DefKind::Body => Ns::Object,
            DefKind::Param => Ns::Param,
        }
    }
    pub fn word(self) -> &'static str {
        match self {
            DefKind::Type => "type",
            DefKind::Variable => "state variable",
            DefKind::Contract => "contract",
            DefKind::Sampler => "sampler",
            DefKind::Action => "action",
            DefKind::Body => "world entry",
            DefKind::Param => "parameter",
        }
    }
}

/// One occurrence of a name (`def` for its declaration).
#[derive(Clone, Debug, PartialEq)]
pub struct Occurrence {
    /// As written, with the `?` of a parameter.
    pub name: String,
    pub ns: Ns,
    pub span: Span,
    /// For parameters: the span of the declaration they belong to.
    pub scope: Option<Span>,
    pub def: Option<DefKind>,
}

/// A declaration: its occurrence, the whole form it declares, and the text a hover shows.
#[derive(Clone, Debug, PartialEq)]
pub struct Def {
    pub name: String,
    pub kind: DefKind,
    pub span: Span,
    /// The form that declares it (the whole `(:action ...)`, a parameter's `?x - T`).
    pub full: Span,
    pub scope: Option<Span>,
    /// For `(:contract` and `(:sampler`: the provider's name; for bodies: the entry kind.
    pub extra: Option<String>,
}

/// The names of one file.
#[derive(Clone, Debug, Default)]
pub struct FileIndex {
    pub occurrences: Vec<Occurrence>,
    pub defs: Vec<Def>,
    /// `Some("domain")` or `Some("problem")`, and the name after it.
    pub header: Option<(String, String)>,
    /// A problem's `(:domain NAME)`.
    pub domain: Option<String>,
}

impl FileIndex {
    /// The occurrence at a byte offset (the innermost, if nested).
    pub fn at(&self, offset: usize) -> Option<&Occurrence> {
        self.occurrences
            .iter()
            .filter(|o| o.span.start <= offset && offset <= o.span.end)
            .min_by_key(|o| o.span.end - o.span.start)
    }
}

/// The names of `forms` (a whole file).
pub fn index(forms: &[Sexp]) -> FileIndex {
    let mut ix = FileIndex::default();
    for f in forms {
        let Some(items) = f.as_list() else { continue };
        if items.first().and_then(Sexp::as_symbol) != Some("define") {
            continue;
        }
        if let Some(h) = items.get(1).and_then(Sexp::as_list) {
            if let (Some(k), Some(n)) = (
                h.first().and_then(Sexp::as_symbol),
                h.get(1).and_then(Sexp::as_symbol),
            ) {
                ix.header = Some((k.to_string(), n.to_string()));
            }
        }
        for section in items.iter().skip(2) {
            ix.section(section);
        }
    }
    ix
}

fn atom_text(s: &Sexp) -> Option<String> {
    match &s.kind {
        SexpKind::Symbol(n) => Some(n.to_string()),
        SexpKind::Variable(n) => Some(format!("?{n}")),
        _ => None,
    }
}

impl FileIndex {
    fn occ(&mut self, s: &Sexp, ns: Ns, scope: Option<Span>, def: Option<DefKind>) {
        if let Some(name) = atom_text(s) {
            self.occurrences.push(Occurrence {
                name,
                ns,
                span: s.span,
                scope,
                def,
            });
        }
    }

    fn def(
        &mut self,
        s: &Sexp,
        kind: DefKind,
        full: Span,
        scope: Option<Span>,
        extra: Option<String>,
    ) {
        let Some(name) = atom_text(s) else { return };
        self.occ(s, kind.ns(), scope, Some(kind));
        self.defs.push(Def {
            name,
            kind,
            span: s.span,
            full,
            scope,
            extra,
        });
    }

    fn section(&mut self, section: &Sexp) {
        let Some(items) = section.as_list() else {
            return;
        };
        let Some(key) = items.first().and_then(Sexp::as_keyword) else {
            return;
        };
        let rest = &items[1..];
        match key {
            "types" => {
                let mut after_dash = false;
                for s in rest {
                    match &s.kind {
                        SexpKind::Symbol(n) if &**n == "-" => after_dash = true,
                        _ if after_dash => {
                            self.ty(s);
                            after_dash = false;
                        }
                        SexpKind::Symbol(_) => self.def(s, DefKind::Type, s.span, None, None),
                        _ => {}
                    }
                }
            }
            "variables" => {
                let mut i = 0;
                while i < rest.len() {
                    let s = &rest[i];
                    if let Some(decl) = s.as_list() {
                        // The declaration runs to the end of its `- TYPE [:world b]`.
                        let mut end = s.span;
                        let mut j = i + 1;
                        while j < rest.len()
                            && (rest[j].as_list().is_none() || rest[j - 1].as_symbol() == Some("-"))
                        {
                            end = end.join(rest[j].span);
                            j += 1;
                        }
                        if let Some(head) = decl.first() {
                            self.def(head, DefKind::Variable, end, None, None);
                        }
                        self.params(&decl[1..], s.span);
                        let mut k = i + 1;
                        while k < j {
                            if rest[k].as_symbol() == Some("-") {
                                if let Some(t) = rest.get(k + 1) {
                                    self.ty(t);
                                }
                                k += 2;
                            } else {
                                k += 1;
                            }
                        }
                        i = j;
                    } else {
                        i += 1;
                    }
                }
            }
            "contract" | "sampler" | "action" => {
                let kind = match key {
                    "contract" => DefKind::Contract,
                    "sampler" => DefKind::Sampler,
                    _ => DefKind::Action,
                };
                let scope = section.span;
                let provider = keyword_value(rest, "provider").and_then(Sexp::as_symbol);
                if let Some(name) = rest.first() {
                    self.def(name, kind, scope, None, provider.map(str::to_string));
                }
                let mut i = 1;
                while i < rest.len() {
                    let k = rest[i].as_keyword();
                    let v = rest.get(i + 1);
                    match (k, v) {
                        (Some("parameters" | "inputs" | "outputs"), Some(v)) => {
                            if let Some(ps) = v.as_list() {
                                self.params(ps, scope);
                            }
                            i += 2;
                        }
                        (Some("provider"), Some(v)) => {
                            self.occ(v, Ns::Provider, None, None);
                            i += 2;
                        }
                        (Some(_), Some(v)) => {
                            self.expr(v, Some(scope), false);
                            i += 2;
                        }
                        _ => i += 1,
                    }
                }
            }
            "domain" => {
                self.domain = rest.first().and_then(Sexp::as_symbol).map(str::to_string);
            }
            "world" => {
                for entry in rest {
                    let Some(e) = entry.as_list() else { continue };
                    let kind = e.first().and_then(Sexp::as_symbol).map(str::to_string);
                    if let Some(name) = e.get(1) {
                        self.def(name, DefKind::Body, entry.span, None, kind);
                    }
                    let mut i = 2;
                    while i < e.len() {
                        if e[i].as_keyword() == Some("on") {
                            if let Some(v) = e.get(i + 1) {
                                self.occ(v, Ns::Object, None, None);
                            }
                        }
                        i += 1;
                    }
                }
            }
            _ => {
                for s in rest {
                    self.expr(s, None, false);
                }
            }
        }
    }

    /// `?a ?b - T ?c - (either U none)`: parameter declarations and their types.
    fn params(&mut self, items: &[Sexp], scope: Span) {
        let mut i = 0;
        while i < items.len() {
            let s = &items[i];
            if s.as_symbol() == Some("-") {
                if let Some(t) = items.get(i + 1) {
                    self.ty(t);
                }
                i += 2;
                continue;
            }
            if let SexpKind::Variable(_) = s.kind {
                // `?x - T`: the declaration spans the type too.
                let full = match (items.get(i + 1), items.get(i + 2)) {
                    (Some(d), Some(t)) if d.as_symbol() == Some("-") => s.span.join(t.span),
                    _ => s.span,
                };
                self.def(s, DefKind::Param, full, Some(scope), None);
            }
            i += 1;
        }
    }

    fn ty(&mut self, s: &Sexp) {
        match &s.kind {
            SexpKind::Symbol(_) => self.occ(s, Ns::Type, None, None),
            SexpKind::List(items) => {
                for t in items.iter().skip(usize::from(
                    items.first().and_then(Sexp::as_symbol) == Some("either"),
                )) {
                    self.ty(t);
                }
            }
            _ => {}
        }
    }

    /// An expression (condition, effect, term, sampler binding).
    fn expr(&mut self, s: &Sexp, scope: Option<Span>, head: bool) {
        match &s.kind {
            SexpKind::Symbol(_) => {
                self.occ(s, if head { Ns::Call } else { Ns::Object }, None, None)
            }
            SexpKind::Variable(_) => self.occ(s, Ns::Param, scope, None),
            SexpKind::List(items) => {
                for (i, it) in items.iter().enumerate() {
                    self.expr(it, scope, i == 0);
                }
            }
            _ => {}
        }
    }
}

/// The value after `:key` in a keyword list.
pub fn keyword_value<'a>(items: &'a [Sexp], key: &str) -> Option<&'a Sexp> {
    let at = items.iter().position(|s| s.as_keyword() == Some(key))?;
    items.get(at + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn declarations_and_uses_by_position() {
        let text = "(define (domain d)\n (:variables (pose ?b - robot) - pose :world pose)\n (:contract fits :parameters (?r - robot ?p - pose) :provider within)\n (:action move :parameters (?r - robot ?p - pose) :requirement (and (fits ?r ?p) (= (pose ?r) ?p)) :effect (assign (pose ?r) ?p)))";
        let forms = c3c_syntax::sexp::parse(0, text).unwrap_or_default();
        let ix = index(&forms);
        assert_eq!(ix.header, Some(("domain".into(), "d".into())));
        let kinds: Vec<_> = ix.defs.iter().map(|d| (d.name.as_str(), d.kind)).collect();
        assert!(kinds.contains(&("pose", DefKind::Variable)));
        assert!(kinds.contains(&("fits", DefKind::Contract)));
        assert!(kinds.contains(&("move", DefKind::Action)));
        // `pose` as a type is not a use of the variable `pose`.
        let calls = ix
            .occurrences
            .iter()
            .filter(|o| o.name == "pose" && o.ns == Ns::Call)
            .count();
        assert_eq!(calls, 3);
        let types = ix
            .occurrences
            .iter()
            .filter(|o| o.name == "pose" && o.ns == Ns::Type)
            .count();
        assert_eq!(types, 3);
    }
}
