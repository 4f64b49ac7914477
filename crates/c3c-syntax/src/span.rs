//! Spans and the source map: where each piece of text came from. Used by the diagnostics and
//! by every layer above; uses nothing of the syntax layer (so that `diagnostics` depends on
//! this module only, and the syntax layer on both).

use serde::Serialize;

/// Index of a file in a [`SourceMap`].
pub type FileId = usize;

/// A byte range in one source file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Default)]
pub struct Span {
    pub file: FileId,
    pub start: usize,
    pub end: usize,
}

impl Span {
    pub fn new(file: FileId, start: usize, end: usize) -> Span {
        Span { file, start, end }
    }
    /// The smallest span covering both.
    pub fn join(self, other: Span) -> Span {
        Span {
            file: self.file,
            start: self.start.min(other.start),
            end: self.end.max(other.end),
        }
    }
}

/// One loaded source file.
#[derive(Clone, Debug)]
pub struct SourceFile {
    pub name: String,
    pub text: String,
    /// Byte offsets of the starts of lines, computed on first use.
    line_starts: std::sync::OnceLock<Vec<usize>>,
}

impl SourceFile {
    pub fn new(name: impl Into<String>, text: impl Into<String>) -> SourceFile {
        SourceFile {
            name: name.into(),
            text: text.into(),
            line_starts: std::sync::OnceLock::new(),
        }
    }

    /// Byte offsets where lines start (the first is 0), so that finding the line of an offset
    /// is a binary search rather than a scan of the file.
    pub fn line_starts(&self) -> &[usize] {
        self.line_starts
            .get_or_init(|| newline_ends(self.text.as_bytes()))
    }

    /// 0-based line index of a byte offset.
    pub fn line_index(&self, offset: usize) -> usize {
        let starts = self.line_starts();
        match starts.binary_search(&offset) {
            Ok(i) => i,
            Err(i) => i - 1,
        }
    }
}

/// 0 and the offset after every `\n`. Eight bytes at a time, as this runs over whole files
/// (a 50 MB file must be quick even in an unoptimised build).
fn newline_ends(b: &[u8]) -> Vec<usize> {
    const ONES: u64 = 0x0101_0101_0101_0101;
    const HIGH: u64 = 0x8080_8080_8080_8080;
    const NL: u64 = 0x0a0a_0a0a_0a0a_0a0a;
    let mut out = vec![0];
    let mut i = 0;
    while i + 8 <= b.len() {
        let mut word = [0u8; 8];
        word.copy_from_slice(&b[i..i + 8]);
        let v = u64::from_le_bytes(word) ^ NL;
        // Some byte of `v` is zero, i.e. some byte of the word is a newline.
        if v.wrapping_sub(ONES) & !v & HIGH != 0 {
            for (k, c) in word.iter().enumerate() {
                if *c == b'\n' {
                    out.push(i + k + 1);
                }
            }
        }
        i += 8;
    }
    for (k, c) in b[i..].iter().enumerate() {
        if *c == b'\n' {
            out.push(i + k + 1);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn newline_ends_finds_every_line() {
        for text in [
            "",
            "\n",
            "a",
            "a\nb",
            "0123456\n",
            "01234567\n89\n\n",
            "\n\n\n\n\n\n\n\n\n",
        ] {
            let want: Vec<usize> = std::iter::once(0)
                .chain(text.match_indices('\n').map(|(i, _)| i + 1))
                .collect();
            assert_eq!(super::newline_ends(text.as_bytes()), want, "{text:?}");
        }
    }
}

/// All files of a compilation, so that diagnostics can show any span.
#[derive(Clone, Debug, Default)]
pub struct SourceMap {
    pub files: Vec<SourceFile>,
}

impl SourceMap {
    pub fn add(&mut self, name: impl Into<String>, text: impl Into<String>) -> FileId {
        self.files.push(SourceFile::new(name, text));
        self.files.len() - 1
    }

    pub fn file(&self, id: FileId) -> Option<&SourceFile> {
        self.files.get(id)
    }

    /// 1-based line and column (in characters) of a byte offset.
    pub fn line_col(&self, file: FileId, offset: usize) -> (usize, usize) {
        let Some(f) = self.files.get(file) else {
            return (1, 1);
        };
        let offset = offset.min(f.text.len());
        let line = f.line_index(offset);
        let line_start = f.line_starts()[line];
        let col = f
            .text
            .get(line_start..offset)
            .map(|s| s.chars().count())
            .unwrap_or(0)
            + 1;
        (line + 1, col)
    }

    /// `file:line:col` of the start of a span.
    pub fn location(&self, span: Span) -> String {
        let (l, c) = self.line_col(span.file, span.start);
        let name = self
            .files
            .get(span.file)
            .map(|f| f.name.as_str())
            .unwrap_or("<unknown>");
        format!("{name}:{l}:{c}")
    }
}

/// Applies `(start, end, replacement)` byte-range edits to `text`, from the end (so earlier
/// offsets stay valid); an edit outside the text or reversed is skipped.
pub fn splice(text: &str, mut edits: Vec<(usize, usize, String)>) -> String {
    edits.sort_by(|a, b| b.0.cmp(&a.0).then(b.1.cmp(&a.1)));
    let mut out = text.to_string();
    for (s, e, rep) in edits {
        if s <= e && e <= out.len() {
            out.replace_range(s..e, &rep);
        }
    }
    out
}
