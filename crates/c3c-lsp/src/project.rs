//! The files the server knows: the open documents (their text as the editor has it) and the
//! `.c3` files on disk around them; which domain a problem is checked against; and the checks
//! (the pipeline's `driver::load`, as `c3c lint` runs it) turned into LSP diagnostics.

use crate::index::{self, FileIndex};
use crate::text::LineIndex;
use c3c_search::driver;
use c3c_syntax::diagnostics::{Diagnostic, Severity};
use c3c_syntax::SourceMap;
use lsp_types::Url;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The project file's name (shared with `c3c lint`); `[project] domain = "PATH"` names the
/// domain of the problems below it.
pub const PROJECT_FILE: &str = "c3c.toml";

/// One file: its text and its names.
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
            return Some(Doc::new(d.text.clone()));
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
    /// each open problem naming it; for a problem, its own (checked against its domain).
    pub fn diagnostics(&self, uri: &Url) -> Published {
        let Some(doc) = self.open.get(uri) else {
            return vec![];
        };
        if doc.is_problem() {
            let domain = self.domain_of(uri, doc);
            return vec![(uri.clone(), self.check_problem(uri, doc, domain.as_ref()))];
        }
        let mut out = vec![(uri.clone(), check(uri, doc, None))];
        if doc.is_domain() {
            for p in self.problems_of(uri, doc) {
                if let Some(pd) = self.open.get(&p) {
                    out.push((p.clone(), self.check_problem(&p, pd, Some(uri))));
                }
            }
        }
        out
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
        check(uri, doc, Some(&d))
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

/// Checks `doc` (a domain, or a problem with its domain) and returns the diagnostics whose
/// primary span is in `doc` (diagnostics of the domain belong to the domain's own document).
fn check(uri: &Url, doc: &Doc, domain: Option<&(Url, Doc)>) -> Vec<lsp_types::Diagnostic> {
    let mut sources = SourceMap::default();
    let (d, p) = match domain {
        Some((du, dd)) => {
            let d = sources.add(du.to_string(), dd.text.clone());
            let p = sources.add(uri.to_string(), doc.text.clone());
            (d, Some(p))
        }
        None => (sources.add(uri.to_string(), doc.text.clone()), None),
    };
    let mut loaded = driver::load(sources, Ok(d), p.map(Ok));
    if let Ok(inst) = loaded.instance() {
        loaded.diagnostics.extend(driver::instance_lints(&inst));
    }
    let mine = p.unwrap_or(d);
    let lines = LineIndex::new(&doc.text);
    let files: Vec<Url> = loaded
        .sources
        .files
        .iter()
        .map(|f| Url::parse(&f.name).unwrap_or_else(|_| uri.clone()))
        .collect();
    let mut out = vec![];
    for diag in &loaded.diagnostics {
        let file = diag.primary.as_ref().map(|l| l.span.file);
        if file.is_some_and(|f| f != mine) {
            continue;
        }
        // A domain error seen from a problem: shown once, on the problem's first line.
        if p.is_some() && file.is_none() && diag.is_error() && loaded.domain.is_none() {
            continue;
        }
        out.push(to_lsp(diag, &lines, &loaded.sources, &files));
    }
    if p.is_some() && loaded.domain.is_none() {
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

fn to_lsp(
    d: &Diagnostic,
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
    let data = d
        .help
        .as_deref()
        .and_then(suggestion)
        .map(|s| serde_json::json!({ "replace": s }));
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
