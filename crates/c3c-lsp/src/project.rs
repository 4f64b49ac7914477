//! The files the server knows: the open documents (their text as the editor has it) and the
//! `.c3` files on disk around them; which domain a problem is checked against; and the checks
//! (the pipeline's `driver::load`, as `c3c lint` runs it) turned into LSP diagnostics.

use crate::index::{self, FileIndex};
use crate::text::LineIndex;
use c3c_search::driver;
use c3c_syntax::diagnostics::{Diagnostic, Severity};
use c3c_syntax::sexp::Sexp;
use c3c_syntax::SourceMap;
use lsp_types::Url;
use std::cell::RefCell;
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

/// The project file's name (shared with `c3c lint`); `[project] domain = "PATH"` names the
/// domain of the problems below it.
pub const PROJECT_FILE: &str = "c3c.toml";

/// One file: its text and its names.
#[derive(Clone)]
pub struct Doc {
    pub text: String,
    pub index: FileIndex,
}

impl Doc {
    pub fn new(text: String) -> Doc {
        let forms = c3c_syntax::sexp::parse(0, &text).unwrap_or_default();
        let index = index::index(&forms);
        Doc { text, index }
    }
    pub fn is_domain(&self) -> bool {
        self.index
            .header
            .as_ref()
            .is_some_and(|(k, _)| k == "domain")
    }
    pub fn is_problem(&self) -> bool {
        self.index
            .header
            .as_ref()
            .is_some_and(|(k, _)| k == "problem")
    }
    /// The domain's name (for a domain) or the name of the domain it is for (for a problem).
    pub fn domain_name(&self) -> Option<&str> {
        if self.is_domain() {
            self.index.header.as_ref().map(|(_, n)| n.as_str())
        } else {
            self.index.domain.as_deref()
        }
    }
}

#[derive(Default)]
pub struct Workspace {
    pub open: BTreeMap<Url, Doc>,
    /// The last check of each file, reused while neither it nor its domain changes a token
    /// (an edit of a comment or of the layout: the check would give the same diagnostics,
    /// moved with their tokens).
    checks: RefCell<HashMap<Url, Checked>>,
}

/// The tokens of a text (`(`, `)`, atoms, and the `; c3c:` comments that set lint levels),
/// with their byte spans: what the checks read; comments and layout are not part of it.
#[derive(Clone, PartialEq)]
pub struct Tokens {
    key: String,
    spans: Vec<(usize, usize)>,
}

impl Tokens {
    pub fn of(text: &str) -> Tokens {
        let bytes = text.as_bytes();
        let mut key = String::with_capacity(text.len());
        let mut spans = vec![];
        let mut i = 0;
        while i < bytes.len() {
            let c = bytes[i];
            if c.is_ascii_whitespace() {
                i += 1;
                continue;
            }
            let start = i;
            if c == b';' {
                while i < bytes.len() && bytes[i] != b'\n' {
                    i += 1;
                }
                let comment = text[start + 1..i].trim_start_matches(';').trim_start();
                if !comment.starts_with("c3c:") {
                    continue;
                }
            } else if c == b'(' || c == b')' {
                i += 1;
            } else {
                while i < bytes.len()
                    && !bytes[i].is_ascii_whitespace()
                    && !matches!(bytes[i], b'(' | b')' | b';')
                {
                    i += 1;
                }
            }
            key.push_str(&text[start..i]);
            key.push(' ');
            spans.push((start, i));
        }
        Tokens { key, spans }
    }

    /// A byte offset of the text these tokens were read from, in the text of `to` (the same
    /// tokens): token boundaries map to token boundaries, other offsets keep their distance
    /// to the next token.
    fn map(&self, to: &Tokens, offset: usize, is_end: bool, len: usize) -> usize {
        let k = if is_end {
            self.spans.partition_point(|s| s.1 < offset)
        } else {
            self.spans.partition_point(|s| s.0 < offset)
        };
        match (self.spans.get(k), to.spans.get(k)) {
            (Some(a), Some(b)) if is_end && a.1 == offset => b.1,
            (Some(a), Some(b)) => b.0.saturating_sub(a.0.saturating_sub(offset)),
            _ => len,
        }
    }
}

/// A check of one file: the tokens it was made on (the file's, the domain's) and its
/// diagnostics as the pipeline gave them (file 0 the domain, file 1 the problem).
struct Checked {
    domain: Option<(Url, Tokens)>,
    own: Tokens,
    diagnostics: Vec<Diagnostic>,
    domain_checked: bool,
}

/// The tokens a check is made on: the file's, and its domain's when it is a problem.
struct CheckTokens {
    own: Tokens,
    domain: Option<(Url, Tokens)>,
}

impl CheckTokens {
    fn of(doc: &Doc, domain: Option<&(Url, Doc)>) -> CheckTokens {
        CheckTokens {
            own: Tokens::of(&doc.text),
            domain: domain.map(|(u, d)| (u.clone(), Tokens::of(&d.text))),
        }
    }
}

/// A check to run off the main loop: a file (and its domain) as they were when it was asked for.
pub struct Job {
    pub uri: Url,
    pub doc: Doc,
    pub domain: Option<(Url, Doc)>,
}

/// A job's check, for [`Workspace::finish`].
pub struct Done {
    job: Job,
    diagnostics: Vec<Diagnostic>,
    domain_checked: bool,
}

impl Job {
    /// The check itself (`c3c lint`'s); needs nothing of the workspace.
    pub fn run(self) -> Done {
        let (diagnostics, domain_checked) = run_check(&self.uri, &self.doc, self.domain.as_ref());
        Done {
            job: self,
            diagnostics,
            domain_checked,
        }
    }
}

/// Diagnostics of one file.
pub type Published = Vec<(Url, Vec<lsp_types::Diagnostic>)>;

fn path_of(uri: &Url) -> Option<PathBuf> {
    uri.to_file_path().ok()
}

/// `path` absolute, with `.` and `..` removed lexically (as editors name files).
fn normal(path: &Path) -> Option<PathBuf> {
    let mut out = PathBuf::new();
    for c in std::path::absolute(path).ok()?.components() {
        match c {
            std::path::Component::ParentDir => {
                out.pop();
            }
            std::path::Component::CurDir => {}
            other => out.push(other),
        }
    }
    Some(out)
}

fn url_of(path: &Path) -> Option<Url> {
    Url::from_file_path(normal(path)?).ok()
}

fn c3_files_in(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "c3") && p.is_file())
        .collect();
    v.sort();
    v
}

impl Workspace {
    /// The text of a file: the open document, else the file on disk.
    pub fn doc(&self, uri: &Url) -> Option<Doc> {
        if let Some(d) = self.open.get(uri) {
            return Some(d.clone());
        }
        let text = std::fs::read_to_string(path_of(uri)?).ok()?;
        Some(Doc::new(text))
    }

    /// The domain a problem is checked against: an open domain of that name; the domain named
    /// by the nearest `c3c.toml`; `../domains/NAME.c3`; `NAME.c3` in the same folder; any
    /// `.c3` domain of that name in the same folder.
    pub fn domain_of(&self, problem: &Url, doc: &Doc) -> Option<Url> {
        let name = doc.index.domain.as_deref()?;
        for (u, d) in &self.open {
            if d.is_domain() && d.domain_name() == Some(name) {
                return Some(u.clone());
            }
        }
        let path = path_of(problem)?;
        let dir = path.parent()?;
        for a in dir.ancestors() {
            let cfg = a.join(PROJECT_FILE);
            if let Some(p) = std::fs::read_to_string(&cfg)
                .ok()
                .and_then(|t| project_domain(&t))
            {
                let p = a.join(p);
                if p.is_file() {
                    return url_of(&p);
                }
            }
        }
        let candidates = [
            dir.join("..").join("domains").join(format!("{name}.c3")),
            dir.join(format!("{name}.c3")),
        ];
        if let Some(c) = candidates.into_iter().find(|c| c.is_file()) {
            return url_of(&c);
        }
        for f in c3_files_in(dir) {
            let Some(u) = url_of(&f) else { continue };
            if self
                .doc(&u)
                .is_some_and(|d| d.is_domain() && d.domain_name() == Some(name))
            {
                return Some(u);
            }
        }
        None
    }

    /// The problems of a domain: the open problems naming it, and the problems on disk in
    /// its folder and in `../problems/` that name it.
    pub fn problems_of(&self, domain: &Url, doc: &Doc) -> Vec<Url> {
        let Some(name) = doc.domain_name() else {
            return vec![];
        };
        let mut out: Vec<Url> = vec![];
        let mut consider = |u: Url, d: &Doc| {
            if d.is_problem()
                && d.domain_name() == Some(name)
                && !out.contains(&u)
                && self.domain_of(&u, d).as_ref() == Some(domain)
            {
                out.push(u);
            }
        };
        for (u, d) in &self.open {
            consider(u.clone(), d);
        }
        if let Some(dir) = path_of(domain).and_then(|p| p.parent().map(Path::to_path_buf)) {
            for f in c3_files_in(&dir)
                .into_iter()
                .chain(c3_files_in(&dir.join("..").join("problems")))
            {
                let Some(u) = url_of(&f) else { continue };
                if let Some(d) = self.doc(&u) {
                    consider(u, &d);
                }
            }
        }
        out
    }

    /// Every file of the project `uri` belongs to: its domain first, then the domain's problems.
    pub fn project(&self, uri: &Url) -> Vec<(Url, Doc)> {
        let Some(doc) = self.doc(uri) else {
            return vec![];
        };
        let domain = if doc.is_problem() {
            match self.domain_of(uri, &doc) {
                Some(d) => d,
                None => return vec![(uri.clone(), doc)],
            }
        } else {
            uri.clone()
        };
        let Some(ddoc) = self.doc(&domain) else {
            return vec![(uri.clone(), doc)];
        };
        let mut files = vec![];
        for p in self.problems_of(&domain, &ddoc) {
            if let Some(d) = self.doc(&p) {
                files.push((p, d));
            }
        }
        if doc.is_problem() && !files.iter().any(|(u, _)| u == uri) {
            files.push((uri.clone(), doc));
        }
        files.insert(0, (domain, ddoc));
        files
    }

    /// The diagnostics to publish after `uri` changed: for a domain, the domain's and those of
    /// each problem naming it (open, or on disk next to it or in `../problems/`, checked
    /// against this domain); for a problem, its own (checked against its domain).
    /// The server publishes the same in two parts ([`Workspace::own_diagnostics`] at once,
    /// [`Workspace::dependents`] when no message is waiting); this is both at once.
    pub fn diagnostics(&self, uri: &Url) -> Published {
        let mut out: Published = self.own_diagnostics(uri).into_iter().collect();
        for p in self.dependents(uri) {
            out.extend(match self.problem_check(&p, uri) {
                Some(Ok(checked)) => Some(checked),
                Some(Err(job)) => self.finish(job.run()),
                None => None,
            });
        }
        out
    }

    /// The diagnostics of `uri` itself after it changed: a domain checked alone, a problem
    /// checked against its domain. `None` when `uri` is not open.
    pub fn own_diagnostics(&self, uri: &Url) -> Option<(Url, Vec<lsp_types::Diagnostic>)> {
        let doc = self.open.get(uri)?;
        if doc.is_problem() {
            let domain = self.domain_of(uri, doc);
            return Some((uri.clone(), self.check_problem(uri, doc, domain.as_ref())));
        }
        Some((uri.clone(), self.check(uri, doc, None)))
    }

    /// The problems to check again after the domain `uri` changed (none for a problem).
    pub fn dependents(&self, uri: &Url) -> Vec<Url> {
        match self.open.get(uri) {
            Some(doc) if doc.is_domain() => self.problems_of(uri, doc),
            _ => vec![],
        }
    }

    /// [`check`] of a file, reused from the last check of that file while neither it nor its
    /// domain changed a token (the diagnostics move with their tokens).
    fn check(
        &self,
        uri: &Url,
        doc: &Doc,
        domain: Option<&(Url, Doc)>,
    ) -> Vec<lsp_types::Diagnostic> {
        let tokens = CheckTokens::of(doc, domain);
        let (diagnostics, domain_checked) = self
            .reuse(uri, doc, domain, &tokens)
            .unwrap_or_else(|| run_check(uri, doc, domain));
        self.store(uri, doc, domain, tokens, diagnostics, domain_checked)
    }

    /// The diagnostics of the last check of `uri` (and whether its domain was checked), moved
    /// with their tokens, when neither it nor its domain changed a token since (else `None`,
    /// and the last check is forgotten). `tokens` are those of `doc` and `domain` now.
    fn reuse(
        &self,
        uri: &Url,
        doc: &Doc,
        domain: Option<&(Url, Doc)>,
        tokens: &CheckTokens,
    ) -> Option<(Vec<Diagnostic>, bool)> {
        let (own, dtokens) = (&tokens.own, &tokens.domain);
        let c = self.checks.borrow_mut().remove(uri)?;
        let same = c.own.key == own.key
            && match (&c.domain, dtokens) {
                (None, None) => true,
                (Some((u, a)), Some((v, b))) => u == v && a.key == b.key,
                _ => false,
            };
        if !same {
            return None;
        }
        let problem = domain.is_some();
        let moved = c
            .diagnostics
            .iter()
            .map(|d| {
                let mut d = d.clone();
                let relocate = |l: &mut c3c_syntax::diagnostics::Label| {
                    let (old, new, len) = match (l.span.file, &c.domain, dtokens) {
                        (0, Some((_, a)), Some((_, b))) if problem => {
                            (a, b, domain.map_or(0, |(_, d)| d.text.len()))
                        }
                        _ => (&c.own, own, doc.text.len()),
                    };
                    l.span.start = old.map(new, l.span.start, false, len);
                    l.span.end = old.map(new, l.span.end, true, len).max(l.span.start);
                };
                if let Some(l) = &mut d.primary {
                    relocate(l);
                }
                for l in &mut d.secondary {
                    relocate(l);
                }
                d
            })
            .collect();
        Some((moved, c.domain_checked))
    }

    /// Remembers a check of `uri` made on `tokens` (for [`Workspace::reuse`]) and renders it.
    fn store(
        &self,
        uri: &Url,
        doc: &Doc,
        domain: Option<&(Url, Doc)>,
        tokens: CheckTokens,
        diagnostics: Vec<Diagnostic>,
        domain_checked: bool,
    ) -> Vec<lsp_types::Diagnostic> {
        let out = render(uri, doc, domain, &diagnostics, domain_checked);
        self.checks.borrow_mut().insert(
            uri.clone(),
            Checked {
                domain: tokens.domain,
                own: tokens.own,
                diagnostics,
                domain_checked,
            },
        );
        out
    }

    /// The check of `problem` against `domain` after the domain changed: `Ok` with the
    /// diagnostics when the last check can be reused (no token changed), else `Err` with the
    /// job that checks it off the main loop ([`Job::run`], then [`Workspace::finish`]).
    /// `None` when the problem is gone or names another domain by now.
    pub fn problem_check(
        &self,
        problem: &Url,
        domain: &Url,
    ) -> Option<Result<(Url, Vec<lsp_types::Diagnostic>), Job>> {
        let pd = self.doc(problem)?;
        if !pd.is_problem() || self.domain_of(problem, &pd).as_ref() != Some(domain) {
            return None;
        }
        let d = (domain.clone(), self.doc(domain)?);
        let tokens = CheckTokens::of(&pd, Some(&d));
        Some(match self.reuse(problem, &pd, Some(&d), &tokens) {
            Some((diagnostics, ok)) => Ok((
                problem.clone(),
                self.store(problem, &pd, Some(&d), tokens, diagnostics, ok),
            )),
            None => Err(Job {
                uri: problem.clone(),
                doc: pd,
                domain: Some(d),
            }),
        })
    }

    /// The diagnostics of a finished job, when its files are still as the job read them (else
    /// `None`: a newer check supersedes it); the check is remembered for reuse.
    pub fn finish(&self, done: Done) -> Option<(Url, Vec<lsp_types::Diagnostic>)> {
        let Job { uri, doc, domain } = done.job;
        let now = self.doc(&uri)?;
        if now.text != doc.text {
            return None;
        }
        if let Some((du, dd)) = &domain {
            let current = self.doc(du)?;
            if current.text != dd.text || self.domain_of(&uri, &now).as_ref() != Some(du) {
                return None;
            }
        }
        let tokens = CheckTokens::of(&doc, domain.as_ref());
        let out = self.store(
            &uri,
            &doc,
            domain.as_ref(),
            tokens,
            done.diagnostics,
            done.domain_checked,
        );
        Some((uri, out))
    }

    fn check_problem(
        &self,
        uri: &Url,
        doc: &Doc,
        domain: Option<&Url>,
    ) -> Vec<lsp_types::Diagnostic> {
        let Some(d) = domain.and_then(|d| self.doc(d).map(|doc| (d.clone(), doc))) else {
            let name = doc.index.domain.clone().unwrap_or_default();
            return vec![lsp_types::Diagnostic {
                range: lsp_types::Range::default(),
                severity: Some(lsp_types::DiagnosticSeverity::WARNING),
                source: Some("c3c".into()),
                message: format!(
                    "cannot find the domain `{name}` of this problem: open it, put it in `../domains/{name}.c3` or next to the problem, or name it in `c3c.toml` (`[project] domain = \"PATH\"`)"
                ),
                ..Default::default()
            }];
        };
        self.check(uri, doc, Some(&d))
    }
}

/// `[project] domain = "PATH"` of a project file.
fn project_domain(text: &str) -> Option<String> {
    let v: toml::Table = toml::from_str(text).ok()?;
    v.get("project")?
        .get("domain")?
        .as_str()
        .map(str::to_string)
}

/// The sources of a check: file 0 the domain, file 1 the problem (when `domain` is given).
fn sources_of(uri: &Url, doc: &Doc, domain: Option<&(Url, Doc)>) -> SourceMap {
    let mut sources = SourceMap::default();
    if let Some((du, dd)) = domain {
        sources.add(du.to_string(), dd.text.clone());
    }
    sources.add(uri.to_string(), doc.text.clone());
    sources
}

/// Checks `doc` (a domain, or a problem with its domain) as `c3c lint` does: every diagnostic,
/// and whether the domain was checked without errors.
fn run_check(uri: &Url, doc: &Doc, domain: Option<&(Url, Doc)>) -> (Vec<Diagnostic>, bool) {
    let sources = sources_of(uri, doc, domain);
    let (d, p) = (0, domain.map(|_| 1));
    let mut loaded = driver::load(sources, Ok(d), p.map(Ok));
    if let Ok(inst) = loaded.instance() {
        loaded.diagnostics.extend(driver::instance_lints(&inst));
    }
    let ok = loaded.domain.is_some();
    (loaded.diagnostics, ok)
}

/// The diagnostics of a check whose primary span is in `doc` (diagnostics of the domain belong
/// to the domain's own document), as LSP diagnostics.
fn render(
    uri: &Url,
    doc: &Doc,
    domain: Option<&(Url, Doc)>,
    diagnostics: &[Diagnostic],
    domain_checked: bool,
) -> Vec<lsp_types::Diagnostic> {
    let sources = sources_of(uri, doc, domain);
    let problem = domain.is_some();
    let mine = usize::from(problem);
    let lines = LineIndex::new(&doc.text);
    let files: Vec<Url> = sources
        .files
        .iter()
        .map(|f| Url::parse(&f.name).unwrap_or_else(|_| uri.clone()))
        .collect();
    let mut out = vec![];
    for diag in diagnostics {
        let file = diag.primary.as_ref().map(|l| l.span.file);
        if file.is_some_and(|f| f != mine) {
            continue;
        }
        // A domain error seen from a problem: shown once, on the problem's first line.
        if problem && file.is_none() && diag.is_error() && !domain_checked {
            continue;
        }
        out.push(to_lsp(diag, &doc.text, &lines, &sources, &files));
    }
    if problem && !domain_checked {
        out.push(lsp_types::Diagnostic {
            range: lsp_types::Range::default(),
            severity: Some(lsp_types::DiagnosticSeverity::ERROR),
            source: Some("c3c".into()),
            message: "the domain of this problem has errors: the problem cannot be checked until they are fixed".into(),
            ..Default::default()
        });
    }
    out
}

/// A `did you mean `x`?` help: the replacement it suggests.
pub fn suggestion(help: &str) -> Option<String> {
    let rest = help.strip_prefix("did you mean `")?;
    let end = rest.find('`')?;
    Some(rest[..end].to_string())
}

/// A `declare e.g. `DECL`` help: the declaration it suggests.
pub fn declaration(help: &str) -> Option<String> {
    let rest = help.strip_prefix("declare e.g. `")?;
    let end = rest.find('`')?;
    Some(rest[..end].to_string())
}

/// The edit that declares a missing state variable `decl` (`(NAME ARGS) - TYPE :world ROLE`,
/// the help of `E0109`) in a domain: `:world ROLE` added to a variable `NAME` declared without
/// a binding; else the declaration appended to `(:variables ...)`; else a new `(:variables
/// ...)` after `(:types ...)` (or after the domain's name). Returns (start, end, new text) and
/// the fix's title; `None` when `NAME` is already bound to another role.
pub fn declare_fix(text: &str, decl: &str) -> Option<((usize, usize, String), String)> {
    let forms = c3c_syntax::sexp::parse(0, text).ok()?;
    let define = forms.iter().find_map(|f| {
        let items = f.as_list()?;
        (items.first()?.as_symbol()? == "define").then_some(items)
    })?;
    let name = decl
        .strip_prefix('(')?
        .split(|c: char| c.is_whitespace() || c == ')')
        .next()?;
    let binding = &decl[decl.find(":world")?..];
    let section = |key: &str| {
        define.iter().find(|s| {
            s.as_list()
                .and_then(|l| l.first())
                .and_then(Sexp::as_keyword)
                == Some(key)
        })
    };
    if let Some(vars) = section("variables") {
        let items = vars.as_list()?;
        let mut i = 1;
        while i < items.len() {
            let Some(head) = items[i].as_list() else {
                i += 1;
                continue;
            };
            // The declaration runs to the end of its `- TYPE [:world ROLE]`.
            let mut end = items[i].span.end;
            let mut j = i + 1;
            let mut bound = false;
            while j < items.len()
                && (items[j].as_list().is_none() || items[j - 1].as_symbol() == Some("-"))
            {
                bound |= items[j].as_keyword() == Some("world");
                end = items[j].span.end;
                j += 1;
            }
            if head.first().and_then(Sexp::as_symbol) == Some(name) {
                if bound {
                    return None;
                }
                return Some((
                    (end, end, format!(" {binding}")),
                    format!("bind `{name}`: add `{binding}`"),
                ));
            }
            i = j;
        }
        let indent = match items.get(1) {
            Some(first) => {
                let line = text[..first.span.start].rfind('\n').map_or(0, |n| n + 1);
                first.span.start - line
            }
            None => 4,
        };
        let at = vars.span.end.saturating_sub(1);
        return Some((
            (at, at, format!("\n{}{decl}", " ".repeat(indent))),
            format!("declare `{decl}`"),
        ));
    }
    let after = section("types").or_else(|| define.get(1))?;
    let at = after.span.end;
    Some((
        (at, at, format!("\n  (:variables\n    {decl})")),
        format!("declare `{decl}`"),
    ))
}

fn to_lsp(
    d: &Diagnostic,
    text: &str,
    lines: &LineIndex,
    sources: &SourceMap,
    files: &[Url],
) -> lsp_types::Diagnostic {
    let range = d
        .primary
        .as_ref()
        .map(|l| lines.range(l.span.start, l.span.end))
        .unwrap_or_default();
    let mut message = d.message.clone();
    if let Some(l) = &d.primary {
        if !l.message.is_empty() {
            message.push_str(&format!(" ({})", l.message));
        }
    }
    for n in &d.notes {
        message.push_str(&format!("\nnote: {n}"));
    }
    if let Some(h) = &d.help {
        message.push_str(&format!("\nhelp: {h}"));
    }
    let related: Vec<lsp_types::DiagnosticRelatedInformation> = d
        .secondary
        .iter()
        .filter_map(|l| {
            let f = sources.file(l.span.file)?;
            let li = LineIndex::new(&f.text);
            Some(lsp_types::DiagnosticRelatedInformation {
                location: lsp_types::Location::new(
                    files.get(l.span.file)?.clone(),
                    li.range(l.span.start, l.span.end),
                ),
                message: l.message.clone(),
            })
        })
        .collect();
    // The suggested fix, for the code action: a did-you-mean replaces the primary span; a
    // missing declaration is inserted where it belongs.
    let data = d.help.as_deref().and_then(|h| {
        if let Some(s) = suggestion(h) {
            return Some(serde_json::json!({ "replace": s }));
        }
        let ((start, end, new_text), title) = declare_fix(text, &declaration(h)?)?;
        let edit = lsp_types::TextEdit::new(lines.range(start, end), new_text);
        Some(serde_json::json!({ "edit": edit, "title": title }))
    });
    lsp_types::Diagnostic {
        range,
        severity: Some(match d.severity {
            Severity::Error => lsp_types::DiagnosticSeverity::ERROR,
            Severity::Warning => lsp_types::DiagnosticSeverity::WARNING,
        }),
        code: Some(lsp_types::NumberOrString::String(d.code.code.to_string())),
        source: Some("c3c".into()),
        message,
        related_information: (!related.is_empty()).then_some(related),
        data,
        ..Default::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens_ignore_comments_and_layout_and_map_offsets() {
        let a = "(define (domain d) ; a comment\n  (:types x))\n";
        let b = "(define   (domain d)\n  ;; another comment\n  (:types\n     x))";
        let (ta, tb) = (Tokens::of(a), Tokens::of(b));
        assert!(ta.key == tb.key);
        let x = a.find("x)").unwrap_or(0);
        let y = b.find("x)").unwrap_or(0);
        assert_eq!(ta.map(&tb, x, false, b.len()), y);
        assert_eq!(ta.map(&tb, x + 1, true, b.len()), y + 1);
        // A lint setting in a comment is read by the checks: it is a token.
        let c = "(define (domain d) ; c3c: allow(W0001)\n  (:types x))\n";
        assert!(Tokens::of(c).key != ta.key);
    }

    #[test]
    fn a_missing_binding_is_declared_where_it_belongs() {
        let decl = "(pose ?b - (either robot movable)) - pose :world pose";
        // Appended to `(:variables`, aligned with the declarations there.
        let text = "(define (domain d)\n  (:types r - robot)\n  (:variables\n    (on ?b - robot) - body :world support))\n";
        let ((s, e, new), _) = declare_fix(text, decl).expect("a fix");
        let fixed = c3c_syntax::span::splice(text, vec![(s, e, new)]);
        assert!(
            fixed.contains("support\n    (pose ?b - (either robot movable)) - pose :world pose)"),
            "{fixed}"
        );
        // A variable of that name without a binding gets the binding.
        let text = "(define (domain d)\n  (:variables\n    (pose ?b - robot) - pose))\n";
        let ((s, e, new), title) = declare_fix(text, decl).expect("a fix");
        let fixed = c3c_syntax::span::splice(text, vec![(s, e, new)]);
        assert!(
            fixed.contains("(pose ?b - robot) - pose :world pose)"),
            "{fixed}"
        );
        assert!(title.starts_with("bind `pose`"));
        // Bound to another role: no fix.
        let text =
            "(define (domain d)\n  (:variables\n    (pose ?b - robot) - body :world support))\n";
        assert!(declare_fix(text, decl).is_none());
        // No `(:variables`: a new section after `(:types`.
        let text = "(define (domain d)\n  (:types r - robot)\n  (:action a))\n";
        let ((s, e, new), _) = declare_fix(text, decl).expect("a fix");
        let fixed = c3c_syntax::span::splice(text, vec![(s, e, new)]);
        assert!(
            fixed.contains("(:types r - robot)\n  (:variables\n    (pose ?b"),
            "{fixed}"
        );
    }

    /// A check reused after an edit of comments and layout gives exactly what a fresh check
    /// gives (the diagnostics moved with their tokens).
    #[test]
    fn a_reused_check_equals_a_fresh_one() {
        let domain = include_str!("../../../domains/minitaur.c3").replacen(
            ":provider touching",
            ":provider touchng",
            1,
        );
        let uri = Url::parse("file:///nowhere/domains/minitaur.c3").expect("a url");
        let mut ws = Workspace::default();
        ws.open.insert(uri.clone(), Doc::new(domain.clone()));
        let first = ws.diagnostics(&uri);
        assert_eq!(first[0].1.len(), 1, "{first:?}");
        let edited = domain.replacen(";; State variables.", ";; The\n  ;; state variables.", 1);
        ws.open.insert(uri.clone(), Doc::new(edited.clone()));
        let reused = ws.diagnostics(&uri);
        let mut fresh = Workspace::default();
        fresh.open.insert(uri.clone(), Doc::new(edited));
        let fresh = fresh.diagnostics(&uri);
        assert_eq!(reused, fresh);
        assert_eq!(
            reused[0].1[0].range.start.line,
            first[0].1[0].range.start.line + 1
        );
    }
}
