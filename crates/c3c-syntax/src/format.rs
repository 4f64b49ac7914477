//! The formatter of `.c3` files (`c3c fmt`): one canonical layout over a lossless view of the
//! source.
//!
//! The s-expression tree of [`crate::sexp`] drops comments, so the formatter reads the text a
//! second time with its own small lexer that keeps them (atoms are copied byte for byte, so the
//! formatter never rewrites a number or a name). The layout rules (`docs/editors.md`):
//!
//! - a list that fits in [`WIDTH`] columns and holds no comment is printed on one line;
//! - otherwise it is broken: a list headed by a section keyword (`(:action move`, `(:world`) or
//!   by `define` keeps its head (and its name) on the first line and indents the rest by two
//!   columns, one keyword and its value per line; a list headed by another name (`and`,
//!   `assign`, `robot`) keeps its first argument on the first line and aligns the rest under it;
//!   a list of data (parameters, points, bindings) is filled up to the width, continuation lines
//!   aligned under its first element;
//! - comments stay where they were: a comment that ended a line still ends the same token's line
//!   (at its old column when that is still to the right of the text), a comment on its own line
//!   stays on its own line, indented with its neighbours (or aligned with the end-of-line comment
//!   it continues); at most one blank line is kept where the source had blank lines;
//! - the file ends with one newline, lines carry no trailing spaces.
//!
//! The result is checked before it is returned: it must parse to the same tree as the input
//! (every atom, every list, in order), so a formatting bug can never change what a file means.

use crate::diagnostics::{codes, Diagnostic};
use crate::sexp::{self, Sexp, SexpKind};
use crate::FileId;

/// The line width the formatter aims for.
pub const WIDTH: usize = 100;

/// Formats a whole file. A file that does not parse is returned as its parse diagnostic (the
/// formatter does not guess at broken text).
pub fn format(file: FileId, text: &str) -> Result<String, Box<Diagnostic>> {
    let before = sexp::parse(file, text)?;
    let items = lex_tree(text);
    let mut p = Printer::default();
    p.items(&items, 0, Mode::Top);
    let out = p.finish();
    let after = sexp::parse(file, &out).map_err(|_| internal(file))?;
    if !same_trees(&before, &after) {
        return Err(internal(file));
    }
    Ok(out)
}

fn internal(_file: FileId) -> Box<Diagnostic> {
    Box::new(Diagnostic::global(
        codes::SYNTAX,
        "internal error: the formatted text would not mean the same as the input; the file is left as it is (this is a bug in c3c fmt)",
    ))
}

/// Two trees with the same forms, ignoring spans.
pub fn same_trees(a: &[Sexp], b: &[Sexp]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| same_tree(x, y))
}

fn same_tree(a: &Sexp, b: &Sexp) -> bool {
    match (&a.kind, &b.kind) {
        (SexpKind::List(x), SexpKind::List(y)) => same_trees(x, y),
        (SexpKind::Number(x), SexpKind::Number(y)) => x.to_bits() == y.to_bits() || x == y,
        (x, y) => x == y,
    }
}

/// One element of the lossless tree.
#[derive(Debug)]
enum Item {
    Atom {
        text: String,
        blank_before: bool,
    },
    List {
        items: Vec<Item>,
        blank_before: bool,
    },
    /// `; ...` up to the end of its line; `trailing` when text came before it on its line;
    /// `column` is where it started (in characters).
    Comment {
        text: String,
        trailing: bool,
        column: usize,
        blank_before: bool,
    },
}

impl Item {
    fn blank_before(&self) -> bool {
        match self {
            Item::Atom { blank_before, .. }
            | Item::List { blank_before, .. }
            | Item::Comment { blank_before, .. } => *blank_before,
        }
    }
    fn is_comment(&self) -> bool {
        matches!(self, Item::Comment { .. })
    }
    fn atom(&self) -> Option<&str> {
        match self {
            Item::Atom { text, .. } => Some(text),
            _ => None,
        }
    }
    fn is_keyword(&self) -> bool {
        self.atom().is_some_and(|a| a.starts_with(':'))
    }
    /// A plain name (a symbol, not a keyword, variable or number).
    fn is_name(&self) -> bool {
        self.atom().is_some_and(|a| {
            let c = a.as_bytes()[0];
            c != b':'
                && c != b'?'
                && !c.is_ascii_digit()
                && !(a.len() > 1
                    && (c == b'-' || c == b'+' || c == b'.')
                    && a.as_bytes()[1].is_ascii_digit())
        })
    }
    /// The one-line form, unless a comment is inside.
    fn flat(&self) -> Option<String> {
        match self {
            Item::Atom { text, .. } => Some(text.clone()),
            Item::Comment { .. } => None,
            Item::List { items, .. } => {
                let mut s = String::from("(");
                for (i, it) in items.iter().enumerate() {
                    if i > 0 {
                        s.push(' ');
                    }
                    s.push_str(&it.flat()?);
                }
                s.push(')');
                Some(s)
            }
        }
    }
}

/// Reads `text` (already known to parse) into the lossless tree.
fn lex_tree(text: &str) -> Vec<Item> {
    let mut stack: Vec<Vec<Item>> = vec![vec![]];
    let mut blank_pending = false;
    // Whether something other than whitespace came before on the current line, and the column.
    let mut line_has_text = false;
    let mut newlines_since_token = 0usize;
    let mut column = 0usize;
    let mut chars = text.char_indices().peekable();
    while let Some(&(i, c)) = chars.peek() {
        match c {
            '\n' => {
                chars.next();
                newlines_since_token += 1;
                if newlines_since_token >= 2 {
                    blank_pending = true;
                }
                line_has_text = false;
                column = 0;
            }
            c if c.is_whitespace() || c == '\u{feff}' => {
                chars.next();
                column += 1;
            }
            ';' => {
                let end = text[i..].find('\n').map_or(text.len(), |n| i + n);
                let body = text[i..end].trim_end().to_string();
                let item = Item::Comment {
                    text: body,
                    trailing: line_has_text,
                    column,
                    blank_before: std::mem::take(&mut blank_pending),
                };
                if let Some(top) = stack.last_mut() {
                    top.push(item);
                }
                while chars.peek().is_some_and(|&(j, _)| j < end) {
                    chars.next();
                }
                line_has_text = true;
                newlines_since_token = 0;
            }
            '(' => {
                chars.next();
                column += 1;
                stack.push(vec![]);
                // The list's own blank flag is recorded when it closes; remember it here.
                if let Some(v) = stack.last_mut() {
                    v.push(marker(std::mem::take(&mut blank_pending)));
                }
                line_has_text = true;
                newlines_since_token = 0;
            }
            ')' => {
                chars.next();
                column += 1;
                if stack.len() > 1 {
                    let mut items = stack.pop().unwrap_or_default();
                    let blank = match items.first() {
                        Some(Item::Atom { text, blank_before }) if text.is_empty() => *blank_before,
                        _ => false,
                    };
                    if !items.is_empty() {
                        items.remove(0);
                    }
                    if let Some(top) = stack.last_mut() {
                        top.push(Item::List {
                            items,
                            blank_before: blank,
                        });
                    }
                }
                line_has_text = true;
                newlines_since_token = 0;
            }
            _ => {
                let mut end = i;
                while let Some(&(j, d)) = chars.peek() {
                    if d.is_whitespace() || d == '(' || d == ')' || d == ';' || d == '\u{feff}' {
                        break;
                    }
                    end = j + d.len_utf8();
                    column += 1;
                    chars.next();
                }
                if let Some(top) = stack.last_mut() {
                    top.push(Item::Atom {
                        text: text[i..end].to_string(),
                        blank_before: std::mem::take(&mut blank_pending),
                    });
                }
                line_has_text = true;
                newlines_since_token = 0;
            }
        }
    }
    stack.into_iter().next().unwrap_or_default()
}

/// The placeholder that carries an open list's blank-line flag until it closes (an empty atom
/// never comes out of the lexer otherwise).
fn marker(blank_before: bool) -> Item {
    Item::Atom {
        text: String::new(),
        blank_before,
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Mode {
    /// The top level of the file: one form per line.
    Top,
    /// A list headed by `define` or a keyword: head (and name) on the first line, the rest
    /// indented by two, one keyword and its value per line.
    Section,
    /// A list headed by another name: first argument on the first line, the rest aligned.
    Call,
    /// A list of data: filled up to the width.
    Fill,
}

#[derive(Default)]
struct Printer {
    out: String,
    /// Column of the end of `out` (characters since the last newline).
    col: usize,
    /// Whether the current line holds only indentation.
    line_empty: bool,
    /// A comment ended the current line: the next token must start a new line.
    must_break: bool,
}

impl Printer {
    fn finish(mut self) -> String {
        let mut s: String = self
            .out
            .lines()
            .map(|l| l.trim_end())
            .collect::<Vec<_>>()
            .join("\n");
        while s.ends_with('\n') {
            s.pop();
        }
        if !s.is_empty() {
            s.push('\n');
        }
        self.out = s;
        self.out
    }

    fn push(&mut self, s: &str) {
        self.out.push_str(s);
        self.col += s.chars().count();
        self.line_empty = false;
    }

    fn newline(&mut self, indent: usize, blank: bool) {
        if blank {
            self.out.push('\n');
        }
        self.out.push('\n');
        self.out.push_str(&" ".repeat(indent));
        self.col = indent;
        self.line_empty = true;
        self.must_break = false;
    }

    fn space(&mut self) {
        if !self.line_empty {
            self.push(" ");
        }
    }

    /// Prints `item` at the current position (not necessarily flat); `in_broken` when the list
    /// it is in was broken.
    fn item(&mut self, item: &Item, in_broken: bool) {
        match item {
            Item::Atom { text, .. } => self.push(text),
            Item::Comment { text, .. } => self.push(text),
            Item::List { items, .. } => {
                if let Some(flat) = item.flat() {
                    if self.col + flat.chars().count() <= WIDTH
                        && !(in_broken && is_conjunction(items))
                    {
                        self.push(&flat);
                        return;
                    }
                }
                self.list(items);
            }
        }
    }

    fn list(&mut self, items: &[Item]) {
        let open = self.col;
        self.push("(");
        let head = items.iter().position(|i| !i.is_comment());
        let mode = match head.map(|h| &items[h]) {
            Some(h) if h.is_keyword() => Mode::Section,
            Some(h) if h.atom() == Some("define") => Mode::Section,
            Some(h) if h.is_name() => Mode::Call,
            _ => Mode::Fill,
        };
        let indent = match mode {
            Mode::Section => open + 2,
            Mode::Fill | Mode::Top => open + 1,
            Mode::Call => {
                let h = head.map_or(0, |h| items[h].atom().map_or(0, |a| a.chars().count()));
                // The first argument's column, unless it is a list that would not fit there.
                let at = open + 2 + h;
                if at + 20 > WIDTH {
                    open + 2
                } else {
                    at
                }
            }
        };
        self.items(items, indent, mode);
        if self.must_break {
            self.newline(indent, false);
        }
        self.push(")");
    }

    /// Prints the elements of a list (or of the file) whose continuation lines start at `indent`.
    fn items(&mut self, items: &[Item], indent: usize, mode: Mode) {
        // Index of the first element of the current line within `items`, and what it holds.
        let mut line_start: Option<usize> = None;
        let mut line_keyword = false;
        // The column of the end-of-line comment that an own-line comment may continue.
        // (its column in the source, its column now).
        let mut continued: Option<(usize, usize)> = None;
        let mut seen = 0usize; // non-comment elements so far
        let align = match mode {
            Mode::Section | Mode::Call => keyword_column(items, indent),
            _ => None,
        };
        for (i, it) in items.iter().enumerate() {
            let prev = i.checked_sub(1).map(|p| &items[p]);
            if let Item::Comment {
                text,
                trailing,
                column,
                blank_before,
            } = it
            {
                if *trailing && !self.line_empty && !self.must_break {
                    let at = if *column > self.col {
                        *column
                    } else {
                        self.col + 1
                    };
                    let pad = at - self.col;
                    self.push(&" ".repeat(pad));
                    self.push(text);
                    continued = Some((*column, at));
                } else {
                    let at = match continued {
                        Some((from, c)) if !*blank_before && from == *column && c <= WIDTH => c,
                        _ => indent,
                    };
                    if self.out.is_empty() {
                        self.out.push_str(&" ".repeat(at));
                        self.col = at;
                    } else if !self.line_empty || self.must_break {
                        self.newline(at, *blank_before);
                    } else if at != self.col {
                        self.out.truncate(self.out.len() - self.col);
                        self.out.push_str(&" ".repeat(at));
                        self.col = at;
                    }
                    self.push(text);
                    continued = continued.filter(|&(from, _)| !*blank_before && from == *column);
                }
                self.must_break = true;
                line_start = Some(i);
                line_keyword = false;
                continue;
            }
            continued = None;
            let first_line = seen == 0 || (seen == 1 && mode != Mode::Top);
            let flat_len = it.flat().map(|f| f.chars().count());
            let fits = flat_len.is_some_and(|n| self.col + 1 + n <= WIDTH);
            let start_line = if self.out.is_empty() {
                false
            } else if self.must_break || it.blank_before() {
                true
            } else {
                match mode {
                    Mode::Top => true,
                    Mode::Fill => {
                        let unit_start =
                            prev.is_none_or(|p| p.atom() != Some("-")) && it.atom() != Some("-");
                        unit_start
                            && !self.line_empty
                            && seen > 0
                            && unit_width(items, i).is_none_or(|n| self.col + 1 + n > WIDTH)
                    }
                    Mode::Section | Mode::Call => {
                        if seen == 0 {
                            false
                        } else if first_line {
                            // The name after a section keyword or `define`'s `(domain x)` stays;
                            // a section's first list (`(:world (surface ...`) does not.
                            mode == Mode::Section
                                && !(it.atom().is_some() || items_head_is_define(items))
                        } else {
                            let after_key =
                                prev.is_some_and(|p| p.is_keyword() || p.atom() == Some("-"));
                            let line_list_first =
                                line_start.is_some_and(|s| matches!(items[s], Item::List { .. }));
                            if it.is_keyword() && mode == Mode::Call {
                                // `:on ground :z 1` in a world entry: filled in pairs.
                                let pair = unit_width(items, i).and_then(|k| {
                                    let v = items
                                        .get(i + 1)
                                        .filter(|v| !v.is_keyword() && !v.is_comment());
                                    Some(
                                        k + v.map_or(Some(0), |v| {
                                            v.flat().map(|f| f.chars().count() + 1)
                                        })?,
                                    )
                                });
                                pair.is_none_or(|n| self.col + 1 + n > WIDTH)
                            } else if it.is_keyword() {
                                !line_list_first || line_keyword
                            } else if matches!(it, Item::List { .. }) {
                                !after_key
                            } else {
                                !fits && !after_key
                            }
                        }
                    }
                }
            };
            if start_line {
                let blank = it.blank_before() && !self.out.is_empty();
                if seen == 0 && mode == Mode::Top && !self.line_empty {
                    self.newline(0, blank);
                } else {
                    self.newline(if mode == Mode::Top { 0 } else { indent }, blank);
                }
                line_start = Some(i);
                line_keyword = false;
            } else if !self.out.is_empty() && !self.out.ends_with('(') {
                self.space();
            }
            if line_start.is_none() {
                line_start = Some(i);
            }
            if it.is_keyword() && line_start != Some(i) {
                if let (false, Some(c), Some(Item::List { .. })) =
                    (line_keyword, align, line_start.map(|s| &items[s]))
                {
                    if c > self.col {
                        self.push(&" ".repeat(c - self.col));
                    }
                }
                line_keyword = true;
            }
            self.item(it, mode != Mode::Top);
            seen += 1;
        }
    }
}

/// `(and A B ...)` or `(or A B ...)` with at least two list arguments: one per line when the
/// list holding it is broken (as in an action's `:requirement` and `:effect`).
fn is_conjunction(items: &[Item]) -> bool {
    matches!(items.first().and_then(Item::atom), Some("and" | "or"))
        && items
            .iter()
            .filter(|i| matches!(i, Item::List { .. }))
            .count()
            >= 2
}

/// The width of the unit of a fill list starting at `i`: a parameter with its `- type`, or one
/// element.
fn unit_width(items: &[Item], i: usize) -> Option<usize> {
    let mut w = items[i].flat()?.chars().count();
    let mut j = i + 1;
    while j + 1 < items.len() && items[j].atom() == Some("-") {
        w += 1 + 1 + 1 + items[j + 1].flat()?.chars().count();
        j += 2;
    }
    Some(w)
}

/// The column at which the keywords of declaration lines (`(pose ?b - robot) - pose :world
/// pose`) are aligned, when at least two such lines have one: one past the widest text before
/// the keyword.
fn keyword_column(items: &[Item], indent: usize) -> Option<usize> {
    let mut widest = 0;
    let mut count = 0;
    let mut i = 0;
    while i < items.len() {
        let starts = matches!(items[i], Item::List { .. })
            && !(i > 0 && (items[i - 1].is_keyword() || items[i - 1].atom() == Some("-")));
        if !starts {
            i += 1;
            continue;
        }
        let mut w = items[i].flat()?.chars().count();
        let mut j = i + 1;
        while j < items.len() && !items[j].is_keyword() && !items[j].is_comment() {
            if matches!(items[j], Item::List { .. }) && items[j - 1].atom() != Some("-") {
                break;
            }
            w += 1 + items[j].flat()?.chars().count();
            j += 1;
        }
        if j < items.len() && items[j].is_keyword() {
            count += 1;
            widest = widest.max(w);
        }
        i = j.max(i + 1);
    }
    let col = indent + widest + 1;
    (count >= 2 && col + 20 <= WIDTH).then_some(col)
}

fn items_head_is_define(items: &[Item]) -> bool {
    items
        .iter()
        .find(|i| !i.is_comment())
        .is_some_and(|h| h.atom() == Some("define"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fmt(s: &str) -> String {
        format(0, s).unwrap_or_else(|d| panic!("{}", d.message))
    }

    #[test]
    fn short_lists_stay_on_one_line() {
        assert_eq!(
            fmt("(define   (domain d)\n\n   (:requirements :c3))"),
            "(define (domain d) (:requirements :c3))\n"
        );
    }

    #[test]
    fn comments_stay_where_they_were() {
        let src = "; head\n\n(define (domain d) ; the name\n  ; own line\n  (:requirements :c3))\n";
        let out = fmt(src);
        assert_eq!(
            out,
            "; head\n\n(define (domain d) ; the name\n  ; own line\n  (:requirements :c3))\n"
        );
        assert_eq!(fmt(&out), out);
    }

    #[test]
    fn a_comment_before_a_closing_bracket_keeps_it_on_the_next_line() {
        let out = fmt("(a b ; c\n)");
        assert_eq!(out, "(a b ; c\n   )\n");
        assert_eq!(fmt(&out), out);
    }

    #[test]
    fn long_conjunctions_align_under_the_first_argument() {
        let src = "(:action a :parameters (?r - robot) :requirement (and (= (on ?r) ground) (= (holding ?r) none) (reachable ?r ground (pose ?r) (pose ?r))) :effect (assign (pose ?r) (pose ?r)))";
        let out = fmt(src);
        assert_eq!(
            out,
            "(:action a\n  :parameters (?r - robot)\n  :requirement (and (= (on ?r) ground)\n                    (= (holding ?r) none)\n                    (reachable ?r ground (pose ?r) (pose ?r)))\n  :effect (assign (pose ?r) (pose ?r)))\n"
        );
        assert_eq!(fmt(&out), out);
    }

    #[test]
    fn broken_text_is_refused_with_its_parse_error() {
        let e = format(0, "(define (domain d)").map(|_| ()).unwrap_err();
        assert_eq!(e.code, codes::UNBALANCED);
    }
}
