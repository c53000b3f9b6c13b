//! The errors of PDDL import and export: a message at a place in the domain or problem text,
//! rendered as `file:line:col: message` with the source line and a caret.

use catplan_pddl::{LineIndex, ParseError, Span};
use std::fmt;

/// Which of the two input files an error is in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PddlFile {
    /// The domain file.
    Domain,
    /// The problem file.
    Problem,
    /// A plan file.
    Plan,
}

impl fmt::Display for PddlFile {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            PddlFile::Domain => "domain",
            PddlFile::Problem => "problem",
            PddlFile::Plan => "plan",
        })
    }
}

/// What kind of mistake a [`PddlError`] reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum PddlErrorKind {
    /// The text does not parse as PDDL.
    Syntax,
    /// A construct catplan does not translate (`forall` effects, nested conditional effects,
    /// universal quantifiers, disjunction,
    /// numeric fluents, derived predicates, durative actions, ...).
    Unsupported,
    /// A name that is not declared (type, predicate, object, variable).
    Undeclared,
    /// A name declared twice.
    Duplicate,
    /// An argument whose type does not fit, or a predicate given the wrong number of arguments.
    Type,
    /// The translation would be larger than its limits (too many rule variants).
    TooLarge,
    /// A catplan problem that has no classical PDDL reading (export only).
    NotClassical,
    /// A plan step that does not apply, or a plan that does not reach the goal.
    InvalidPlan,
}

/// An error of PDDL import (or export), at a place in one of the two files.
///
/// # Invariants
/// `line` and `column` are the 1-based position of `span.start` in the file `file` (column in
/// characters), as [`LineIndex::line_col`] computes it; both are 0 when there is no place
/// (export errors, which are about catplan values).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub struct PddlError {
    /// What kind of mistake this is.
    pub kind: PddlErrorKind,
    /// The file it is in.
    pub file: PddlFile,
    /// What is wrong, without the position; no final period.
    pub message: String,
    /// Where it is.
    pub span: Span,
    /// 1-based line of `span.start` (0 when there is no place).
    pub line: usize,
    /// 1-based column in characters of `span.start` (0 when there is no place).
    pub column: usize,
}

impl fmt::Display for PddlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line == 0 {
            write!(f, "{}", self.message)
        } else {
            write!(f, "{} file, line {}, column {}: {}", self.file, self.line, self.column, self.message)
        }
    }
}

impl PddlError {
    /// An error at `span` of the text `src` of `file`.
    pub(crate) fn at(kind: PddlErrorKind, file: PddlFile, src: &str, span: Span, message: impl Into<String>) -> Self {
        let at = LineIndex::new(src).line_col(span.start);
        PddlError { kind, file, message: message.into(), span, line: at.line, column: at.column }
    }

    /// An error with no place in the PDDL text.
    pub(crate) fn unplaced(kind: PddlErrorKind, file: PddlFile, message: impl Into<String>) -> Self {
        PddlError { kind, file, message: message.into(), span: Span::default(), line: 0, column: 0 }
    }

    /// A syntax error of the parser.
    pub(crate) fn syntax(file: PddlFile, e: ParseError) -> Self {
        PddlError {
            kind: PddlErrorKind::Syntax,
            file,
            message: e.message,
            span: e.span,
            line: e.line,
            column: e.column,
        }
    }

    /// Renders the error as `file:line:col: message`, then the source line and a caret under
    /// the place (`^~~~` over the span's part of that line). `src` must be the text of the
    /// file the error is in ([`PddlError::file`]); `file_name` is how to call it.
    ///
    /// ```
    /// use catplan_io::pddl::load;
    /// let domain = "(define (domain d)\n  (:predicates (p)) (:functions (fuel))\n  (:action a :effect (when (p) (increase (fuel) 1))))";
    /// let problem = "(define (problem q) (:domain d) (:init) (:goal (p)))";
    /// let err = load(domain, problem).unwrap_err();
    /// let text = err.render("d.pddl", domain);
    /// assert!(text.starts_with("d.pddl:3:32: numeric effects (numeric fluents) are not supported"), "{text}");
    /// assert!(text.contains("\n  (:action a :effect (when (p) (increase (fuel) 1))))\n                               ^~~~~~~~~~~~~~~~~~~\n"), "{text}");
    /// ```
    pub fn render(&self, file_name: &str, src: &str) -> String {
        if self.line == 0 {
            return format!("{file_name}: {}\n", self.message);
        }
        let mut out = format!("{file_name}:{}:{}: {}\n", self.line, self.column, self.message);
        let start = self.span.start.min(src.len());
        let line_start = src[..start].rfind('\n').map_or(0, |i| i + 1);
        let line_end = src[start..].find('\n').map_or(src.len(), |i| start + i);
        let line = src[line_start..line_end].trim_end_matches('\r');
        out.push_str(line);
        out.push('\n');
        let lead: String = src[line_start..start].chars().map(|c| if c == '\t' { '\t' } else { ' ' }).collect();
        let end = self.span.end.clamp(start, line_end);
        let width = src.get(start..end).map_or(0, |s| s.chars().count()).max(1);
        out.push_str(&lead);
        out.push('^');
        for _ in 1..width {
            out.push('~');
        }
        out.push('\n');
        out
    }
}
