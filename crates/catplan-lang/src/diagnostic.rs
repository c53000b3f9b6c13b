//! Diagnostics: what went wrong in a `.cat` file, where, and how to fix it.
//!
//! Every stage (lexer, parser, later the elaborator) reports through [`Diagnostic`], and
//! [`render`](crate::render::render) turns one into text. Codes are stable and documented in
//! `docs/diagnostics.md`; the constants in [`codes`] are the only place they are spelled.

use crate::span::Span;

/// How bad a diagnostic is.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Severity {
    /// The input is wrong; nothing downstream may trust the result.
    Error,
    /// The input is accepted but probably not what was meant.
    Warning,
}

impl Severity {
    /// Returns the lowercase word used when rendering (`error`, `warning`).
    pub fn as_str(self) -> &'static str {
        match self {
            Severity::Error => "error",
            Severity::Warning => "warning",
        }
    }
}

/// A span of source text with a short message shown under it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Label {
    /// The text the label points at.
    pub span: Span,
    /// The message printed next to the underline (may be empty).
    pub text: String,
}

impl Label {
    /// Returns a label on `span` reading `text`.
    pub fn new(span: Span, text: impl Into<String>) -> Label {
        Label { span, text: text.into() }
    }
}

/// One report about the input: a code, a message, labelled spans, help and notes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    /// Stable code such as `E0102`; see [`codes`].
    pub code: &'static str,
    /// Error or warning.
    pub severity: Severity,
    /// One line, lowercase, no final period: what is wrong.
    pub message: String,
    /// Where it is wrong.
    pub primary: Label,
    /// Related places (where a brace was opened, where a name was first declared).
    pub secondary: Vec<Label>,
    /// How to fix it, when there is an obvious fix.
    pub help: Option<String>,
    /// Background that explains the rule that was broken.
    pub notes: Vec<String>,
}

impl Diagnostic {
    /// Returns an error with the given code and message, labelled `label` at `span`.
    pub fn error(code: &'static str, message: impl Into<String>, span: Span, label: impl Into<String>) -> Diagnostic {
        Diagnostic {
            code,
            severity: Severity::Error,
            message: message.into(),
            primary: Label::new(span, label),
            secondary: Vec::new(),
            help: None,
            notes: Vec::new(),
        }
    }

    /// Returns a warning with the given code and message, labelled `label` at `span`.
    pub fn warning(code: &'static str, message: impl Into<String>, span: Span, label: impl Into<String>) -> Diagnostic {
        Diagnostic { severity: Severity::Warning, ..Diagnostic::error(code, message, span, label) }
    }

    /// Adds a secondary label.
    pub fn with_secondary(mut self, span: Span, text: impl Into<String>) -> Diagnostic {
        self.secondary.push(Label::new(span, text));
        self
    }

    /// Sets the help line.
    pub fn with_help(mut self, help: impl Into<String>) -> Diagnostic {
        self.help = Some(help.into());
        self
    }

    /// Adds a note.
    pub fn with_note(mut self, note: impl Into<String>) -> Diagnostic {
        self.notes.push(note.into());
        self
    }

    /// Returns true for errors (as opposed to warnings).
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
}

/// Returns true when any of `diagnostics` is an error.
pub fn has_errors(diagnostics: &[Diagnostic]) -> bool {
    diagnostics.iter().any(Diagnostic::is_error)
}

/// The stable diagnostic codes of the front end.
///
/// `E00xx` come from the lexer, `E01xx` from the parser; `E02xx` and up are left to
/// elaboration (names, types, schemas). `docs/diagnostics.md` explains each one.
pub mod codes {
    /// A character that starts no token.
    pub const UNEXPECTED_CHAR: &str = "E0001";
    /// A string literal without its closing quote on the same line.
    pub const UNTERMINATED_STRING: &str = "E0002";
    /// An unknown or malformed `\` escape in a string literal.
    pub const INVALID_ESCAPE: &str = "E0003";
    /// A malformed number literal (`1.`, `1e`, `12abc`).
    pub const MALFORMED_NUMBER: &str = "E0004";
    /// An integer literal that does not fit in 64 bits.
    pub const INTEGER_TOO_LARGE: &str = "E0005";
    /// Something at the top level that does not start an item.
    pub const EXPECTED_ITEM: &str = "E0101";
    /// A token that does not fit the grammar at this point.
    pub const UNEXPECTED_TOKEN: &str = "E0102";
    /// A `{` or `(` that is never closed.
    pub const UNCLOSED_DELIMITER: &str = "E0103";
    /// A `}` or `)` with nothing open to close.
    pub const UNMATCHED_CLOSE: &str = "E0104";
    /// Two statements on one line without a `;` between them.
    pub const MISSING_SEPARATOR: &str = "E0105";
    /// An unknown declaration keyword in a schema.
    pub const UNKNOWN_SCHEMA_DECL: &str = "E0106";
    /// An unknown clause keyword in a rule.
    pub const UNKNOWN_RULE_CLAUSE: &str = "E0107";
    /// An unknown clause keyword in a problem.
    pub const UNKNOWN_PROBLEM_CLAUSE: &str = "E0108";
    /// An attribute type other than `String`, `Int`, `Float` or `Bool`.
    pub const UNKNOWN_ATTR_TYPE: &str = "E0109";
    /// A clause that may appear once appears twice (`cost`, `init`, `goal`).
    pub const DUPLICATE_CLAUSE: &str = "E0110";
    /// A problem without its `init` or `goal` clause.
    pub const MISSING_CLAUSE: &str = "E0111";
    /// `=` written where an expression wants `==`.
    pub const ASSIGN_IN_EXPR: &str = "E0112";
    /// Comparisons chained without parentheses (`a < b < c`).
    pub const CHAINED_COMPARISON: &str = "E0113";
    /// An expression nested more deeply than the parser allows.
    pub const NESTING_TOO_DEEP: &str = "E0114";

    /// Every code above with a one-line summary, in order; `docs/diagnostics.md` follows it.
    pub const ALL: &[(&str, &str)] = &[
        (UNEXPECTED_CHAR, "unexpected character"),
        (UNTERMINATED_STRING, "unterminated string literal"),
        (INVALID_ESCAPE, "invalid escape sequence"),
        (MALFORMED_NUMBER, "malformed number literal"),
        (INTEGER_TOO_LARGE, "integer literal too large"),
        (EXPECTED_ITEM, "expected an item"),
        (UNEXPECTED_TOKEN, "unexpected token"),
        (UNCLOSED_DELIMITER, "unclosed delimiter"),
        (UNMATCHED_CLOSE, "unmatched closing delimiter"),
        (MISSING_SEPARATOR, "missing statement separator"),
        (UNKNOWN_SCHEMA_DECL, "unknown schema declaration"),
        (UNKNOWN_RULE_CLAUSE, "unknown rule clause"),
        (UNKNOWN_PROBLEM_CLAUSE, "unknown problem clause"),
        (UNKNOWN_ATTR_TYPE, "unknown attribute type"),
        (DUPLICATE_CLAUSE, "duplicate clause"),
        (MISSING_CLAUSE, "missing clause"),
        (ASSIGN_IN_EXPR, "`=` in an expression"),
        (CHAINED_COMPARISON, "chained comparison"),
        (NESTING_TOO_DEEP, "nesting too deep"),
    ];
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::span::FileId;

    #[test]
    fn builder_sets_fields() {
        let s = Span::new(FileId(0), 1, 2);
        let d = Diagnostic::warning(codes::UNEXPECTED_TOKEN, "m", s, "l")
            .with_secondary(s, "two")
            .with_help("h")
            .with_note("n");
        assert_eq!(d.severity, Severity::Warning);
        assert_eq!(d.secondary.len(), 1);
        assert_eq!(d.help.as_deref(), Some("h"));
        assert_eq!(d.notes, vec!["n".to_string()]);
        assert!(!has_errors(&[d]));
    }

    #[test]
    fn codes_are_unique_and_well_formed() {
        let mut seen = std::collections::HashSet::new();
        for (code, _) in codes::ALL {
            assert!(seen.insert(*code), "duplicate {code}");
            assert!(code.len() == 5 && code.starts_with('E'));
        }
    }

    #[test]
    fn docs_list_every_code() {
        let doc = include_str!("../docs/diagnostics.md");
        for (code, _) in codes::ALL {
            assert!(doc.contains(&format!("## {code}")), "{code} missing from docs");
        }
    }
}
