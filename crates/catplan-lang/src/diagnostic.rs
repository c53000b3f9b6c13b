//! Diagnostics: what went wrong in a `.cat` file, where, and how to fix it.
//!
//! Every stage (lexer, parser, later the elaborator) reports through [`Diagnostic`], and
//! [`render`](crate::render::render) turns one into text. Codes are stable and documented in
//! the repository's `docs/diagnostics.md`; the constants in [`codes`] are the only place they are spelled.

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
/// `E00xx` come from the lexer, `E01xx` from the parser, `E02xx` from elaboration (names,
/// types, schemas, rules, problems, imports). `docs/diagnostics.md` explains each one.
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
    /// A file whose bytes are not UTF-8 text.
    pub const NOT_UTF8: &str = "E0006";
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
    /// A `cost`, `nonmonic` or `forall` clause inside a `forall` block.
    pub const NOT_IN_FORALL: &str = "E0115";

    /// A schema name that no schema in scope has.
    pub const UNKNOWN_SCHEMA: &str = "E0201";
    /// An object type the schema does not declare.
    pub const UNKNOWN_OBJECT: &str = "E0202";
    /// A morphism or attribute the schema does not declare.
    pub const UNKNOWN_ARROW: &str = "E0203";
    /// An attribute type the schema does not declare.
    pub const UNKNOWN_ATTRTYPE: &str = "E0204";
    /// A generator that no visible block declares.
    pub const UNKNOWN_GENERATOR: &str = "E0205";
    /// An instance name that names no instance.
    pub const UNKNOWN_INSTANCE: &str = "E0206";
    /// A rule name that names no rule.
    pub const UNKNOWN_RULE: &str = "E0207";
    /// An `@label` that no element of the initial state carries.
    pub const UNKNOWN_LABEL: &str = "E0208";
    /// An attribute variable that the precondition does not bind.
    pub const UNBOUND_VARIABLE: &str = "E0209";
    /// A name declared twice in one schema.
    pub const DUPLICATE_DECL: &str = "E0210";
    /// Two items with the same name.
    pub const DUPLICATE_ITEM: &str = "E0211";
    /// Two generators with the same name where both are visible.
    pub const DUPLICATE_GENERATOR: &str = "E0212";
    /// A generator of a block that this block cannot refer to.
    pub const NOT_VISIBLE: &str = "E0213";
    /// A morphism or attribute that does not start where the path has arrived.
    pub const ILL_TYPED_PATH: &str = "E0220";
    /// Two sides, a value, an operand or a result of the wrong type.
    pub const TYPE_MISMATCH: &str = "E0221";
    /// The two sides of an equation are of types that no path connects.
    pub const NO_PATH: &str = "E0222";
    /// Several paths could be inserted between the two sides of an equation.
    pub const AMBIGUOUS_PATH: &str = "E0223";
    /// An attribute forced to two different values.
    pub const CONFLICTING_VALUES: &str = "E0224";
    /// A generator whose representable is infinite.
    pub const INFINITE_REPRESENTABLE: &str = "E0225";
    /// A schema equation whose sides start or end at different places.
    pub const BAD_SCHEMA_EQUATION: &str = "E0226";
    /// A `unique` declaration with a leg that is not a morphism out of its object.
    pub const BAD_UNIQUE: &str = "E0227";
    /// An equation with no element or attribute path on either side.
    pub const NO_ELEMENT_SIDE: &str = "E0228";
    /// An `@label` outside a problem's `goal`, `avoid` and `forbid` blocks.
    pub const LABEL_OUTSIDE_PROBLEM: &str = "E0229";
    /// A rule deletes a generator that a kept element points to (or that is kept).
    pub const DANGLING_DELETE: &str = "E0230";
    /// A rule's `delete` block identifies two kept elements.
    pub const DELETE_IDENTIFIES_KEPT: &str = "E0231";
    /// A rule's `add` block gives a kept element's attribute a new value.
    pub const ADD_CHANGES_KEPT: &str = "E0232";
    /// A `set` clause that does not name an attribute of a kept or added element.
    pub const BAD_SET_TARGET: &str = "E0233";
    /// A `nonmonic` name that is neither a generator of the precondition nor an object type.
    pub const BAD_NONMONIC: &str = "E0234";
    /// A negative or non-finite rule cost.
    pub const BAD_COST: &str = "E0235";
    /// An item used with a different schema than the one it was declared with.
    pub const SCHEMA_MISMATCH: &str = "E0236";
    /// A rule without `: Schema` whose schema cannot be told.
    pub const SCHEMA_NOT_INFERRED: &str = "E0237";
    /// An instance that presents an invalid C-set (a `unique` or equation fails).
    pub const INVALID_INSTANCE: &str = "E0238";
    /// A rule that the engine refuses (reported with the engine's reason).
    pub const INVALID_RULE: &str = "E0239";
    /// An imported file that cannot be read.
    pub const IMPORT_UNREADABLE: &str = "E0240";
    /// A file that imports itself, directly or through others.
    pub const IMPORT_CYCLE: &str = "E0241";
    /// A schema that extends itself, directly or through others.
    pub const EXTENDS_CYCLE: &str = "E0242";
    /// Extended schemas that declare one name with different meanings.
    pub const EXTENDS_CONFLICT: &str = "E0243";
    /// (Warning) A `forbid` block implies so many elements that not every way they may
    /// coincide with the match is checked.
    pub const FORBID_TOO_LARGE: &str = "E0244";
    /// (Warning) Monic matching forces two implied elements of one type apart, and nothing
    /// in the schema or the pattern says they differ.
    pub const IMPLIED_APART: &str = "E0245";
    /// (Warning) An `add` block creates an element that the rule never names, because a
    /// path was inserted (a type slip, as in `slice_of = thing`).
    pub const ADD_INVENTS: &str = "E0246";
    /// (Warning) The schema's equations make two declared generators one element.
    pub const EQUATIONS_MERGE: &str = "E0247";
    /// (Warning) A `forbid` or `avoid` pattern that no state can contain, so it forbids nothing.
    pub const FORBID_NEVER_MATCHES: &str = "E0248";
    /// (Warning) A `forbid` block that says only what the match already has, so it always
    /// holds and the rule never applies (or the goal never holds).
    pub const FORBID_ALWAYS_MATCHES: &str = "E0249";
    /// A goal pattern that no valid state contains (it breaks a `unique` relation).
    pub const INVALID_PATTERN: &str = "E0250";
    /// A rule listed twice in a problem's `rules`.
    pub const RULE_LISTED_TWICE: &str = "E0251";
    /// A `forall` block whose pattern does not extend its rule's (it merges or drops what the
    /// rule matches, keeps or adds).
    pub const BAD_FORALL: &str = "E0252";

    /// A `derived` declaration that is no derivation of its relation.
    pub const BAD_DERIVATION: &str = "E0253";
    /// Derived relations that depend on their own absence.
    pub const UNSTRATIFIED: &str = "E0254";
    /// A rule that adds or deletes a derived fact.
    pub const WRITES_DERIVED: &str = "E0255";

    /// Every code above with a one-line summary, in order; `docs/diagnostics.md` follows it.
    pub const ALL: &[(&str, &str)] = &[
        (UNEXPECTED_CHAR, "unexpected character"),
        (UNTERMINATED_STRING, "unterminated string literal"),
        (INVALID_ESCAPE, "invalid escape sequence"),
        (MALFORMED_NUMBER, "malformed number literal"),
        (INTEGER_TOO_LARGE, "integer literal too large"),
        (NOT_UTF8, "not UTF-8"),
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
        (NOT_IN_FORALL, "clause not allowed in a forall block"),
        (UNKNOWN_SCHEMA, "unknown schema"),
        (UNKNOWN_OBJECT, "unknown object type"),
        (UNKNOWN_ARROW, "unknown morphism or attribute"),
        (UNKNOWN_ATTRTYPE, "unknown attribute type"),
        (UNKNOWN_GENERATOR, "unknown generator"),
        (UNKNOWN_INSTANCE, "unknown instance"),
        (UNKNOWN_RULE, "unknown rule"),
        (UNKNOWN_LABEL, "unknown label"),
        (UNBOUND_VARIABLE, "unbound attribute variable"),
        (DUPLICATE_DECL, "duplicate schema declaration"),
        (DUPLICATE_ITEM, "duplicate item"),
        (DUPLICATE_GENERATOR, "duplicate generator"),
        (NOT_VISIBLE, "generator not visible here"),
        (ILL_TYPED_PATH, "ill-typed path"),
        (TYPE_MISMATCH, "type mismatch"),
        (NO_PATH, "no path"),
        (AMBIGUOUS_PATH, "ambiguous path insertion"),
        (CONFLICTING_VALUES, "conflicting values"),
        (INFINITE_REPRESENTABLE, "infinite representable"),
        (BAD_SCHEMA_EQUATION, "ill-typed schema equation"),
        (BAD_UNIQUE, "ill-typed uniqueness declaration"),
        (NO_ELEMENT_SIDE, "equation between values"),
        (LABEL_OUTSIDE_PROBLEM, "label outside a problem"),
        (DANGLING_DELETE, "dangling delete"),
        (DELETE_IDENTIFIES_KEPT, "delete identifies kept elements"),
        (ADD_CHANGES_KEPT, "add changes a kept attribute"),
        (BAD_SET_TARGET, "bad `set` target"),
        (BAD_NONMONIC, "bad `nonmonic` name"),
        (BAD_COST, "bad cost"),
        (SCHEMA_MISMATCH, "schema mismatch"),
        (SCHEMA_NOT_INFERRED, "schema not inferred"),
        (INVALID_INSTANCE, "invalid instance"),
        (INVALID_RULE, "invalid rule"),
        (IMPORT_UNREADABLE, "unreadable import"),
        (IMPORT_CYCLE, "import cycle"),
        (EXTENDS_CYCLE, "extends cycle"),
        (EXTENDS_CONFLICT, "conflicting extended schemas"),
        (FORBID_TOO_LARGE, "forbid block too large (warning)"),
        (IMPLIED_APART, "implied elements forced apart (warning)"),
        (ADD_INVENTS, "`add` invents an element (warning)"),
        (EQUATIONS_MERGE, "schema equations merge generators (warning)"),
        (FORBID_NEVER_MATCHES, "pattern never matches (warning)"),
        (FORBID_ALWAYS_MATCHES, "forbid always matches (warning)"),
        (INVALID_PATTERN, "goal breaks the schema"),
        (RULE_LISTED_TWICE, "rule listed twice"),
        (BAD_FORALL, "forall block does not extend its rule"),
        (BAD_DERIVATION, "derivation does not derive its relation"),
        (UNSTRATIFIED, "negation through recursion"),
        (WRITES_DERIVED, "rule writes a derived fact"),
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
        let doc = include_str!("../../../docs/diagnostics.md");
        for (code, _) in codes::ALL {
            assert!(doc.contains(&format!("## {code}")), "{code} missing from docs");
        }
    }
}
