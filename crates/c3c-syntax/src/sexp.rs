//! The s-expression tree of a `.c3` file.
//!
//! `grammar/c3.pest` is the lexical and tree grammar, and [`parse`] runs the parser pest derives
//! from it. Two things happen outside the grammar: a bracket pre-pass ([`check_brackets`]) that
//! reports an unclosed `(` where it was opened and bounds the nesting depth (so that pest's
//! recursive descent, and every later pass, stays far from the stack limit), and the tree is
//! built by walking pest's flat token queue with an explicit stack (no `Pair` per node).
//! When pest stops, the diagnostic is worded from the character at the offset where it stopped
//! ([`syntax_error`]). The unit tests keep a hand-written scanner of the same grammar as an
//! independent oracle: both must build the same trees and stop at the same offsets.

use super::{FileId, Span};
use crate::diagnostics::{codes, Diagnostic, Label};
use pest::Parser as _;
use std::collections::HashSet;
use std::sync::Arc;

/// The parser pest derives from the grammar.
#[derive(pest_derive::Parser)]
#[grammar = "../../../grammar/c3.pest"]
struct Grammar;

/// Deepest list nesting accepted. Real files nest less than 10 levels; the limit keeps the
/// recursive parser and every later pass far from the stack limit.
pub const MAX_DEPTH: usize = 64;

/// Names are shared: every occurrence of a name in a text is one [`Arc<str>`] (see [`Names`]),
/// and the AST keeps them as they are.
#[derive(Clone, Debug, PartialEq)]
pub enum SexpKind {
    List(Vec<Sexp>),
    /// A plain name: `move`, `ground`, `none`, `and`.
    Symbol(Arc<str>),
    /// `:parameters` (stored without the colon).
    Keyword(Arc<str>),
    /// `?p` (stored without the question mark).
    Variable(Arc<str>),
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
pub fn parse(file: FileId, text: &str) -> Result<Vec<Sexp>, Box<Diagnostic>> {
    check_brackets(file, text)?;
    tree(file, text).map_err(|at| Box::new(syntax_error(file, text, at)))
}

/// The names read from one text, each held once: a name written many times is one allocation,
/// shared by the trees and the AST. The set prunes itself: when it has doubled since the last
/// time, the names no longer held by anything but the set are dropped (so that the names of
/// the sections already read and freed do not accumulate).
#[derive(Default)]
struct Names {
    set: HashSet<Arc<str>>,
    /// The size of the set at which it is pruned next.
    prune_at: usize,
}

impl Names {
    /// Below this size the set is never pruned.
    const MIN_PRUNE: usize = 4096;

    /// The shared name `s`.
    fn get(&mut self, s: &str) -> Arc<str> {
        if let Some(n) = self.set.get(s) {
            return Arc::clone(n);
        }
        if self.set.len() >= self.prune_at {
            self.set.retain(|n| Arc::strong_count(n) > 1);
            self.prune_at = (2 * self.set.len()).max(Self::MIN_PRUNE);
        }
        let n: Arc<str> = Arc::from(s);
        self.set.insert(Arc::clone(&n));
        n
    }
}

/// Bytes of text pest reads at a time (see [`Stream`]).
pub const PIECE: usize = 256 * 1024;

/// The tree of `file = SOI ~ form* ~ EOI`, or the byte offset where no form can start.
fn tree(file: FileId, text: &str) -> Result<Vec<Sexp>, usize> {
    tree_in_pieces(file, text, PIECE)
}

/// [`tree`] from pieces of about `len` bytes.
fn tree_in_pieces(file: FileId, text: &str, len: usize) -> Result<Vec<Sexp>, usize> {
    let mut s = Stream::new(file, text, len, false);
    while s.step() {}
    s.end()?;
    Ok(s.top)
}

/// The end of the piece that starts at `start` (at a bracket outside a comment, or at 0): the
/// first bracket outside a comment at or after `start + len`, else the end of the text.
fn piece_end(text: &str, start: usize, len: usize) -> usize {
    let b = text.as_bytes();
    let mut in_comment = false;
    for (i, c) in b.iter().enumerate().skip(start) {
        if in_comment {
            in_comment = *c != b'\n';
            continue;
        }
        match c {
            b';' => in_comment = true,
            b'(' | b')' if i >= start + len && i > start => return i,
            _ => {}
        }
    }
    b.len()
}

/// A file read one piece at a time: pest's `piece` rule runs on slices of about `len` bytes
/// cut before a bracket (so that pest's token queue, which holds every token of a parse until
/// the parse ends, stays the size of a slice), and the tree is built from their tokens with an
/// explicit stack. Reading a whole tree ([`parse`]) keeps every form; [`Sections`] hands out
/// the items of the first form one at a time as they are complete, so that a large file is
/// never held as one tree.
struct Stream<'t> {
    file: FileId,
    text: &'t str,
    len: usize,
    /// Where the next piece starts (the text's length once read).
    from: usize,
    /// The lists still open: where each opened and where its items start in `items`.
    open: Vec<(usize, usize)>,
    /// The items so far of the lists still open, outermost first: a list's items are moved
    /// out of it into a vector of their exact number when it closes (no spare capacity).
    items: Vec<Sexp>,
    /// The top-level forms complete (with `sections`, the first one without the items handed
    /// out, and the others without their items).
    top: Vec<Sexp>,
    /// With `sections`: the items of the first form after its first two, complete and not yet
    /// handed out.
    ready: std::collections::VecDeque<Sexp>,
    /// Items the first form has had so far.
    first_items: usize,
    sections: bool,
    /// Where no form can start, once found.
    error: Option<usize>,
    names: Names,
}

impl<'t> Stream<'t> {
    fn new(file: FileId, text: &'t str, len: usize, sections: bool) -> Stream<'t> {
        Stream {
            file,
            text,
            len: len.max(1),
            from: 0,
            open: vec![],
            items: vec![],
            top: vec![],
            ready: Default::default(),
            first_items: 0,
            sections,
            error: None,
            names: Names::default(),
        }
    }

    /// Whether the text is read to its end (or to an error).
    fn done(&self) -> bool {
        self.error.is_some() || self.from >= self.text.len()
    }

    /// Places a complete form in the list that holds it.
    fn place(&mut self, form: Sexp) {
        let depth = self.open.len();
        if depth == 0 {
            let form = if self.top.is_empty() || !self.sections {
                form
            } else {
                // After the first form only the spans are read.
                Sexp {
                    kind: match form.kind {
                        SexpKind::List(_) => SexpKind::List(vec![]),
                        other => other,
                    },
                    span: form.span,
                }
            };
            self.top.push(form);
            return;
        }
        if depth == 1 && self.top.is_empty() {
            self.first_items += 1;
            if self.sections && self.first_items > 2 {
                self.ready.push_back(form);
                return;
            }
        }
        self.items.push(form);
    }

    /// Reads the next piece; false once there is nothing more to read.
    fn step(&mut self) -> bool {
        use pest::Token;
        if self.done() {
            return false;
        }
        let (from, text) = (self.from, self.text);
        let to = piece_end(text, from, self.len);
        let piece = &text[from..to];
        self.from = to;
        let pairs = match Grammar::parse(Rule::piece, piece) {
            Ok(p) => p,
            Err(e) => {
                self.error = Some(
                    from + match e.location {
                        pest::error::InputLocation::Pos(at) => at,
                        pest::error::InputLocation::Span((at, _)) => at,
                    },
                );
                return false;
            }
        };
        let mut atom_start = 0;
        for token in pairs.tokens() {
            match token {
                Token::Start {
                    rule: Rule::open,
                    pos,
                } => self.open.push((from + pos.pos(), self.items.len())),
                Token::Start { pos, .. } => atom_start = pos.pos(),
                Token::End { rule, pos } => {
                    let (start, end) = (atom_start, pos.pos());
                    let kind = match rule {
                        Rule::close => {
                            // A `)` that closes nothing (only without the pre-pass).
                            let Some((at, first)) = self.open.pop() else {
                                self.error = Some(from + start);
                                return false;
                            };
                            let list: Vec<Sexp> = self.items.drain(first..).collect();
                            self.place(Sexp {
                                kind: SexpKind::List(list),
                                span: Span::new(self.file, at, from + end),
                            });
                            continue;
                        }
                        Rule::number => {
                            SexpKind::Number(piece[start..end].parse().unwrap_or(f64::NAN))
                        }
                        Rule::keyword => SexpKind::Keyword(self.names.get(&piece[start + 1..end])),
                        Rule::variable => {
                            SexpKind::Variable(self.names.get(&piece[start + 1..end]))
                        }
                        Rule::symbol => SexpKind::Symbol(self.names.get(&piece[start..end])),
                        _ => continue,
                    };
                    self.place(Sexp {
                        kind,
                        span: Span::new(self.file, from + start, from + end),
                    });
                }
            }
        }
        true
    }

    /// Once read: the offset where no form can start, if there is one. A list still open
    /// (only without the pre-pass) is an error at the end of the text, like the grammar's.
    fn end(&self) -> Result<(), usize> {
        match self.error {
            Some(at) => Err(at),
            None if !self.open.is_empty() => Err(self.text.len()),
            None => Ok(()),
        }
    }
}

/// A file read for [`crate::reader`]: the head of the first form, then the items after it
/// one at a time, then the other forms' spans (or the syntax error). Only the item being read
/// and the piece of text around it are held as trees.
pub struct Sections<'t> {
    stream: Stream<'t>,
}

impl<'t> Sections<'t> {
    /// Checks the brackets (their errors are the file's only diagnostic) and starts reading.
    pub fn new(file: FileId, text: &'t str) -> Result<Sections<'t>, Box<Diagnostic>> {
        check_brackets(file, text)?;
        Ok(Sections {
            stream: Stream::new(file, text, PIECE, true),
        })
    }

    /// The first form: complete, or a list with its first two items (`define` and the header)
    /// and, while it is still open, an empty span at its start. `None` for no form (or an
    /// error before one).
    pub fn head(&mut self) -> Option<Sexp> {
        loop {
            let s = &self.stream;
            if let Some(first) = s.top.first() {
                return Some(first.clone());
            }
            if let (Some((at, first)), true) = (s.open.first(), s.first_items >= 2) {
                // Its items so far: those before the next list still open.
                let end = s.open.get(1).map_or(s.items.len(), |o| o.1);
                return Some(Sexp {
                    kind: SexpKind::List(s.items[*first..end].to_vec()),
                    span: Span::new(s.file, *at, *at),
                });
            }
            if !self.stream.step() {
                return None;
            }
        }
    }

    /// The next item of the first form after its first two, when there is one.
    pub fn next_item(&mut self) -> Option<Sexp> {
        loop {
            if let Some(item) = self.stream.ready.pop_front() {
                return Some(item);
            }
            if !self.stream.top.is_empty() || !self.stream.step() {
                return None;
            }
        }
    }

    /// Reads the rest: the span of the first form and those of the forms after it, or the
    /// syntax error that stopped the reading (then the file's only diagnostic).
    pub fn finish(mut self) -> Result<(Option<Span>, Vec<Span>), Box<Diagnostic>> {
        while self.stream.step() {
            self.stream.ready.clear();
        }
        let s = self.stream;
        s.end()
            .map_err(|at| Box::new(syntax_error(s.file, s.text, at)))?;
        let mut spans = s.top.iter().map(|f| f.span);
        Ok((spans.next(), spans.collect()))
    }
}

/// `name_char` of the grammar.
fn name_char(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b"_-+*/<>=!.".contains(&b)
}

/// The diagnostic for a place where no form can start.
fn syntax_error(file: FileId, text: &str, at: usize) -> Diagnostic {
    let b = text.as_bytes();
    let Some(c) = text.get(at..).and_then(|r| r.chars().next()) else {
        return Diagnostic::error(
            codes::SYNTAX,
            "unexpected end of file",
            Label::new(
                Span::new(file, text.len(), text.len()),
                "the file ends here",
            ),
        );
    };
    let one = Span::new(file, at, at + c.len_utf8());
    let looks_numeric = c.is_ascii_digit()
        || (matches!(c, '+' | '-' | '.')
            && b.get(at + 1)
                .is_some_and(|n| n.is_ascii_digit() || *n == b'.'));
    if looks_numeric {
        // A digit starts it, so it is no name, and something after the digits makes it no number.
        let end = at
            + 1
            + b[at + 1..]
                .iter()
                .take_while(|x| name_char(**x) || x.is_ascii_digit())
                .count();
        let token = &text[at..end];
        return Diagnostic::error(
            codes::SYNTAX,
            format!("`{token}` is neither a number nor a name"),
            Label::new(Span::new(file, at, end), "not a number or a name"),
        )
        .with_help(
            "numbers are written `3`, `-0.5` or `1e-3`; names start with a letter or one of `_ - + * / < > = !`",
        );
    }
    if c == ':' || c == '?' {
        let what = if c == ':' { "keyword" } else { "parameter" };
        return Diagnostic::error(
            codes::SYNTAX,
            format!("`{c}` must be followed by a {what} name"),
            Label::new(one, "expected a name right after this"),
        )
        .with_help(if c == ':' {
            "e.g. `:parameters`"
        } else {
            "e.g. `?robot`"
        });
    }
    let message = if c.is_control() {
        format!("unexpected control character {c:?}")
    } else {
        format!("unexpected character `{c}`")
    };
    Diagnostic::error(codes::SYNTAX, message, Label::new(one, "not valid here"))
        .with_help("expected `(`, `)`, a name, a `:keyword`, a `?parameter` or a number")
}

/// Bracket balance and nesting depth, checked before the grammar so that the errors can name the
/// bracket that was opened and never closed, and so that deep nesting cannot overflow the stack.
fn check_brackets(file: FileId, text: &str) -> Result<(), Box<Diagnostic>> {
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
                    return Err(Box::new(
                        Diagnostic::error(
                            codes::NESTING_TOO_DEEP,
                            format!("lists nest more than {MAX_DEPTH} levels deep"),
                            Label::new(Span::new(file, i, i + 1), "this list is too deeply nested"),
                        )
                        .with_help(
                            "C3 files need only a few levels of nesting; check for runaway parentheses",
                        ),
                    ));
                }
            }
            b')' => {
                let Some(_) = stack.pop() else {
                    return Err(Box::new(Diagnostic::error(
                        codes::UNBALANCED,
                        "unexpected `)` with no matching `(`",
                        Label::new(Span::new(file, i, i + 1), "this `)` closes nothing"),
                    )));
                };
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
        return Err(Box::new(d.with_help("add the missing `)`")));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The oracle: a hand-written scanner of the same grammar, independent of pest.
    mod oracle {
        use super::super::{name_char, FileId, Sexp, SexpKind, Span};

        /// `name_start` of the grammar.
        fn name_start(b: u8) -> bool {
            b.is_ascii_alphabetic() || b"_-+*/<>=!".contains(&b)
        }

        fn digits(b: &[u8], from: usize) -> usize {
            b.get(from..)
                .map(|r| r.iter().take_while(|c| c.is_ascii_digit()).count())
                .unwrap_or(0)
        }

        /// The end of the `number` that starts at `i`, if one does (PEG semantics: each optional part
        /// is taken greedily, and the whole fails if a name character follows).
        fn number_end(b: &[u8], i: usize) -> Option<usize> {
            let mut j = i;
            if matches!(b.get(j), Some(b'+' | b'-')) {
                j += 1;
            }
            let d = digits(b, j);
            if d > 0 {
                j += d;
                if b.get(j) == Some(&b'.') {
                    j += 1 + digits(b, j + 1);
                }
            } else if b.get(j) == Some(&b'.') && digits(b, j + 1) > 0 {
                j += 1 + digits(b, j + 1);
            } else {
                return None;
            }
            if matches!(b.get(j), Some(b'e' | b'E')) {
                let mut k = j + 1;
                if matches!(b.get(k), Some(b'+' | b'-')) {
                    k += 1;
                }
                let d = digits(b, k);
                if d > 0 {
                    j = k + d;
                }
            }
            match b.get(j) {
                Some(c) if name_char(*c) => None,
                _ => Some(j),
            }
        }

        /// The end of the name characters from `i`.
        fn name_end(b: &[u8], i: usize) -> usize {
            i + b[i..].iter().take_while(|c| name_char(**c)).count()
        }

        /// The tree of `file = SOI ~ form* ~ EOI`, or the byte offset where no form can start.
        /// Iterative, so that nesting depth cannot exhaust the stack.
        pub fn scan(file: FileId, text: &str) -> Result<Vec<Sexp>, usize> {
            let b = text.as_bytes();
            let mut open: Vec<(usize, Vec<Sexp>)> = vec![];
            let mut items: Vec<Sexp> = vec![];
            let mut i = 0;
            loop {
                // WHITESPACE and COMMENT.
                while i < b.len() {
                    match b[i] {
                        b' ' | b'\t' | b'\r' | b'\n' => i += 1,
                        0xEF if b[i..].starts_with("\u{feff}".as_bytes()) => i += 3,
                        b';' => {
                            i += b[i..]
                                .iter()
                                .position(|c| *c == b'\n')
                                .unwrap_or(b.len() - i)
                        }
                        _ => break,
                    }
                }
                if i == b.len() {
                    break;
                }
                let start = i;
                let kind = match b[i] {
                    b'(' => {
                        open.push((i, std::mem::take(&mut items)));
                        i += 1;
                        continue;
                    }
                    b')' => {
                        let (at, outer) = open.pop().ok_or(i)?;
                        let list = std::mem::replace(&mut items, outer);
                        i += 1;
                        items.push(Sexp {
                            kind: SexpKind::List(list),
                            span: Span::new(file, at, i),
                        });
                        continue;
                    }
                    _ => {
                        if let Some(end) = number_end(b, i) {
                            i = end;
                            SexpKind::Number(text[start..i].parse().unwrap_or(f64::NAN))
                        } else if b[i] == b':' && b.get(i + 1).is_some_and(|c| name_char(*c)) {
                            i = name_end(b, i + 1);
                            SexpKind::Keyword(text[start + 1..i].into())
                        } else if b[i] == b'?' && b.get(i + 1).is_some_and(|c| name_char(*c)) {
                            i = name_end(b, i + 1);
                            SexpKind::Variable(text[start + 1..i].into())
                        } else if name_start(b[i]) {
                            i = name_end(b, i + 1);
                            SexpKind::Symbol(text[start..i].into())
                        } else {
                            return Err(i);
                        }
                    }
                };
                items.push(Sexp {
                    kind,
                    span: Span::new(file, start, i),
                });
            }
            match open.last() {
                Some(_) => Err(b.len()),
                None => Ok(items),
            }
        }
    }

    /// The pest parser and the oracle build the same tree, or (brackets balanced, so that the
    /// pre-pass lets the grammar run) stop at the same offset, from which the diagnostic is made.
    /// The whole file parsed by the tree grammar (`file`), walking pest's token queue.
    fn whole(file: FileId, text: &str) -> Result<Vec<Sexp>, usize> {
        let pairs = Grammar::parse(Rule::file, text).map_err(|e| match e.location {
            pest::error::InputLocation::Pos(at) => at,
            pest::error::InputLocation::Span((at, _)) => at,
        })?;
        use pest::Token;
        let mut items: Vec<Vec<Sexp>> = vec![vec![]];
        let mut opened: Vec<usize> = vec![];
        let mut atom_start = 0;
        for token in pairs.tokens() {
            match token {
                Token::Start {
                    rule: Rule::list,
                    pos,
                } => {
                    opened.push(pos.pos());
                    items.push(vec![]);
                }
                Token::Start { pos, .. } => atom_start = pos.pos(),
                Token::End { rule, pos } => {
                    let (start, end) = (atom_start, pos.pos());
                    let kind = match rule {
                        Rule::list => {
                            let (at, list) = (opened.pop().unwrap(), items.pop().unwrap());
                            items.last_mut().unwrap().push(Sexp {
                                kind: SexpKind::List(list),
                                span: Span::new(file, at, end),
                            });
                            continue;
                        }
                        Rule::number => {
                            SexpKind::Number(text[start..end].parse().unwrap_or(f64::NAN))
                        }
                        Rule::keyword => SexpKind::Keyword(text[start + 1..end].into()),
                        Rule::variable => SexpKind::Variable(text[start + 1..end].into()),
                        Rule::symbol => SexpKind::Symbol(text[start..end].into()),
                        _ => continue,
                    };
                    items.last_mut().unwrap().push(Sexp {
                        kind,
                        span: Span::new(file, start, end),
                    });
                }
            }
        }
        Ok(items.pop().unwrap_or_default())
    }

    /// The oracle, the tree grammar on the whole text, and the pieces (of the default size and
    /// of a few bytes, so that every bracket is a cut) build the same tree, or (brackets
    /// balanced, so that the pre-pass lets the grammar run) stop at the same offset.
    fn agree(text: &str) {
        let want = oracle::scan(0, text);
        let balanced = check_brackets(0, text).is_ok();
        let whole = whole(0, text);
        for (how, got) in [
            ("the tree grammar", whole),
            ("pieces", tree(0, text)),
            ("pieces of 1 byte", tree_in_pieces(0, text, 1)),
            ("pieces of 5 bytes", tree_in_pieces(0, text, 5)),
        ] {
            if balanced {
                assert_eq!(&want, &got, "{how} and the oracle differ on {text:?}");
            } else {
                assert_eq!(
                    want.as_ref().ok(),
                    got.as_ref().ok(),
                    "{how} and the oracle differ on {text:?}"
                );
            }
        }
    }

    #[test]
    fn pest_parser_agrees_with_the_oracle_on_tricky_tokens() {
        for text in [
            "",
            " ",
            "\u{feff}(a)",
            "; only a comment",
            "(a ; comment\n b)",
            "(a;c\r\n)",
            "a?b",
            "abc(def)",
            "1abc",
            "-1x",
            "-1",
            "+.5",
            "-.5",
            ".5",
            ".",
            "1.",
            "1.x",
            "1.5e3",
            "1e",
            "1e+",
            "1E-7",
            "1e5x",
            "-",
            "->",
            "+",
            "::a",
            ":a",
            ":",
            "?",
            "?a?b",
            "?-",
            ":-x",
            "a.b",
            "x.",
            "_",
            "!=",
            "<=",
            "(= (on ?r) ?s)",
            "((1 2) (3 4))",
            "(1 2 3)",
            "#",
            "(a #b)",
            "\"s\"",
            "{",
            "é",
            "(aé)",
            "a\u{1}",
            "(\u{a0})",
            "()",
            "(()())",
            ")",
            "(",
            "(a))",
            "((a)",
            "1 2",
            "3.",
            "0.0.0",
            "1..2",
            "--5",
            "+-5",
            "1e1e1",
            "(define (domain d))",
            "a\tb\r\nc",
            "a;b\nc",
            "1e999",
        ] {
            agree(text);
        }
    }

    #[test]
    fn pest_parser_agrees_with_the_oracle_on_the_repository_files() {
        // The repository root, two levels above this crate.
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let mut files = vec![];
        for dir in ["domains", "problems"] {
            for e in std::fs::read_dir(root.join(dir))
                .into_iter()
                .flatten()
                .flatten()
            {
                files.push(e.path());
            }
        }
        for case in std::fs::read_dir(root.join("tests/bad"))
            .into_iter()
            .flatten()
            .flatten()
        {
            for e in std::fs::read_dir(case.path())
                .into_iter()
                .flatten()
                .flatten()
            {
                files.push(e.path());
            }
        }
        assert!(files.len() > 10);
        for f in files {
            if let Ok(text) = std::fs::read_to_string(&f) {
                agree(&text);
            }
        }
    }

    #[test]
    fn pest_parser_agrees_with_the_oracle_on_random_inputs() {
        let alphabet: Vec<char> = "()  \n;:?-+.15eEaZ_x!=<#\t\r\u{feff}é\"".chars().collect();
        let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut accepted = 0;
        for _ in 0..30_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let len = (x % 16) as usize;
            let text: String = (0..len)
                .map(|k| alphabet[((x >> (k * 4 % 60)) as usize + k * 7) % alphabet.len()])
                .collect();
            agree(&text);
            accepted += usize::from(tree(0, &text).is_ok());
        }
        // Both kinds of input are well represented.
        assert!(
            (3_000..27_000).contains(&accepted),
            "{accepted} of 30000 accepted"
        );
    }

    #[test]
    fn deep_nesting_is_an_error_not_a_stack_overflow() {
        let text = "(".repeat(100_000) + &")".repeat(100_000);
        let e = parse(0, &text).unwrap_err();
        assert_eq!(e.code, codes::NESTING_TOO_DEEP);
    }

    #[test]
    fn a_name_is_one_allocation_and_the_names_no_longer_held_are_dropped() {
        let forms = parse(0, "(on ?b) (on ?c) (:on b)").unwrap();
        let names: Vec<&Arc<str>> = forms
            .iter()
            .flat_map(|f| f.as_list().unwrap_or_default())
            .filter_map(|s| match &s.kind {
                SexpKind::Symbol(n) | SexpKind::Keyword(n) | SexpKind::Variable(n) => Some(n),
                _ => None,
            })
            .collect();
        // `on` (symbol and keyword) and `b` (variable and symbol) are one name each.
        assert!(Arc::ptr_eq(names[0], names[2]) && Arc::ptr_eq(names[0], names[4]));
        assert!(Arc::ptr_eq(names[1], names[5]));
        let mut set = Names::default();
        let kept: Vec<Arc<str>> = (0..Names::MIN_PRUNE)
            .map(|i| set.get(&format!("n{i}")))
            .filter(|n| n.len() % 2 == 0)
            .collect();
        // The next new name prunes the set: only the names still held elsewhere stay.
        set.get("new");
        assert_eq!(set.set.len(), kept.len() + 1);
        assert!(Arc::ptr_eq(&set.get("n0"), &kept[0]));
        assert_eq!(set.prune_at, Names::MIN_PRUNE);
    }
}
