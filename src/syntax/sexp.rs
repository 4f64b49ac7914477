//! The s-expression tree of a `.c3` file, parsed with pest from `grammar/c3.pest`.

use super::{FileId, Span};
use crate::diagnostics::{codes, Diagnostic, Label};
use pest::Parser;

#[derive(pest_derive::Parser)]
#[grammar = "../grammar/c3.pest"]
struct C3Parser;

/// Deepest list nesting accepted. Real files nest less than 10 levels; the limit keeps the
/// recursive parser and every later pass far from the stack limit.
pub const MAX_DEPTH: usize = 64;

#[derive(Clone, Debug, PartialEq)]
pub enum SexpKind {
    List(Vec<Sexp>),
    /// A plain name: `move`, `ground`, `none`, `and`.
    Symbol(String),
    /// `:parameters` (stored without the colon).
    Keyword(String),
    /// `?p` (stored without the question mark).
    Variable(String),
    Number(f64),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Sexp {
    pub kind: SexpKind,
    pub span: Span,
}

impl Sexp {
    pub fn as_list(&self) -> Option<&[Sexp]> {
        match &self.kind {
            SexpKind::List(items) => Some(items),
            _ => None,
        }
    }
    pub fn as_symbol(&self) -> Option<&str> {
        match &self.kind {
            SexpKind::Symbol(s) => Some(s),
            _ => None,
        }
    }
    pub fn as_keyword(&self) -> Option<&str> {
        match &self.kind {
            SexpKind::Keyword(s) => Some(s),
            _ => None,
        }
    }
    /// A short description for error messages ("a list", "the number 3", ...).
    pub fn describe(&self) -> String {
        match &self.kind {
            SexpKind::List(items) if items.is_empty() => "an empty list".into(),
            SexpKind::List(_) => "a list".into(),
            SexpKind::Symbol(s) => format!("the name `{s}`"),
            SexpKind::Keyword(k) => format!("the keyword `:{k}`"),
            SexpKind::Variable(v) => format!("the parameter `?{v}`"),
            SexpKind::Number(n) => format!("the number {n}"),
        }
    }
}

/// Parses a whole file into its top-level forms.
pub fn parse(file: FileId, text: &str) -> Result<Vec<Sexp>, Diagnostic> {
    check_brackets(file, text)?;
    let pairs = C3Parser::parse(Rule::file, text).map_err(|e| pest_error(file, text, e))?;
    let mut out = Vec::new();
    for pair in pairs {
        if pair.as_rule() == Rule::file {
            for inner in pair.into_inner() {
                if inner.as_rule() != Rule::EOI {
                    out.push(convert(file, inner));
                }
            }
        }
    }
    Ok(out)
}

fn convert(file: FileId, pair: pest::iterators::Pair<'_, Rule>) -> Sexp {
    let sp = pair.as_span();
    let span = Span::new(file, sp.start(), sp.end());
    let kind = match pair.as_rule() {
        Rule::list => SexpKind::List(
            pair.into_inner()
                .filter(|p| !matches!(p.as_rule(), Rule::open | Rule::close))
                .map(|p| convert(file, p))
                .collect(),
        ),
        Rule::number => SexpKind::Number(pair.as_str().parse().unwrap_or(f64::NAN)),
        Rule::keyword => SexpKind::Keyword(pair.as_str()[1..].to_string()),
        Rule::variable => SexpKind::Variable(pair.as_str()[1..].to_string()),
        _ => SexpKind::Symbol(pair.as_str().to_string()),
    };
    Sexp { kind, span }
}

/// Bracket balance and nesting depth, checked before pest so that the errors can name the
/// bracket that was opened and never closed, and so that deep nesting cannot overflow the stack.
fn check_brackets(file: FileId, text: &str) -> Result<(), Diagnostic> {
    let mut stack: Vec<usize> = Vec::new();
    let mut in_comment = false;
    for (i, b) in text.bytes().enumerate() {
        if in_comment {
            if b == b'\n' {
                in_comment = false;
            }
            continue;
        }
        match b {
            b';' => in_comment = true,
            b'(' => {
                stack.push(i);
                if stack.len() > MAX_DEPTH {
                    return Err(Diagnostic::error(
                        codes::NESTING_TOO_DEEP,
                        format!("lists nest more than {MAX_DEPTH} levels deep"),
                        Label::new(Span::new(file, i, i + 1), "this list is too deeply nested"),
                    )
                    .with_help("C3 files need only a few levels of nesting; check for runaway parentheses"));
                }
            }
            b')' => {
                if stack.pop().is_none() {
                    return Err(Diagnostic::error(
                        codes::UNBALANCED,
                        "unexpected `)` with no matching `(`",
                        Label::new(Span::new(file, i, i + 1), "this `)` closes nothing"),
                    ));
                }
            }
            _ => {}
        }
    }
    if let Some(&open) = stack.last() {
        let mut d = Diagnostic::error(
            codes::UNBALANCED,
            "unclosed `(`: expected `)` before the end of the file",
            Label::new(Span::new(file, open, open + 1), "this `(` is never closed"),
        );
        if let Some(&outer) = stack.first() {
            if outer != open {
                d = d.with_secondary(Label::new(
                    Span::new(file, outer, outer + 1),
                    "inside the list opened here",
                ));
            }
        }
        return Err(d.with_help("add the missing `)`"));
    }
    Ok(())
}

fn pest_error(file: FileId, text: &str, e: pest::error::Error<Rule>) -> Diagnostic {
    let pos = match e.location {
        pest::error::InputLocation::Pos(p) => p,
        pest::error::InputLocation::Span((s, _)) => s,
    };
    let end = text[pos.min(text.len())..]
        .char_indices()
        .nth(1)
        .map(|(i, _)| pos + i)
        .unwrap_or(text.len());
    let found = text[pos.min(text.len())..].chars().next();
    let message = match found {
        Some(c) if c.is_control() => format!("unexpected control character {:?}", c),
        Some(c) => format!("unexpected character `{c}`"),
        None => "unexpected end of file".to_string(),
    };
    Diagnostic::error(
        codes::SYNTAX,
        message,
        Label::new(Span::new(file, pos, end.max(pos)), "not valid here"),
    )
    .with_help("expected `(`, `)`, a name, a `:keyword`, a `?parameter` or a number")
}
