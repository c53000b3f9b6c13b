//! The lexer: source text to [`Token`]s, reporting bad characters, strings and numbers.
//!
//! Hand-written: the language has few tokens, and doing it by hand lets every mistake get its
//! own message and recovery (an unterminated string ends at the line break, a malformed number
//! still yields a number token) without a dependency.

use crate::diagnostic::{codes, Diagnostic};
use crate::span::{FileId, Span};
use crate::token::{Token, TokenKind};

/// Splits `src` into tokens, ending with [`TokenKind::Eof`], and reports lexical errors.
///
/// Never panics. Comments (`#` to the end of the line) and whitespace are dropped; whether a
/// line break came before a token is kept in [`Token::newline_before`].
pub fn lex(file: FileId, src: &str) -> (Vec<Token>, Vec<Diagnostic>) {
    let mut lexer = Lexer { file, src, pos: 0, newline: true, tokens: Vec::new(), diags: Vec::new() };
    lexer.run();
    (lexer.tokens, lexer.diags)
}

struct Lexer<'a> {
    file: FileId,
    src: &'a str,
    pos: usize,
    newline: bool,
    tokens: Vec<Token>,
    diags: Vec<Diagnostic>,
}

/// Returns true for characters that may start a name.
fn is_ident_start(c: char) -> bool {
    c.is_alphabetic() || c == '_'
}

/// Returns true for characters that may continue a name.
fn is_ident_continue(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

impl<'a> Lexer<'a> {
    fn run(&mut self) {
        while let Some(c) = self.peek() {
            let start = self.pos;
            match c {
                '\n' => {
                    self.bump();
                    self.newline = true;
                }
                c if c.is_whitespace() => self.bump(),
                '#' => self.skip_line(),
                '"' => self.string(),
                c if c.is_ascii_digit() => self.number(),
                c if is_ident_start(c) => {
                    self.eat_while(is_ident_continue);
                    let word = self.src[start..self.pos].to_string();
                    self.push(TokenKind::Ident(word), start);
                }
                _ => self.punct_or_junk(),
            }
        }
        let end = self.src.len();
        self.push(TokenKind::Eof, end);
    }

    fn peek(&self) -> Option<char> {
        self.src[self.pos..].chars().next()
    }

    fn peek_second(&self) -> Option<char> {
        let mut chars = self.src[self.pos..].chars();
        chars.next();
        chars.next()
    }

    fn bump(&mut self) {
        if let Some(c) = self.peek() {
            self.pos += c.len_utf8();
        }
    }

    fn eat(&mut self, c: char) -> bool {
        let hit = self.peek() == Some(c);
        if hit {
            self.bump();
        }
        hit
    }

    fn eat_while(&mut self, pred: impl Fn(char) -> bool) {
        while self.peek().is_some_and(&pred) {
            self.bump();
        }
    }

    fn skip_line(&mut self) {
        self.eat_while(|c| c != '\n');
    }

    fn span(&self, start: usize) -> Span {
        Span::new(self.file, start, self.pos)
    }

    fn push(&mut self, kind: TokenKind, start: usize) {
        let span = self.span(start);
        self.tokens.push(Token { kind, span, newline_before: self.newline });
        self.newline = false;
    }

    fn punct_or_junk(&mut self) {
        let start = self.pos;
        let Some(c) = self.peek() else { return };
        self.bump();
        let kind = match c {
            '{' => TokenKind::LBrace,
            '}' => TokenKind::RBrace,
            '(' => TokenKind::LParen,
            ')' => TokenKind::RParen,
            ',' => TokenKind::Comma,
            ';' => TokenKind::Semi,
            ':' => TokenKind::Colon,
            '.' => TokenKind::Dot,
            '+' => TokenKind::Plus,
            '*' => TokenKind::Star,
            '?' => TokenKind::Question,
            '@' => TokenKind::At,
            '=' if self.eat('=') => TokenKind::EqEq,
            '=' => TokenKind::Eq,
            '<' if self.eat('=') => TokenKind::Le,
            '<' => TokenKind::Lt,
            '>' if self.eat('=') => TokenKind::Ge,
            '>' => TokenKind::Gt,
            '-' if self.eat('>') => TokenKind::Arrow,
            '-' => TokenKind::Minus,
            '!' if self.eat('=') => TokenKind::NotEq,
            '/' if self.peek() == Some('/') => return self.slash_comment(start),
            '/' => TokenKind::Slash,
            _ => return self.junk(start, c),
        };
        self.push(kind, start);
    }

    /// Reports `//` (a comment in many languages, not here) and skips the line as one.
    fn slash_comment(&mut self, start: usize) {
        self.skip_line();
        let span = Span::new(self.file, start, start + 2);
        self.diags.push(
            Diagnostic::error(codes::UNEXPECTED_CHAR, "`//` does not start a comment", span, "not a comment")
                .with_help("comments start with `#`"),
        );
    }

    /// Reports a run of characters that start no token, with a hint for the usual suspects;
    /// `&&`, `||` and `!` are then read as `and`, `or` and `not`.
    fn junk(&mut self, start: usize, first: char) {
        let stops = |c: char| c.is_whitespace() || c.is_alphanumeric() || "{}(),;:.=\"#_".contains(c);
        self.eat_while(|c| !stops(c));
        let text = &self.src[start..self.pos];
        let (message, label, help) = junk_message(text, first);
        let mut d = Diagnostic::error(codes::UNEXPECTED_CHAR, message, self.span(start), label);
        if let Some(help) = help {
            d = d.with_help(help);
        }
        self.diags.push(d);
        // Read the usual operators from other languages as meant, so the parser goes on quietly.
        let meant = match text {
            "&&" => "and",
            "||" => "or",
            "!" => "not",
            _ => return,
        };
        self.push(TokenKind::Ident(meant.to_string()), start);
    }

    fn string(&mut self) {
        let start = self.pos;
        self.bump();
        let mut value = String::new();
        loop {
            match self.peek() {
                Some('"') => {
                    self.bump();
                    break;
                }
                None | Some('\n') => {
                    self.unterminated(start);
                    break;
                }
                Some('\\') => self.escape(&mut value),
                Some(c) => {
                    value.push(c);
                    self.bump();
                }
            }
        }
        self.push(TokenKind::Str(value), start);
    }

    fn unterminated(&mut self, start: usize) {
        let span = Span::new(self.file, start, start + 1);
        self.diags.push(
            Diagnostic::error(codes::UNTERMINATED_STRING, "unterminated string", span, "this string is never closed")
                .with_help("add a closing `\"` on the same line; write `\\n` for a line break inside a string"),
        );
    }

    fn escape(&mut self, value: &mut String) {
        let start = self.pos;
        self.bump();
        let c = self.peek();
        let simple = match c {
            Some('n') => Some('\n'),
            Some('t') => Some('\t'),
            Some('r') => Some('\r'),
            Some('0') => Some('\0'),
            Some('\\') => Some('\\'),
            Some('"') => Some('"'),
            _ => None,
        };
        if let Some(ch) = simple {
            self.bump();
            value.push(ch);
        } else if c == Some('u') {
            self.bump();
            self.unicode_escape(start, value);
        } else {
            if c.is_some_and(|c| c != '\n') {
                self.bump();
            }
            self.bad_escape(start);
        }
    }

    fn unicode_escape(&mut self, start: usize, value: &mut String) {
        if !self.eat('{') {
            return self.bad_escape(start);
        }
        let digits_start = self.pos;
        self.eat_while(|c| c.is_ascii_hexdigit());
        let digits = &self.src[digits_start..self.pos];
        let ch = u32::from_str_radix(digits, 16).ok().and_then(char::from_u32);
        match (ch, self.eat('}')) {
            (Some(ch), true) if digits.len() <= 6 => value.push(ch),
            _ => self.bad_escape(start),
        }
    }

    fn bad_escape(&mut self, start: usize) {
        let d = Diagnostic::error(
            codes::INVALID_ESCAPE,
            format!("invalid escape `{}` in string", &self.src[start..self.pos]),
            self.span(start),
            "unknown escape",
        )
        .with_help(r#"the escapes are `\n`, `\t`, `\r`, `\0`, `\\`, `\"` and `\u{hex}`"#);
        self.diags.push(d);
    }

    fn number(&mut self) {
        let start = self.pos;
        self.eat_while(|c| c.is_ascii_digit() || c == '_');
        let mut is_float = false;
        if self.peek() == Some('.') && self.peek_second().is_some_and(|c| c.is_ascii_digit()) {
            is_float = true;
            self.bump();
            self.eat_while(|c| c.is_ascii_digit() || c == '_');
        }
        if matches!(self.peek(), Some('e' | 'E')) && self.exponent_follows() {
            is_float = true;
            self.bump();
            if !self.eat('+') {
                self.eat('-');
            }
            self.eat_while(|c| c.is_ascii_digit());
        }
        let good_end = self.pos;
        if self.malformed_tail() {
            return self.malformed_number(start, good_end, is_float);
        }
        let text: String = self.src[start..self.pos].chars().filter(|&c| c != '_').collect();
        let kind = if is_float { TokenKind::Float(text.parse().unwrap_or(0.0)) } else { self.integer(&text, start) };
        self.push(kind, start);
    }

    /// Returns true when the `e` at the cursor starts an exponent (`e3`, `e+3`, `e-3`).
    fn exponent_follows(&self) -> bool {
        let rest = &self.src[self.pos + 1..];
        let rest = rest.strip_prefix(['+', '-']).unwrap_or(rest);
        rest.starts_with(|c: char| c.is_ascii_digit())
    }

    /// Consumes what makes a number malformed (a suffix, a second `.`), returning true if any.
    fn malformed_tail(&mut self) -> bool {
        let start = self.pos;
        match self.peek() {
            Some(c) if is_ident_continue(c) => {}
            Some('.') if !self.peek_second().is_some_and(is_ident_start) => {}
            _ => return false,
        }
        self.eat_while(|c| is_ident_continue(c) || c == '.');
        self.pos > start
    }

    fn malformed_number(&mut self, start: usize, good_end: usize, is_float: bool) {
        let text = &self.src[start..self.pos];
        let help = if text[good_end - start..].starts_with('.') {
            "a number has digits on both sides of its decimal point, and only one point"
        } else {
            "a number cannot be followed directly by letters; separate them with a space"
        };
        let d = Diagnostic::error(
            codes::MALFORMED_NUMBER,
            format!("invalid number `{text}`"),
            self.span(start),
            "not a number",
        )
        .with_help(help);
        self.diags.push(d);
        let kind = if is_float { TokenKind::Float(0.0) } else { TokenKind::Int(0) };
        self.push(kind, start);
    }

    fn integer(&mut self, digits: &str, start: usize) -> TokenKind {
        match digits.parse::<u64>() {
            Ok(n) if n <= 1 << 63 => TokenKind::Int(n),
            _ => {
                let d = Diagnostic::error(
                    codes::INTEGER_TOO_LARGE,
                    "integer literal is too large",
                    self.span(start),
                    "does not fit in 64 bits",
                )
                .with_note("integers are 64-bit signed, from -9223372036854775808 to 9223372036854775807");
                self.diags.push(d);
                TokenKind::Int(0)
            }
        }
    }
}

/// Returns the message, label and help for a run of junk characters starting with `first`.
fn junk_message(text: &str, first: char) -> (String, &'static str, Option<&'static str>) {
    let (label, help) = match first {
        '&' => ("not an operator", Some("write `and` for a conjunction")),
        '|' => ("not an operator", Some("write `or` for a disjunction")),
        '!' => ("not an operator", Some("write `not` for a negation, or `!=` for inequality")),
        '\'' => ("not a quote", Some("strings are written in double quotes: \"like this\"")),
        _ => ("not part of the language", None),
    };
    let message = if text.chars().count() == 1 {
        format!("unexpected character `{text}`")
    } else {
        format!("unexpected characters `{text}`")
    };
    (message, label, help)
}

#[cfg(test)]
mod tests {
    use super::*;
    use TokenKind::*;

    fn kinds(src: &str) -> Vec<TokenKind> {
        let (tokens, diags) = lex(FileId(0), src);
        assert!(diags.is_empty(), "{diags:?}");
        tokens.into_iter().map(|t| t.kind).collect()
    }

    fn codes_of(src: &str) -> Vec<&'static str> {
        lex(FileId(0), src).1.into_iter().map(|d| d.code).collect()
    }

    fn id(s: &str) -> TokenKind {
        Ident(s.to_string())
    }

    #[test]
    fn punctuation_and_words() {
        assert_eq!(
            kinds("hom f : A -> B { x.y = 1 } # done"),
            vec![
                id("hom"),
                id("f"),
                Colon,
                id("A"),
                Arrow,
                id("B"),
                LBrace,
                id("x"),
                Dot,
                id("y"),
                Eq,
                Int(1),
                RBrace,
                Eof
            ]
        );
        assert_eq!(
            kinds("== != <= >= < > - + * / ? @ ;"),
            vec![EqEq, NotEq, Le, Ge, Lt, Gt, Minus, Plus, Star, Slash, Question, At, Semi, Eof]
        );
    }

    #[test]
    fn numbers() {
        assert_eq!(
            kinds("0 12 1_000 1.5 2e3 2.5E-1"),
            vec![Int(0), Int(12), Int(1000), Float(1.5), Float(2000.0), Float(0.25), Eof]
        );
        assert_eq!(kinds("9223372036854775808"), vec![Int(1 << 63), Eof]);
        assert_eq!(codes_of("99999999999999999999"), vec![codes::INTEGER_TOO_LARGE]);
        assert_eq!(codes_of("12abc"), vec![codes::MALFORMED_NUMBER]);
        assert_eq!(codes_of("1.2.3"), vec![codes::MALFORMED_NUMBER]);
        assert_eq!(codes_of("1."), vec![codes::MALFORMED_NUMBER]);
        assert_eq!(codes_of("1e"), vec![codes::MALFORMED_NUMBER]);
    }

    #[test]
    fn strings_and_escapes() {
        assert_eq!(kinds(r#""a\"b\n\u{e9}""#), vec![Str("a\"b\né".into()), Eof]);
        assert_eq!(codes_of("\"abc\nx"), vec![codes::UNTERMINATED_STRING]);
        assert_eq!(codes_of(r#""\q""#), vec![codes::INVALID_ESCAPE]);
        assert_eq!(codes_of(r#""\u{110000}""#), vec![codes::INVALID_ESCAPE]);
        assert_eq!(codes_of("\"\\"), vec![codes::INVALID_ESCAPE, codes::UNTERMINATED_STRING]);
    }

    #[test]
    fn newline_flags() {
        let (tokens, _) = lex(FileId(0), "a b\n  c # x\n d;e");
        let flags: Vec<bool> = tokens.iter().map(|t| t.newline_before).collect();
        assert_eq!(flags, vec![true, false, true, true, false, false, false]);
    }

    #[test]
    fn junk_is_grouped_and_explained() {
        let (tokens, diags) = lex(FileId(0), "a && b $ c // x\nd");
        assert_eq!(tokens.len(), 6);
        assert_eq!(tokens[1].kind, id("and"));
        assert_eq!(diags.len(), 3);
        assert_eq!(diags[0].message, "unexpected characters `&&`");
        assert!(diags[0].help.is_some());
        assert_eq!(diags[2].message, "`//` does not start a comment");
    }

    #[test]
    fn spans_cover_tokens() {
        let (tokens, _) = lex(FileId(2), "é = \"x\"");
        assert_eq!(tokens[0].span.range(), 0..2);
        assert_eq!(tokens[2].span.range(), 5..8);
        assert_eq!(tokens[3].span.range(), 8..8);
        assert_eq!(tokens[3].span.file, FileId(2));
    }

    #[test]
    fn never_panics_on_odd_input() {
        for src in ["", "\"", "\\", "1e+", "1_", "é1.", "\u{0}\u{feff}", "\"\\u{", "\"\\u{12", "@?-", "1.e5"] {
            let (tokens, _) = lex(FileId(0), src);
            assert_eq!(tokens.last().map(|t| &t.kind), Some(&Eof));
        }
    }
}
