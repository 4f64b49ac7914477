//! One diagnostic type for every phase (syntax, checking, compilation, lints), rendered as
//! rustc-style text through miette or as JSON for editors and CI.

use crate::span::{SourceFile, SourceMap, Span};
use c3c_formats::diagnostics as format;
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
        TOO_MANY = "E0008", "too-many-diagnostics", "more diagnostics than c3c reports for one file; the rest are counted, not shown";
        BAD_LINT_SETTING = "E0009", "bad-lint-setting", "an allow or deny (flag, comment or `c3c.toml`) naming an unknown code, or allowing an error";
        PDDL_FILE = "E0010", "pddl-file", "a classical PDDL file given where a `.c3` file is expected";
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
        HELD_OUT_OF_REACH = "E0205", "held-out-of-reach", "the robot starts holding a body it does not touch, or one on another support";
        TOO_MANY_GROUNDINGS = "E0206", "too-many-groundings", "grounding the problem would examine more groundings than the cap";
        UNREACHABLE_GOAL = "E0300", "unreachable-goal", "a goal that no sequence of actions can reach, even ignoring geometry";
        PLAN_REQUIREMENT = "E0400", "requirement-fails", "a plan step whose requirement does not hold on the state before it, or that can never apply";
        PLAN_EFFECT = "E0401", "effect-fails", "a plan step with an effect that has no value";
        PLAN_STATE = "E0402", "recorded-state-differs", "a plan step whose recorded state is not the state its effects give";
        PLAN_WORLD = "E0403", "world-invariant-broken", "a plan step after which the robot or a body is off its support or overlaps a body";
        PLAN_GOAL = "E0404", "goal-not-reached", "a plan after which a goal condition does not hold";
        UNCERTIFIED_OUTPUT = "W0001", "uncertified-sampler-output", "a sampler output that no certified fact mentions";
        UNUSED_SAMPLER = "W0002", "unused-sampler", "a sampler that no action uses";
        UNCONSTRAINED_PARAMETER = "W0003", "unconstrained-parameter", "an action parameter that no requirement, sampler or effect uses";
        NEVER_WRITTEN = "W0004", "variable-never-written", "a state variable that no effect assigns";
        NEVER_READ = "W0005", "variable-never-read", "a state variable that no requirement, effect or goal reads";
        NEVER_APPLICABLE = "W0006", "action-never-applicable", "an action that can never apply in the problem";
        UNUSED_CONTRACT = "W0007", "unused-contract", "a contract function that nothing calls";
        POSE_LITERAL_GOAL = "W0008", "pose-literal-goal", "a goal that asks a pose variable for an exact pose, which sampling never hits";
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

/// Most diagnostics one phase keeps (per file): beyond this they are only counted, so that a
/// huge malformed input cannot flood the output or take forever to render.
pub const MAX_DIAGNOSTICS: usize = 100;

/// Errors collected by a phase; a phase goes on after an error where it can, so that one run
/// reports as much as possible.
#[derive(Default, Debug)]
pub struct Diagnostics {
    pub items: Vec<Diagnostic>,
    /// Errors not kept because [`MAX_DIAGNOSTICS`] diagnostics were already kept.
    pub suppressed_errors: usize,
    /// Warnings not kept, likewise.
    pub suppressed_warnings: usize,
}

impl Diagnostics {
    pub fn push(&mut self, d: Diagnostic) {
        if self.items.len() < MAX_DIAGNOSTICS {
            self.items.push(d);
        } else if d.is_error() {
            self.suppressed_errors += 1;
        } else {
            self.suppressed_warnings += 1;
        }
    }
    /// Diagnostics pushed so far, kept or not.
    pub fn count(&self) -> usize {
        self.items.len() + self.suppressed_errors + self.suppressed_warnings
    }
    /// Whether further diagnostics would only be counted.
    pub fn is_full(&self) -> bool {
        self.items.len() >= MAX_DIAGNOSTICS
    }
    pub fn has_errors(&self) -> bool {
        self.suppressed_errors > 0 || self.items.iter().any(|d| d.is_error())
    }
    pub fn extend(&mut self, other: Diagnostics) {
        for d in other.items {
            self.push(d);
        }
        self.suppressed_errors += other.suppressed_errors;
        self.suppressed_warnings += other.suppressed_warnings;
    }
    /// The kept diagnostics, followed (if any were not kept) by one that counts the others.
    pub fn into_vec(self) -> Vec<Diagnostic> {
        let mut items = self.items;
        let (e, w) = (self.suppressed_errors, self.suppressed_warnings);
        if e + w > 0 {
            let mut d = Diagnostic::global(
                codes::TOO_MANY,
                {
                    let mut parts = vec![];
                    if e > 0 {
                        parts.push(format!("{e} more {}", if e == 1 { "error" } else { "errors" }));
                    }
                    if w > 0 {
                        parts.push(format!("{w} more {}", if w == 1 { "warning" } else { "warnings" }));
                    }
                    format!("{} not shown", parts.join(" and "))
                },
            )
            .with_help(format!("c3c shows at most {MAX_DIAGNOSTICS} diagnostics per file and phase; fix these and run it again"));
            if e == 0 {
                d.severity = Severity::Warning;
            }
            items.push(d);
        }
        items
    }
}

/// "Did you mean": the closest candidate within a third of the length (at least 1), the first
/// of equally close ones; failing that, the shortest candidate that starts with `name` (a name
/// of three or more characters: `fits` for `fits-on`). Cheap on long candidate lists:
/// candidates whose length alone rules them out are skipped, and the distance computation
/// stops at the limit.
pub fn did_you_mean<'a>(
    name: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<String> {
    let a: Vec<char> = name.chars().collect();
    let mut best: Option<(usize, &str)> = None;
    let mut prefixed: Option<&str> = None;
    for c in candidates {
        if c == name {
            continue;
        }
        if a.len() >= 3 && c.starts_with(name) && prefixed.is_none_or(|p| c.len() < p.len()) {
            prefixed = Some(c);
        }
        let m = c.chars().count();
        let mut limit = (a.len().max(m) / 3).max(1);
        if let Some((bd, _)) = best {
            if bd == 0 {
                break;
            }
            limit = limit.min(bd - 1);
        }
        if a.len().abs_diff(m) > limit {
            continue;
        }
        if let Some(d) = edit_distance_within(&a, c, limit) {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c).or(prefixed).map(str::to_string)
}

/// Edit distance between `a` and `b` (insertions, deletions, substitutions and swaps of two
/// adjacent characters, so that `form` is one edit from `from`) if it is at most `limit`.
fn edit_distance_within(a: &[char], b: &str, limit: usize) -> Option<usize> {
    let b: Vec<char> = b.chars().collect();
    let mut prev2: Vec<usize> = vec![0; b.len() + 1];
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for i in 1..=a.len() {
        let mut cur = vec![i; b.len() + 1];
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            cur[j] = (prev[j] + 1).min(cur[j - 1] + 1).min(prev[j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                cur[j] = cur[j].min(prev2[j - 2] + 1);
            }
        }
        if cur.iter().min().is_some_and(|m| *m > limit) {
            return None;
        }
        prev2 = std::mem::replace(&mut prev, cur);
    }
    Some(prev[b.len()]).filter(|d| *d <= limit)
}

// ---------------------------------------------------------------------------------------------
// Rendering

/// Labels spanning more lines than this are drawn on their first line only.
const MAX_LABEL_LINES: usize = 1;
/// Lines longer than this (in bytes) are not shown whole: the snippet shows a window around
/// each label instead.
const MAX_LINE_SHOWN: usize = 300;
/// Characters shown either side of a label in a window of a long line.
const WINDOW: usize = 40;

/// A label ready to draw: a byte range of the file, on character boundaries.
struct DrawLabel {
    start: usize,
    end: usize,
    message: String,
    primary: bool,
}

/// The text of a file as drawn: control characters (which would garble a terminal or a
/// snapshot) replaced by printable ones of the same length in bytes, so offsets stay valid.
fn printable(text: &str) -> std::borrow::Cow<'_, str> {
    let bad = |c: char, next: Option<char>| {
        (c.is_control() && c != '\n' && c != '\t' && !(c == '\r' && next == Some('\n')))
            || c == '\u{feff}'
    };
    let mut chars = text.chars().peekable();
    let mut any = false;
    while let Some(c) = chars.next() {
        if bad(c, chars.peek().copied()) {
            any = true;
            break;
        }
    }
    if !any {
        return std::borrow::Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len());
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        if bad(c, chars.peek().copied()) {
            out.push(match c.len_utf8() {
                1 => '?',
                2 => '¿',
                3 => '\u{fffd}',
                _ => '\u{1f5cb}',
            });
        } else {
            out.push(c);
        }
    }
    std::borrow::Cow::Owned(out)
}

/// A source for miette that finds lines through the file's line index (miette's own `String`
/// source scans the file from its start for every label, and miscounts lines, which merges
/// snippets that are far apart).
#[derive(Clone, Copy)]
struct Indexed<'a> {
    text: &'a str,
    starts: &'a [usize],
}

impl Indexed<'_> {
    fn line_of(&self, offset: usize) -> usize {
        match self.starts.binary_search(&offset) {
            Ok(i) => i,
            Err(i) => i - 1,
        }
    }
    fn line_end(&self, line: usize) -> usize {
        self.starts
            .get(line + 1)
            .copied()
            .unwrap_or(self.text.len())
    }
}

impl miette::SourceCode for Indexed<'_> {
    fn read_span<'a>(
        &'a self,
        span: &miette::SourceSpan,
        before: usize,
        after: usize,
    ) -> Result<Box<dyn miette::SpanContents<'a> + 'a>, miette::MietteError> {
        let (start, len) = (span.offset(), span.len());
        if start + len > self.text.len() {
            return Err(miette::MietteError::OutOfBounds);
        }
        let first = self.line_of(start);
        let last = self.line_of(if len == 0 { start } else { start + len - 1 });
        let ctx_first = first.saturating_sub(before);
        let ctx_last = (last + after).min(self.starts.len() - 1);
        let data_start = self.starts[ctx_first];
        let data_end = self.line_end(ctx_last);
        let (line, column) = if before == 0 {
            (
                first,
                self.text
                    .get(self.starts[first]..start)
                    .map(|s| s.chars().count())
                    .unwrap_or(0),
            )
        } else {
            (ctx_first, 0)
        };
        Ok(Box::new(miette::MietteSpanContents::new(
            &self.text.as_bytes()[data_start..data_end],
            (data_start, data_end - data_start).into(),
            line,
            column,
            ctx_last - ctx_first + 1,
        )))
    }
}

/// A diagnostic's snippet as miette draws it: the source and the labels. Its message is
/// empty: the header c3c writes itself carries the message.
struct MietteView<'a> {
    severity: Severity,
    source: Indexed<'a>,
    labels: &'a [DrawLabel],
}

impl std::fmt::Debug for MietteView<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "MietteView")
    }
}
impl std::fmt::Display for MietteView<'_> {
    fn fmt(&self, _: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        Ok(())
    }
}
impl std::error::Error for MietteView<'_> {}

impl miette::Diagnostic for MietteView<'_> {
    fn severity(&self) -> Option<miette::Severity> {
        Some(match self.severity {
            Severity::Error => miette::Severity::Error,
            Severity::Warning => miette::Severity::Warning,
        })
    }
    fn source_code(&self) -> Option<&dyn miette::SourceCode> {
        Some(&self.source)
    }
    fn labels(&self) -> Option<Box<dyn Iterator<Item = miette::LabeledSpan> + '_>> {
        Some(Box::new(self.labels.iter().map(|l| {
            let span = (l.start, l.end - l.start);
            if l.primary {
                miette::LabeledSpan::new_primary_with_span(Some(l.message.clone()), span)
            } else {
                miette::LabeledSpan::new_with_span(Some(l.message.clone()), span)
            }
        })))
    }
}

fn floor_boundary(text: &str, mut i: usize) -> usize {
    i = i.min(text.len());
    while !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

fn ceil_boundary(text: &str, mut i: usize) -> usize {
    i = i.min(text.len());
    while !text.is_char_boundary(i) {
        i += 1;
    }
    i
}

/// The labels of `d` in `file`, primary first, clamped to the text and to a few lines.
fn draw_labels(d: &Diagnostic, file: &SourceFile, id: usize) -> Vec<DrawLabel> {
    let text = file.text.as_str();
    let starts = file.line_starts();
    let mut out = vec![];
    let all = d
        .primary
        .iter()
        .map(|l| (l, true))
        .chain(d.secondary.iter().map(|l| (l, false)));
    for (l, primary) in all.filter(|(l, _)| l.span.file == id) {
        let start = floor_boundary(text, l.span.start);
        let mut end = ceil_boundary(text, l.span.end.max(start));
        let first = file.line_index(start);
        let last = file.line_index(end.saturating_sub(1).max(start));
        if last + 1 - first > MAX_LABEL_LINES {
            // The rest of the first line, without its newline.
            let line_end = starts.get(first + 1).map(|e| e - 1).unwrap_or(text.len());
            end = floor_boundary(text, line_end.max(start));
        }
        out.push(DrawLabel {
            start,
            end,
            message: l.message.clone(),
            primary,
        });
    }
    out
}

/// Whether any line a snippet of these labels would show is too long to print whole.
fn has_long_lines(file: &SourceFile, labels: &[DrawLabel]) -> bool {
    let starts = file.line_starts();
    let len_of = |i: usize| starts.get(i + 1).copied().unwrap_or(file.text.len()) - starts[i];
    labels.iter().any(|l| {
        let first = file.line_index(l.start).saturating_sub(1);
        let last =
            (file.line_index(l.end.saturating_sub(1).max(l.start)) + 1).min(starts.len() - 1);
        (first..=last).any(|i| len_of(i) > MAX_LINE_SHOWN)
    })
}

/// A compact snippet for labels on very long lines: a window of each labelled line.
fn window_snippet(out: &mut String, file: &SourceFile, text: &str, labels: &[DrawLabel]) {
    let starts = file.line_starts();
    let width = labels
        .iter()
        .map(|l| (file.line_index(l.start) + 1).to_string().len())
        .max()
        .unwrap_or(1);
    let pad = " ".repeat(width);
    let _ = writeln!(out, " {pad} ╭────");
    for l in labels {
        let line = file.line_index(l.start);
        let line_start = starts[line];
        let line_end = starts.get(line + 1).map(|e| e - 1).unwrap_or(text.len());
        let before: Vec<char> = text[line_start..l.start].chars().collect();
        let inside: Vec<char> = text[l.start..l.end.min(line_end.max(l.start))]
            .chars()
            .collect();
        let after: Vec<char> = text[l.end.min(line_end.max(l.start))..line_end.max(l.start)]
            .chars()
            .collect();
        let shown_inside = inside.len().min(2 * WINDOW);
        let left = before.len().saturating_sub(WINDOW);
        let mut excerpt = String::new();
        if left > 0 {
            excerpt.push('…');
        }
        excerpt.extend(&before[left..]);
        excerpt.extend(&inside[..shown_inside]);
        if shown_inside < inside.len() {
            excerpt.push('…');
        } else {
            excerpt.extend(after.iter().take(WINDOW));
            if after.len() > WINDOW {
                excerpt.push('…');
            }
        }
        let indent = before.len() - left + usize::from(left > 0);
        let _ = writeln!(out, " {:>width$} │ {}", line + 1, excerpt.trim_end());
        let _ = writeln!(
            out,
            " {pad} · {}{} {}",
            " ".repeat(indent),
            "^".repeat(shown_inside.max(1)),
            l.message
        );
    }
    let _ = writeln!(out, " {pad} ╰────");
}

/// Renders diagnostics as text: a rustc-style header (`error[E0100]: ...`, `--> file:line:col`),
/// miette's snippet with the labels, then notes and help (`= note: ...`, `= help: ...`).
/// `color` adds ANSI colours.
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
    // The printable text of each file, made when a diagnostic first needs it.
    let mut printable_text: Vec<Option<std::borrow::Cow<'_, str>>> =
        vec![None; sources.files.len()];
    for d in diags {
        let kind = match d.severity {
            Severity::Error => "error",
            Severity::Warning => "warning",
        };
        let _ = writeln!(out, "{kind}[{}]: {}", d.code.code, d.message);
        let here = d.primary.as_ref().map(|p| p.span.file);
        if let Some(p) = &d.primary {
            let _ = writeln!(out, "  --> {}", sources.location(p.span));
        }
        if let Some(file) = here.and_then(|id| sources.file(id)) {
            let id = here.unwrap_or(0);
            let labels = draw_labels(d, file, id);
            let text: &str = printable_text[id].get_or_insert_with(|| printable(&file.text));
            if file.text.is_empty() {
                // No snippet to draw: say what the labels would.
                for l in &labels {
                    let _ = writeln!(out, "  = note: {}", l.message);
                }
            } else if has_long_lines(file, &labels) {
                window_snippet(&mut out, file, text, &labels);
            } else {
                let source = Indexed {
                    text,
                    starts: file.line_starts(),
                };
                // miette draws the message (empty here: the header above has it), then the
                // snippet. What it draws for an empty message is the same for every
                // diagnostic of this severity: drawn without labels, it is the prefix to drop.
                let view = MietteView {
                    severity: d.severity,
                    source,
                    labels: &labels,
                };
                let bare = MietteView {
                    severity: d.severity,
                    source,
                    labels: &[],
                };
                let (mut body, mut prefix) = (String::new(), String::new());
                if handler.render_report(&mut body, &view).is_ok()
                    && handler.render_report(&mut prefix, &bare).is_ok()
                {
                    let snippet = body.strip_prefix(prefix.as_str()).unwrap_or(&body);
                    for line in snippet.lines().skip_while(|l| l.trim().is_empty()) {
                        let _ = writeln!(out, "{}", line.trim_end());
                    }
                }
            }
        }
        for n in &d.notes {
            let _ = writeln!(out, "  = note: {n}");
        }
        // Secondary labels in other files cannot be drawn in this snippet: say where they are.
        for l in d.secondary.iter().filter(|l| Some(l.span.file) != here) {
            let _ = writeln!(
                out,
                "  = note: {} at {}",
                l.message,
                sources.location(l.span)
            );
        }
        if let Some(h) = &d.help {
            let _ = writeln!(out, "  = help: {h}");
        }
        out.push('\n');
    }
    if !diags.is_empty() {
        let (errors, warnings) = counts(diags);
        let _ = writeln!(
            out,
            "{}, {}",
            plural(errors, "error"),
            plural(warnings, "warning")
        );
    }
    out
}

/// Errors and warnings among the diagnostics shown (a "not shown" summary is not one).
fn counts(diags: &[Diagnostic]) -> (usize, usize) {
    let shown = diags.iter().filter(|d| d.code != codes::TOO_MANY);
    let errors = shown.clone().filter(|d| d.is_error()).count();
    (errors, shown.count() - errors)
}

/// `1 argument`, `2 arguments`.
pub fn plural(n: usize, word: &str) -> String {
    if n == 1 {
        format!("1 {word}")
    } else {
        format!("{n} {word}s")
    }
}

fn json_label(l: &Label, sources: &SourceMap) -> format::Label {
    let (line, column) = sources.line_col(l.span.file, l.span.start);
    let (end_line, end_column) = sources.line_col(l.span.file, l.span.end);
    format::Label {
        column,
        end_column,
        end_line,
        file: sources
            .file(l.span.file)
            .map(|f| f.name.clone())
            .unwrap_or_default(),
        line,
        message: l.message.clone(),
    }
}

/// The `c3c-diagnostics/1` document of `diags` (see `docs/formats.md`).
pub fn render_json(diags: &[Diagnostic], sources: &SourceMap) -> format::Diagnostics {
    let diagnostics = diags
        .iter()
        .map(|d| format::Diagnostic {
            code: d.code.code.into(),
            help: d.help.clone(),
            location: d.primary.as_ref().map(|l| json_label(l, sources)),
            message: d.message.clone(),
            name: d.code.name.into(),
            notes: d.notes.clone(),
            related: d.secondary.iter().map(|l| json_label(l, sources)).collect(),
            severity: match d.severity {
                Severity::Warning => format::Severity::Warning,
                Severity::Error => format::Severity::Error,
            },
        })
        .collect();
    let (errors, warnings) = counts(diags);
    format::Diagnostics {
        diagnostics,
        errors,
        format: <format::Diagnostics as c3c_formats::Format>::FORMAT.into(),
        warnings,
    }
}
