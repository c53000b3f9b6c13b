//! Byte spans into the source text and their conversion to lines and columns.

use std::fmt;

/// A half-open range `start..end` of byte offsets into the source text.
///
/// Every node of the AST carries the span of the text it was parsed from, so that later
/// stages (the translator to catplan rules) can point at the exact place of a construct.
///
/// # Invariants
///
/// `start <= end`; [`Span::new`] swaps the bounds if they come in the wrong order (the fields
/// are public, so [`Span::len`] saturates rather than trusting this).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Span {
    /// Offset of the first byte.
    pub start: usize,
    /// Offset one past the last byte.
    pub end: usize,
}

impl Span {
    /// Returns the span `start..end` (bounds swapped if `end < start`).
    pub fn new(start: usize, end: usize) -> Span {
        if end < start {
            Span { start: end, end: start }
        } else {
            Span { start, end }
        }
    }

    /// Returns the empty span at `offset`.
    pub fn empty(offset: usize) -> Span {
        Span { start: offset, end: offset }
    }

    /// Returns the smallest span that covers both `self` and `other`.
    pub fn to(self, other: Span) -> Span {
        Span { start: self.start.min(other.start), end: self.end.max(other.end) }
    }

    /// Returns the number of bytes covered.
    pub fn len(self) -> usize {
        self.end.saturating_sub(self.start)
    }

    /// Returns true if the span covers no bytes.
    pub fn is_empty(self) -> bool {
        self.start == self.end
    }

    /// Returns the text the span covers, or `None` if it is out of bounds or does not fall on
    /// character boundaries.
    pub fn slice(self, src: &str) -> Option<&str> {
        src.get(self.start..self.end)
    }
}

impl fmt::Display for Span {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}..{}", self.start, self.end)
    }
}

/// A 1-based line and column; the column counts characters (Unicode scalar values).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct LineCol {
    /// Line number, starting at 1.
    pub line: usize,
    /// Column number in characters, starting at 1.
    pub column: usize,
}

impl fmt::Display for LineCol {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "line {}, column {}", self.line, self.column)
    }
}

/// Converts byte offsets of one source text to lines and columns.
///
/// Building the index is linear in the text; each look-up is a binary search over the
/// line starts plus a scan of one line.
///
/// # Examples
///
/// ```
/// use catplan_pddl::{LineCol, LineIndex};
/// let index = LineIndex::new("(define\n  (domain d))");
/// assert_eq!(index.line_col(10), LineCol { line: 2, column: 3 });
/// ```
#[derive(Clone, Debug)]
pub struct LineIndex<'a> {
    src: &'a str,
    line_starts: Vec<usize>,
}

impl<'a> LineIndex<'a> {
    /// Indexes the line starts of `src`; a line ends after each `\n`.
    pub fn new(src: &'a str) -> LineIndex<'a> {
        let mut line_starts = vec![0];
        line_starts.extend(src.match_indices('\n').map(|(i, _)| i + 1));
        LineIndex { src, line_starts }
    }

    /// Returns the line and column of byte `offset`.
    ///
    /// An offset past the end maps to the position just after the last character; an offset
    /// inside a multi-byte character maps to that character.
    pub fn line_col(&self, offset: usize) -> LineCol {
        let offset = offset.min(self.src.len());
        let line_idx = match self.line_starts.binary_search(&offset) {
            Ok(i) => i,
            Err(i) => i - 1,
        };
        let line_start = self.line_starts[line_idx];
        let column =
            self.src[line_start..].char_indices().take_while(|&(i, c)| line_start + i + c.len_utf8() <= offset).count()
                + 1;
        LineCol { line: line_idx + 1, column }
    }

    /// Returns the number of lines (a text without a `\n` has one line).
    pub fn n_lines(&self) -> usize {
        self.line_starts.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_col_counts_characters_from_one() {
        let src = "ab\nçd\n";
        let index = LineIndex::new(src);
        assert_eq!(index.line_col(0), LineCol { line: 1, column: 1 });
        assert_eq!(index.line_col(2), LineCol { line: 1, column: 3 });
        assert_eq!(index.line_col(3), LineCol { line: 2, column: 1 });
        // `ç` is two bytes, so `d` is at byte 5 but column 2.
        assert_eq!(index.line_col(5), LineCol { line: 2, column: 2 });
        // Inside the two-byte character.
        assert_eq!(index.line_col(4), LineCol { line: 2, column: 1 });
        assert_eq!(index.line_col(7), LineCol { line: 3, column: 1 });
        assert_eq!(index.line_col(100), LineCol { line: 3, column: 1 });
        assert_eq!(index.n_lines(), 3);
    }

    #[test]
    fn span_new_orders_bounds() {
        assert_eq!(Span::new(5, 2), Span { start: 2, end: 5 });
        assert_eq!(Span::new(1, 3).to(Span::new(7, 9)), Span::new(1, 9));
    }
}
