//! One diagnostic type for every phase (syntax, checking, compilation, lints), rendered as
//! rustc-style text through miette or as JSON for editors and CI.

use crate::syntax::{SourceMap, Span};
use serde::Serialize;
use std::fmt::Write as _;

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    Warning,
    Error,
}

/// A stable diagnostic code with its kebab-case name (documented in `docs/lints.md`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Code {
    pub code: &'static str,
    pub name: &'static str,
    pub summary: &'static str,
}

/// Every code c3c can report. The table is the source of `docs/lints.md` and of
/// `c3c lint --list`.
pub mod codes {
    use super::Code;
    macro_rules! codes {
        ($($id:ident = $code:literal, $name:literal, $summary:literal;)*) => {
            $(pub const $id: Code = Code { code: $code, name: $name, summary: $summary };)*
            pub const ALL: &[Code] = &[$($id),*];
        };
    }
    codes! {
        IO = "E0001", "unreadable-file", "the file cannot be read or is not UTF-8 text";
        SYNTAX = "E0002", "syntax-error", "a character or token that is not part of the C3 syntax";
        UNBALANCED = "E0003", "unbalanced-parentheses", "an unclosed `(` or a stray `)`";
        NESTING_TOO_DEEP = "E0004", "nesting-too-deep", "lists nested deeper than the reader accepts";
        MALFORMED = "E0005", "malformed-form", "a form with the wrong shape: missing or misplaced parts";
        UNKNOWN_KEYWORD = "E0006", "unknown-keyword", "a `:keyword` that the form does not take";
        EMPTY_FILE = "E0007", "empty-file", "a file with no `(define ...)`";
        UNKNOWN_NAME = "E0100", "unknown-name", "a name that is not declared";
        WRONG_ARITY = "E0101", "wrong-arity", "a call with the wrong number of arguments";
        TYPE_MISMATCH = "E0102", "type-mismatch", "a value of the wrong type";
        UNKNOWN_PROVIDER = "E0103", "unknown-provider", "a contract or sampler bound to no built-in provider";
        DUPLICATE = "E0104", "duplicate-declaration", "two declarations with the same name";
        DOMAIN_MISMATCH = "E0105", "domain-mismatch", "a problem written for another domain";
        BAD_CERTIFICATE = "E0106", "uncertifiable-fact", "a sampler certifies a fact its provider does not guarantee";
        UNSAMPLED_PARAMETER = "E0107", "unsampled-parameter", "a continuous action parameter with no sampler";
        BAD_EFFECT = "E0108", "bad-effect", "an effect that assigns something other than a state variable";
        WORLD_BINDING = "E0109", "bad-world-binding", "state variables bound to the world model with the wrong signature";
        DEGENERATE_POLYGON = "E0200", "degenerate-polygon", "a polygon with too few vertices, repeated vertices or no area";
        SELF_INTERSECTING = "E0201", "self-intersecting-polygon", "a polygon whose edges cross";
        COLLISION = "E0202", "body-in-collision", "a body or the robot overlaps another body on its support at the start";
        OFF_SUPPORT = "E0203", "body-off-support", "a body or the robot is not inside its support at the start";
        BAD_WORLD = "E0204", "bad-world", "a world entry with a missing or invalid attribute";
        UNREACHABLE_GOAL = "E0300", "unreachable-goal", "a goal that no sequence of actions can reach, even ignoring geometry";
        UNCERTIFIED_OUTPUT = "W0001", "uncertified-sampler-output", "a sampler output that no certified fact mentions";
        UNUSED_SAMPLER = "W0002", "unused-sampler", "a sampler that no action uses";
        UNCONSTRAINED_PARAMETER = "W0003", "unconstrained-parameter", "an action parameter that no requirement, sampler or effect uses";
        NEVER_WRITTEN = "W0004", "variable-never-written", "a state variable that no effect assigns";
        NEVER_READ = "W0005", "variable-never-read", "a state variable that no requirement, effect or goal reads";
        NEVER_APPLICABLE = "W0006", "action-never-applicable", "an action that can never apply in the problem";
        UNUSED_CONTRACT = "W0007", "unused-contract", "a contract function that nothing calls";
    }
}

#[derive(Clone, Debug, Serialize)]
pub struct Label {
    pub span: Span,
    pub message: String,
}

impl Label {
    pub fn new(span: Span, message: impl Into<String>) -> Label {
        Label {
            span,
            message: message.into(),
        }
    }
}

#[derive(Clone, Debug)]
pub struct Diagnostic {
    pub code: Code,
    pub severity: Severity,
    pub message: String,
    pub primary: Option<Label>,
    pub secondary: Vec<Label>,
    pub help: Option<String>,
    pub notes: Vec<String>,
}

impl Diagnostic {
    pub fn error(code: Code, message: impl Into<String>, primary: Label) -> Diagnostic {
        Diagnostic {
            code,
            severity: Severity::Error,
            message: message.into(),
            primary: Some(primary),
            secondary: Vec::new(),
            help: None,
            notes: Vec::new(),
        }
    }
    pub fn warning(code: Code, message: impl Into<String>, primary: Label) -> Diagnostic {
        Diagnostic {
            severity: Severity::Warning,
            ..Diagnostic::error(code, message, primary)
        }
    }
    /// A diagnostic about no particular place (an unreadable file, say).
    pub fn global(code: Code, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            code,
            severity: Severity::Error,
            message: message.into(),
            primary: None,
            secondary: Vec::new(),
            help: None,
            notes: Vec::new(),
        }
    }
    pub fn with_secondary(mut self, label: Label) -> Diagnostic {
        self.secondary.push(label);
        self
    }
    pub fn with_help(mut self, help: impl Into<String>) -> Diagnostic {
        self.help = Some(help.into());
        self
    }
    pub fn with_note(mut self, note: impl Into<String>) -> Diagnostic {
        self.notes.push(note.into());
        self
    }
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
}

/// Errors collected by a phase; a phase goes on after an error where it can, so that one run
/// reports as much as possible.
#[derive(Default, Debug)]
pub struct Diagnostics {
    pub items: Vec<Diagnostic>,
}

impl Diagnostics {
    pub fn push(&mut self, d: Diagnostic) {
        self.items.push(d);
    }
    pub fn has_errors(&self) -> bool {
        self.items.iter().any(|d| d.is_error())
    }
    pub fn extend(&mut self, other: Diagnostics) {
        self.items.extend(other.items);
    }
}

/// "Did you mean" by edit distance: the closest candidate within a third of the length.
pub fn did_you_mean<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<String> {
    let mut best: Option<(usize, &str)> = None;
    for c in candidates {
        let d = edit_distance(name, c);
        let limit = (name.chars().count().max(c.chars().count()) / 3).max(1);
        if d <= limit && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c.to_string())
}

fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for i in 1..=a.len() {
        let mut cur = vec![i; b.len() + 1];
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            cur[j] = (prev[j] + 1).min(cur[j - 1] + 1).min(prev[j - 1] + cost);
        }
        prev = cur;
    }
    prev[b.len()]
}

// ---------------------------------------------------------------------------------------------
// Rendering

struct MietteView<'a> {
    d: &'a Diagnostic,
    sources: &'a SourceMap,
    file: usize,
}

impl std::fmt::Debug for MietteView<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.d.message)
    }
}
impl std::fmt::Display for MietteView<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.d.message)
    }
}
impl std::error::Error for MietteView<'_> {}

impl miette::Diagnostic for MietteView<'_> {
    fn code<'b>(&'b self) -> Option<Box<dyn std::fmt::Display + 'b>> {
        Some(Box::new(format!("{}({})", self.d.code.code, self.d.code.name)))
    }
    fn severity(&self) -> Option<miette::Severity> {
        Some(match self.d.severity {
            Severity::Error => miette::Severity::Error,
            Severity::Warning => miette::Severity::Warning,
        })
    }
    fn help<'b>(&'b self) -> Option<Box<dyn std::fmt::Display + 'b>> {
        let mut text = String::new();
        for n in &self.d.notes {
            let _ = writeln!(text, "note: {n}");
        }
        // Secondary labels in other files cannot be drawn in this snippet: say where they are.
        for l in &self.d.secondary {
            if l.span.file != self.file {
                let _ = writeln!(text, "note: {} at {}", l.message, self.sources.location(l.span));
            }
        }
        if let Some(h) = &self.d.help {
            let _ = write!(text, "help: {h}");
        }
        let text = text.trim_end().to_string();
        if text.is_empty() {
            None
        } else {
            Some(Box::new(text))
        }
    }
    fn source_code(&self) -> Option<&dyn miette::SourceCode> {
        self.d.primary.as_ref()?;
        self.sources
            .file(self.file)
            .map(|f| &f.text as &dyn miette::SourceCode)
    }
    fn labels(&self) -> Option<Box<dyn Iterator<Item = miette::LabeledSpan> + '_>> {
        let primary = self.d.primary.as_ref()?;
        let mut labels = vec![miette::LabeledSpan::new_primary_with_span(
            Some(primary.message.clone()),
            (primary.span.start, primary.span.end.saturating_sub(primary.span.start)),
        )];
        for l in self.d.secondary.iter().filter(|l| l.span.file == self.file) {
            labels.push(miette::LabeledSpan::new_with_span(
                Some(l.message.clone()),
                (l.span.start, l.span.end.saturating_sub(l.span.start)),
            ));
        }
        Some(Box::new(labels.into_iter()))
    }
}

/// Renders diagnostics as text: a rustc-style header (`error[E0100]: ...`, `--> file:line:col`)
/// followed by miette's snippet with labels. `color` adds ANSI colours.
pub fn render_human(diags: &[Diagnostic], sources: &SourceMap, color: bool) -> String {
    let theme = if color {
        miette::GraphicalTheme::unicode()
    } else {
        miette::GraphicalTheme::unicode_nocolor()
    };
    let handler = miette::GraphicalReportHandler::new_themed(theme)
        .with_width(100)
        .with_links(false);
    let mut out = String::new();
    for d in diags {
        let kind = match d.severity {
            Severity::Error => "error",
            Severity::Warning => "warning",
        };
        let _ = writeln!(out, "{kind}[{}]: {}", d.code.code, d.message);
        let file = d.primary.as_ref().map(|l| l.span.file).unwrap_or(0);
        if let Some(p) = &d.primary {
            let _ = writeln!(out, "  --> {}", sources.location(p.span));
        }
        let view = MietteView { d, sources, file };
        let mut body = String::new();
        if handler.render_report(&mut body, &view).is_ok() {
            // miette repeats the message and code on its first line; the header above has them.
            let rest: Vec<&str> = body.lines().skip(1).collect();
            for line in rest {
                let _ = writeln!(out, "{}", line.trim_end());
            }
        }
        out.push('\n');
    }
    let errors = diags.iter().filter(|d| d.is_error()).count();
    let warnings = diags.len() - errors;
    if !diags.is_empty() {
        let _ = writeln!(out, "{errors} error(s), {warnings} warning(s)");
    }
    out
}

#[derive(Serialize)]
struct JsonLabel {
    file: String,
    line: usize,
    column: usize,
    end_line: usize,
    end_column: usize,
    message: String,
}

#[derive(Serialize)]
struct JsonDiagnostic {
    code: &'static str,
    name: &'static str,
    severity: Severity,
    message: String,
    location: Option<JsonLabel>,
    related: Vec<JsonLabel>,
    help: Option<String>,
    notes: Vec<String>,
}

fn json_label(l: &Label, sources: &SourceMap) -> JsonLabel {
    let (line, column) = sources.line_col(l.span.file, l.span.start);
    let (end_line, end_column) = sources.line_col(l.span.file, l.span.end);
    JsonLabel {
        file: sources
            .file(l.span.file)
            .map(|f| f.name.clone())
            .unwrap_or_default(),
        line,
        column,
        end_line,
        end_column,
        message: l.message.clone(),
    }
}

/// Renders diagnostics as the `c3c-diagnostics/1` JSON document (see `docs/formats.md`).
pub fn render_json(diags: &[Diagnostic], sources: &SourceMap) -> serde_json::Value {
    let items: Vec<JsonDiagnostic> = diags
        .iter()
        .map(|d| JsonDiagnostic {
            code: d.code.code,
            name: d.code.name,
            severity: d.severity,
            message: d.message.clone(),
            location: d.primary.as_ref().map(|l| json_label(l, sources)),
            related: d.secondary.iter().map(|l| json_label(l, sources)).collect(),
            help: d.help.clone(),
            notes: d.notes.clone(),
        })
        .collect();
    serde_json::json!({
        "format": "c3c-diagnostics/1",
        "errors": diags.iter().filter(|d| d.is_error()).count(),
        "warnings": diags.iter().filter(|d| !d.is_error()).count(),
        "diagnostics": items,
    })
}
