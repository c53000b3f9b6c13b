//! The one error type of this crate: a syntax error at a place in the source.

use crate::span::{LineIndex, Span};

/// What kind of mistake a [`ParseError`] reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ErrorKind {
    /// A character that cannot start or continue a token (a control character, a lone `?`).
    InvalidToken,
    /// A `(` that is never closed before the end of the input.
    Unclosed,
    /// A `)` with no `(` to close.
    UnmatchedClose,
    /// The input ended where more was expected.
    UnexpectedEnd,
    /// A token or list other than the one expected.
    Unexpected,
    /// A section or field given twice where only one is allowed.
    Duplicate,
    /// Lists nested deeper than the parser accepts.
    TooDeep,
}

/// A syntax error in a PDDL domain, problem or plan file.
///
/// The message says what was expected and what was found, e.g.
/// ``expected `)` to close `(:action` opened at line 3, column 2, found end of input``.
/// [`Display`](std::fmt::Display) prefixes it with the place: `line 9, column 1: ...`.
///
/// # Invariants
///
/// `line` and `column` are the 1-based position of `span.start` in the parsed text (column in
/// characters), as [`LineIndex::line_col`] computes it.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("line {line}, column {column}: {message}")]
pub struct ParseError {
    /// What kind of mistake this is.
    pub kind: ErrorKind,
    /// What was expected and what was found, without the position; no final period.
    pub message: String,
    /// Where the mistake is (may be empty, e.g. at the end of the input).
    pub span: Span,
    /// 1-based line of `span.start`.
    pub line: usize,
    /// 1-based column (in characters) of `span.start`.
    pub column: usize,
}

impl ParseError {
    /// Returns an error at `span` of the text that `index` was built from.
    pub fn new(kind: ErrorKind, message: impl Into<String>, span: Span, index: &LineIndex<'_>) -> ParseError {
        let at = index.line_col(span.start);
        ParseError { kind, message: message.into(), span, line: at.line, column: at.column }
    }
}
