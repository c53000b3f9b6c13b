//! Byte spans into source files, and the file table that turns them into line:column.
//!
//! Every AST node and every diagnostic label carries a [`Span`]; only the renderer and the
//! command line ever look a span up in a [`SourceMap`].

use std::ops::Range;

/// Identifies one source file in a [`SourceMap`].
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FileId(pub u32);

/// A half-open byte range `start..end` in one source file.
///
/// # Invariants
///
/// `start <= end`. Spans made by the lexer and parser also lie on UTF-8 character boundaries of
/// the text they were made from; the renderer copes with spans that do not.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct Span {
    /// The file the bytes belong to.
    pub file: FileId,
    /// Offset of the first byte.
    pub start: u32,
    /// Offset one past the last byte.
    pub end: u32,
}

impl Span {
    /// Returns the span of bytes `start..end` in `file` (the ends are swapped if reversed).
    pub fn new(file: FileId, start: usize, end: usize) -> Span {
        let (start, end) = if start <= end { (start, end) } else { (end, start) };
        Span { file, start: clamp_u32(start), end: clamp_u32(end) }
    }

    /// Returns the empty span at byte `offset`.
    pub fn point(file: FileId, offset: usize) -> Span {
        Span::new(file, offset, offset)
    }

    /// Returns the smallest span that covers both `self` and `other` (same file assumed).
    pub fn to(self, other: Span) -> Span {
        Span { file: self.file, start: self.start.min(other.start), end: self.end.max(other.end) }
    }

    /// Returns the byte range, for slicing the source text.
    pub fn range(self) -> Range<usize> {
        self.start as usize..self.end as usize
    }

    /// Returns the number of bytes covered.
    pub fn len(self) -> usize {
        (self.end - self.start) as usize
    }

    /// Returns true when the span covers no bytes.
    pub fn is_empty(self) -> bool {
        self.start == self.end
    }
}

fn clamp_u32(n: usize) -> u32 {
    u32::try_from(n).unwrap_or(u32::MAX)
}

/// A 1-based line and column; the column counts characters, not bytes.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct LineCol {
    /// Line number, starting at 1.
    pub line: usize,
    /// Column number in characters, starting at 1.
    pub col: usize,
}

/// One file in a [`SourceMap`]: its name, its text and where its lines start.
#[derive(Clone, Debug)]
pub struct SourceFile {
    name: String,
    text: String,
    line_starts: Vec<usize>,
}

impl SourceFile {
    fn new(name: String, text: String) -> SourceFile {
        let mut line_starts = vec![0];
        line_starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        SourceFile { name, text, line_starts }
    }

    /// Returns the name the file was added under (usually its path).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Returns the full text of the file.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// Returns the number of lines (a final line without a newline counts).
    pub fn line_count(&self) -> usize {
        self.line_starts.len()
    }

    /// Returns the 0-based index of the line holding byte `offset` (clamped to the text).
    pub fn line_index(&self, offset: usize) -> usize {
        let offset = offset.min(self.text.len());
        match self.line_starts.binary_search(&offset) {
            Ok(i) => i,
            Err(i) => i - 1,
        }
    }

    /// Returns the text of the 0-based line `index`, without its line ending.
    pub fn line_text(&self, index: usize) -> &str {
        let Some(&start) = self.line_starts.get(index) else { return "" };
        let end = self.line_starts.get(index + 1).map_or(self.text.len(), |&e| e - 1);
        self.text[start..end].strip_suffix('\r').unwrap_or(&self.text[start..end])
    }

    /// Returns the byte offset where the 0-based line `index` starts.
    pub fn line_start(&self, index: usize) -> usize {
        self.line_starts.get(index).copied().unwrap_or(self.text.len())
    }

    /// Returns the 1-based line and column of byte `offset`.
    ///
    /// An offset inside a multi-byte character counts as that character; an offset past the end
    /// is clamped to the end.
    pub fn line_col(&self, offset: usize) -> LineCol {
        let index = self.line_index(offset);
        let start = self.line_starts[index];
        let offset = offset.min(self.text.len()).max(start);
        let col = char_count_prefix(&self.text[start..], offset - start);
        LineCol { line: index + 1, col: col + 1 }
    }
}

/// Counts the characters that start before byte `len` of `s` (safe for any `len`).
pub(crate) fn char_count_prefix(s: &str, len: usize) -> usize {
    s.char_indices().take_while(|(i, _)| *i < len).count()
}

/// The table of source files of one run; hands out [`FileId`]s.
#[derive(Clone, Debug, Default)]
pub struct SourceMap {
    files: Vec<SourceFile>,
}

impl SourceMap {
    /// Returns an empty file table.
    pub fn new() -> SourceMap {
        SourceMap::default()
    }

    /// Adds a file and returns its id.
    pub fn add(&mut self, name: impl Into<String>, text: impl Into<String>) -> FileId {
        let id = FileId(clamp_u32(self.files.len()));
        self.files.push(SourceFile::new(name.into(), text.into()));
        id
    }

    /// Returns the file with id `file`, if it was added to this table.
    pub fn get(&self, file: FileId) -> Option<&SourceFile> {
        self.files.get(file.0 as usize)
    }

    /// Returns the 1-based line and column where `span` starts, if its file is known.
    pub fn line_col(&self, span: Span) -> Option<LineCol> {
        self.get(span.file).map(|f| f.line_col(span.start as usize))
    }

    /// Returns the source text that `span` covers, if its file is known and the span is valid.
    pub fn snippet(&self, span: Span) -> Option<&str> {
        self.get(span.file)?.text.get(span.range())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn map(text: &str) -> (SourceMap, FileId) {
        let mut m = SourceMap::new();
        let id = m.add("t.cat", text);
        (m, id)
    }

    #[test]
    fn line_col_is_one_based() {
        let (m, f) = map("ab\ncd\n");
        let lc = |o| m.line_col(Span::point(f, o)).unwrap();
        assert_eq!(lc(0), LineCol { line: 1, col: 1 });
        assert_eq!(lc(1), LineCol { line: 1, col: 2 });
        assert_eq!(lc(2), LineCol { line: 1, col: 3 });
        assert_eq!(lc(3), LineCol { line: 2, col: 1 });
        assert_eq!(lc(6), LineCol { line: 3, col: 1 });
        assert_eq!(lc(100), LineCol { line: 3, col: 1 });
    }

    #[test]
    fn columns_count_characters() {
        let (m, f) = map("é x");
        assert_eq!(m.line_col(Span::point(f, 3)).unwrap().col, 3);
        // An offset inside `é` counts as the `é` itself.
        assert_eq!(m.line_col(Span::point(f, 1)).unwrap().col, 2);
    }

    #[test]
    fn line_text_strips_endings() {
        let (m, f) = map("one\r\ntwo");
        let file = m.get(f).unwrap();
        assert_eq!(file.line_text(0), "one");
        assert_eq!(file.line_text(1), "two");
        assert_eq!(file.line_text(9), "");
        assert_eq!(file.line_count(), 2);
    }

    #[test]
    fn span_join_and_new_order() {
        let f = FileId(0);
        let s = Span::new(f, 5, 2);
        assert_eq!((s.start, s.end), (2, 5));
        assert_eq!(s.to(Span::new(f, 7, 9)).range(), 2..9);
        assert!(Span::point(f, 3).is_empty());
        assert_eq!(s.len(), 3);
    }

    #[test]
    fn snippet_rejects_bad_spans() {
        let (m, f) = map("é");
        assert_eq!(m.snippet(Span::new(f, 0, 2)), Some("é"));
        assert_eq!(m.snippet(Span::new(f, 0, 1)), None);
        assert_eq!(m.snippet(Span::new(FileId(7), 0, 1)), None);
    }
}
