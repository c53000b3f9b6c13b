//! The tokens of the `.cat` language, as the lexer hands them to the parser.

use crate::span::Span;
use std::fmt;

/// What kind of token, with its value for literals and names.
///
/// Words are all [`TokenKind::Ident`]: keywords such as `schema` or `keep` are recognised by
/// the parser where they can occur, so they stay usable as names elsewhere.
#[derive(Clone, Debug, PartialEq)]
pub enum TokenKind {
    /// A name or keyword: a letter or `_`, then letters, digits and `_`.
    Ident(String),
    /// An unsigned integer literal (a minus sign is a separate token).
    Int(u64),
    /// An unsigned floating-point literal such as `1.5` or `2e3`.
    Float(f64),
    /// A string literal with its escapes resolved.
    Str(String),
    /// `{`
    LBrace,
    /// `}`
    RBrace,
    /// `(`
    LParen,
    /// `)`
    RParen,
    /// `,`
    Comma,
    /// `;`
    Semi,
    /// `:`
    Colon,
    /// `.`
    Dot,
    /// `=`
    Eq,
    /// `==`
    EqEq,
    /// `!=`
    NotEq,
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `>=`
    Ge,
    /// `->`
    Arrow,
    /// `+`
    Plus,
    /// `-`
    Minus,
    /// `*`
    Star,
    /// `/`
    Slash,
    /// `?`, which starts an attribute variable.
    Question,
    /// `@`, which starts a label of the initial state.
    At,
    /// The end of the input; always the last token.
    Eof,
}

impl TokenKind {
    /// Returns true when this token is the word `word`.
    pub fn is_word(&self, word: &str) -> bool {
        matches!(self, TokenKind::Ident(w) if w == word)
    }

    /// Returns the fixed spelling of a punctuation token, if it is one.
    pub fn punct(&self) -> Option<&'static str> {
        use TokenKind::*;
        Some(match self {
            LBrace => "{",
            RBrace => "}",
            LParen => "(",
            RParen => ")",
            Comma => ",",
            Semi => ";",
            Colon => ":",
            Dot => ".",
            Eq => "=",
            EqEq => "==",
            NotEq => "!=",
            Lt => "<",
            Le => "<=",
            Gt => ">",
            Ge => ">=",
            Arrow => "->",
            Plus => "+",
            Minus => "-",
            Star => "*",
            Slash => "/",
            Question => "?",
            At => "@",
            Ident(_) | Int(_) | Float(_) | Str(_) | Eof => return None,
        })
    }
}

/// Describes the token for messages: "identifier `x`", "`{`", "end of file".
impl fmt::Display for TokenKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TokenKind::Ident(w) => write!(f, "`{w}`"),
            TokenKind::Int(n) => write!(f, "number `{n}`"),
            TokenKind::Float(x) => write!(f, "number `{x:?}`"),
            TokenKind::Str(s) if s.chars().count() > 20 => {
                let short: String = s.chars().take(20).collect();
                write!(f, "string {short:?}...")
            }
            TokenKind::Str(s) => write!(f, "string {s:?}"),
            TokenKind::Eof => write!(f, "end of file"),
            other => write!(f, "`{}`", other.punct().unwrap_or("?")),
        }
    }
}

/// One token: its kind, where it is, and whether a line break comes before it.
#[derive(Clone, Debug, PartialEq)]
pub struct Token {
    /// What the token is.
    pub kind: TokenKind,
    /// The bytes it was read from.
    pub span: Span,
    /// True when a line break (or the start of the file) separates it from the previous token;
    /// statements in a block are separated by line breaks or `;`.
    pub newline_before: bool,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_describes_tokens() {
        assert_eq!(TokenKind::Ident("hom".into()).to_string(), "`hom`");
        assert_eq!(TokenKind::Arrow.to_string(), "`->`");
        assert_eq!(TokenKind::Eof.to_string(), "end of file");
        assert_eq!(TokenKind::Float(1.0).to_string(), "number `1.0`");
        assert_eq!(TokenKind::Str("a".repeat(30)).to_string(), format!("string {:?}...", "a".repeat(20)));
        assert!(TokenKind::Ident("keep".into()).is_word("keep"));
    }
}
