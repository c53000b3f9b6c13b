//! The parser: tokens to the [`ast`](crate::ast), with error recovery.
//!
//! Recursive descent by hand rather than chumsky. The grammar is small and LL(2), and doing it by
//! hand gives us exact control over the two things that matter most here: messages (each
//! construct says what it expected, with a help line in the user's terms) and recovery (which
//! depends on line breaks, on keywords that start the next clause or item, and on brace depth).
//! It also keeps the crate free of dependencies.
//!
//! Recovery works at three levels. A failed statement, declaration or clause is skipped up to
//! the next `;`, line break or closing brace (skipping nested braces whole) and leaves an
//! `Error` node. A block whose `}` is missing ends where a keyword at the start of a line
//! clearly begins the next clause or item. Junk at the top level is skipped up to the next
//! item keyword at the start of a line.
//!
//! The file is split by construct: items here, then `parser/schema.rs`, `parser/body.rs`
//! (presentations and terms), `parser/rule.rs`, `parser/problem.rs` and `parser/expr.rs`.

mod body;
mod expr;
mod problem;
mod rule;
mod schema;

use crate::ast::{File, Ident, Import, Item, StringLit};
use crate::diagnostic::{codes, Diagnostic};
use crate::span::{FileId, Span};
use crate::suggest::did_you_mean;
use crate::token::{Token, TokenKind};

/// The keywords that start a top-level item.
pub(crate) const ITEM_KEYWORDS: [&str; 5] = ["import", "schema", "instance", "rule", "problem"];

/// Parses tokens (ending with [`TokenKind::Eof`]) into a file, returning its diagnostics.
pub fn parse_tokens(file: FileId, tokens: Vec<Token>) -> (File, Vec<Diagnostic>) {
    let mut p = Parser::new(file, tokens);
    let items = p.items();
    let end = p.peek().span.end as usize;
    (File { items, span: Span::new(file, 0, end) }, p.diags)
}

/// Marks a failure that has already been reported; the caller recovers.
pub(crate) struct Reported;

/// The result of a parsing function: the node, or [`Reported`].
pub(crate) type PResult<T> = Result<T, Reported>;

/// How a braced list is read: its separator, and the words that end or resync it.
#[derive(Copy, Clone)]
pub(crate) struct ListStyle {
    /// How entries are separated.
    pub(crate) sep: Sep,
    /// Words that, at the start of a line and not followed by a token that could continue a
    /// statement, show that the `}` was forgotten (the enclosing clause keywords).
    pub(crate) closers: &'static [&'static str],
    /// Words that start an entry; recovery after a bad entry stops at them.
    pub(crate) keywords: &'static [&'static str],
}

/// How the entries of a braced list are separated.
#[derive(Copy, Clone, PartialEq, Eq)]
pub(crate) enum Sep {
    /// Statements: `;` or a line break, one of them required.
    Stmt,
    /// Fields: `,` or a line break, one of them required.
    Comma,
    /// Keyword-led clauses and declarations: `;` allowed, nothing required.
    Free,
}

impl Sep {
    fn token(self) -> TokenKind {
        match self {
            Sep::Comma => TokenKind::Comma,
            Sep::Stmt | Sep::Free => TokenKind::Semi,
        }
    }
}

/// The parser's state: the tokens, a cursor and the diagnostics so far.
pub(crate) struct Parser {
    file: FileId,
    tokens: Vec<Token>,
    pos: usize,
    /// How many expressions are open around the cursor; see [`MAX_DEPTH`].
    depth: usize,
    pub(crate) diags: Vec<Diagnostic>,
}

/// How deeply expressions may nest (parentheses, `not`, unary minus, and each operator of a
/// chain such as `a + b + c`) before the parser gives up on them, so that no input can
/// overflow the stack, and no AST is too deep to print or drop.
pub(crate) const MAX_DEPTH: usize = 100;

impl Parser {
    fn new(file: FileId, mut tokens: Vec<Token>) -> Parser {
        if !matches!(tokens.last(), Some(t) if t.kind == TokenKind::Eof) {
            let end = tokens.last().map_or(0, |t| t.span.end as usize);
            let span = Span::point(file, end);
            tokens.push(Token { kind: TokenKind::Eof, span, newline_before: true });
        }
        Parser { file, tokens, pos: 0, depth: 0, diags: Vec::new() }
    }

    // --- Looking at tokens -------------------------------------------------------------------

    pub(crate) fn peek(&self) -> &Token {
        &self.tokens[self.pos.min(self.tokens.len() - 1)]
    }

    pub(crate) fn nth(&self, n: usize) -> &TokenKind {
        &self.tokens[(self.pos + n).min(self.tokens.len() - 1)].kind
    }

    pub(crate) fn nth_span(&self, n: usize) -> Span {
        self.tokens[(self.pos + n).min(self.tokens.len() - 1)].span
    }

    pub(crate) fn at(&self, kind: &TokenKind) -> bool {
        std::mem::discriminant(&self.peek().kind) == std::mem::discriminant(kind)
    }

    pub(crate) fn at_word(&self, word: &str) -> bool {
        self.peek().kind.is_word(word)
    }

    pub(crate) fn at_ident(&self) -> bool {
        matches!(self.peek().kind, TokenKind::Ident(_))
    }

    pub(crate) fn at_eof(&self) -> bool {
        self.at(&TokenKind::Eof)
    }

    /// Returns true when the current token is the first on its line.
    pub(crate) fn at_line_start(&self) -> bool {
        self.peek().newline_before
    }

    /// Returns the span of the last token consumed (or an empty span at the start).
    pub(crate) fn prev_span(&self) -> Span {
        match self.pos.checked_sub(1) {
            Some(i) => self.tokens[i].span,
            None => Span::point(self.file, 0),
        }
    }

    /// Returns the span from `start` to the end of the last token consumed.
    pub(crate) fn span_from(&self, start: Span) -> Span {
        let end = self.prev_span();
        if end.end < start.start {
            return Span::point(self.file, start.start as usize);
        }
        start.to(end)
    }

    /// Returns true when the current token starts an item: `schema X`, `import "f"`, ...
    pub(crate) fn at_item_start(&self) -> bool {
        let TokenKind::Ident(word) = &self.peek().kind else { return false };
        matches!(
            (word.as_str(), self.nth(1)),
            ("import", TokenKind::Str(_)) | ("schema" | "instance" | "rule" | "problem", TokenKind::Ident(_))
        )
    }

    // --- Consuming tokens --------------------------------------------------------------------

    pub(crate) fn bump(&mut self) -> Token {
        let token = self.peek().clone();
        if !self.at_eof() {
            self.pos += 1;
        }
        token
    }

    pub(crate) fn eat(&mut self, kind: &TokenKind) -> bool {
        let hit = self.at(kind);
        if hit {
            self.bump();
        }
        hit
    }

    /// Consumes a token of `kind` or reports "expected `what`".
    pub(crate) fn expect(&mut self, kind: &TokenKind, what: &str) -> PResult<Span> {
        if self.at(kind) {
            return Ok(self.bump().span);
        }
        Err(self.error_expected(what, None))
    }

    /// Like [`Parser::expect`], with a help line on failure.
    pub(crate) fn expect_or_help(&mut self, kind: &TokenKind, what: &str, help: &str) -> PResult<Span> {
        if self.at(kind) {
            return Ok(self.bump().span);
        }
        Err(self.error_expected(what, Some(help)))
    }

    /// Consumes a name or reports "expected `what`".
    pub(crate) fn ident(&mut self, what: &str) -> PResult<Ident> {
        if let TokenKind::Ident(text) = &self.peek().kind {
            let text = text.clone();
            let span = self.bump().span;
            return Ok(Ident { text, span });
        }
        Err(self.error_expected(what, None))
    }

    /// Parses `name (, name)*`.
    pub(crate) fn ident_list(&mut self, what: &str) -> PResult<Vec<Ident>> {
        let mut names = vec![self.ident(what)?];
        while self.eat(&TokenKind::Comma) {
            names.push(self.ident(what)?);
        }
        Ok(names)
    }

    /// Runs `f` one nesting level deeper, or reports that the input nests too deeply.
    pub(crate) fn nested<T>(&mut self, f: impl FnOnce(&mut Parser) -> PResult<T>) -> PResult<T> {
        self.deeper()?;
        let result = f(self);
        self.depth -= 1;
        result
    }

    /// Goes one nesting level deeper, or reports that the input nests too deeply.
    pub(crate) fn deeper(&mut self) -> PResult<()> {
        if self.depth < MAX_DEPTH {
            self.depth += 1;
            return Ok(());
        }
        let d = Diagnostic::error(
            codes::NESTING_TOO_DEEP,
            "expression nested too deeply",
            self.peek().span,
            format!("more than {MAX_DEPTH} levels deep here"),
        )
        .with_help("split the expression, or remove redundant parentheses");
        Err(self.report(d))
    }

    /// Parses `name (, name)*` whose first name is on the current line.
    pub(crate) fn adjacent_ident_list(&mut self, what: &str) -> PResult<Vec<Ident>> {
        if self.at_line_start() {
            return Err(self.error_expected(what, None));
        }
        self.ident_list(what)
    }

    // --- Reporting ---------------------------------------------------------------------------

    pub(crate) fn report(&mut self, diagnostic: Diagnostic) -> Reported {
        self.diags.push(diagnostic);
        Reported
    }

    /// Reports "expected `what`, found ...", pointing just after the previous token when the
    /// current one is on a later line (so the caret sits where the missing text belongs).
    pub(crate) fn error_expected(&mut self, what: &str, help: Option<&str>) -> Reported {
        let token = self.peek().clone();
        let (found, span) = if token.kind == TokenKind::Eof {
            ("end of file".to_string(), self.after_prev())
        } else if token.newline_before && self.pos > 0 {
            ("end of line".to_string(), self.after_prev())
        } else {
            (token.kind.to_string(), token.span)
        };
        let mut d = Diagnostic::error(
            codes::UNEXPECTED_TOKEN,
            format!("expected {what}, found {found}"),
            span,
            format!("expected {what}"),
        );
        if let Some(help) = help {
            d = d.with_help(help);
        }
        self.report(d)
    }

    /// Returns the empty span just after the previous token.
    pub(crate) fn after_prev(&self) -> Span {
        Span::point(self.file, self.prev_span().end as usize)
    }

    /// Reports an unknown keyword, suggesting the closest of `known`.
    pub(crate) fn unknown_keyword(&mut self, code: &'static str, what: &str, known: &[&str]) -> Reported {
        let token = self.peek().clone();
        let TokenKind::Ident(word) = &token.kind else {
            let list = quoted_list(known);
            return self.error_expected(&format!("a {what} ({list})"), None);
        };
        let mut d = Diagnostic::error(code, format!("unknown {what} `{word}`"), token.span, format!("not a {what}"));
        d = match did_you_mean(word, known.iter()) {
            Some(s) => d.with_help(format!("did you mean `{s}`?")),
            None => d.with_help(format!("expected one of {}", quoted_list(known))),
        };
        self.report(d)
    }

    // --- Recovery ----------------------------------------------------------------------------

    /// Skips to the end of the current entry: a separator (consumed), a line break, a closing
    /// brace, or one of `keywords`. Nested brace groups are skipped whole. When `must_move`, at
    /// least one token is consumed unless at a closing brace or the end.
    pub(crate) fn sync_stmt(&mut self, sep: Sep, keywords: &[&str], must_move: bool) {
        let mut first = must_move;
        loop {
            let at_keyword = keywords.iter().any(|k| self.at_word(k));
            let at_boundary = !first && (self.at_line_start() || at_keyword);
            if self.at_eof() || self.at(&TokenKind::RBrace) || at_boundary {
                return;
            }
            if self.at(&sep.token()) {
                self.bump();
                return;
            }
            self.skip_token_or_group();
            first = false;
        }
    }

    /// Skips one token, or a whole `{ ... }` / `( ... )` group, stopping early at an item start.
    ///
    /// Iterative, so that no nesting depth can overflow the stack. A closer that matches an
    /// outer opener closes the inner ones too.
    fn skip_token_or_group(&mut self) {
        let mut open: Vec<TokenKind> = Vec::new();
        loop {
            match self.bump().kind {
                TokenKind::LBrace => open.push(TokenKind::RBrace),
                TokenKind::LParen => open.push(TokenKind::RParen),
                close @ (TokenKind::RBrace | TokenKind::RParen) => {
                    if let Some(i) = open.iter().rposition(|k| *k == close) {
                        open.truncate(i);
                    }
                }
                _ => {}
            }
            if open.is_empty() || self.at_eof() || (self.at_line_start() && self.at_item_start()) {
                return;
            }
        }
    }

    /// Skips to the next item keyword at the start of a line, past token `start_pos`.
    fn sync_item(&mut self, start_pos: usize) {
        while !self.at_eof() {
            let starts_item = self.at_line_start() && ITEM_KEYWORDS.iter().any(|k| self.at_word(k));
            if starts_item && self.pos > start_pos {
                return;
            }
            self.skip_token_or_group();
        }
    }

    // --- Braced lists ------------------------------------------------------------------------

    /// Parses `{ entry sep entry ... }` with recovery, returning the entries and the span.
    pub(crate) fn braced<T>(
        &mut self,
        style: ListStyle,
        mut entry: impl FnMut(&mut Parser) -> PResult<T>,
        on_error: impl Fn(Span) -> Option<T>,
    ) -> PResult<(Vec<T>, Span)> {
        let ListStyle { sep, closers, keywords } = style;
        let open = self.expect(&TokenKind::LBrace, "`{`")?;
        let mut entries = Vec::new();
        let mut need_sep = false;
        loop {
            if self.eat(&TokenKind::RBrace) {
                return Ok((entries, self.span_from(open)));
            }
            if self.at_eof() || self.block_ends_early(sep, closers) {
                self.unclosed_brace(open);
                return Ok((entries, self.span_from(open)));
            }
            if self.eat(&sep.token()) {
                need_sep = false;
                continue;
            }
            let start = self.peek().span;
            let start_pos = self.pos;
            let quiet_from = match self.missing_separator(sep, need_sep) {
                Ok(quiet_from) => quiet_from,
                Err(Reported) => {
                    self.sync_stmt(sep, keywords, true);
                    entries.extend(on_error(self.span_from(start)));
                    continue;
                }
            };
            match entry(self) {
                Ok(e) => entries.push(e),
                Err(Reported) => {
                    if let Some(n) = quiet_from {
                        self.diags.truncate(n);
                    }
                    self.sync_stmt(sep, keywords, self.pos == start_pos);
                    entries.extend(on_error(self.span_from(start)));
                }
            }
            need_sep = true;
        }
    }

    /// Checks that an entry that follows another on its line is separated from it.
    ///
    /// When the token could start an entry, reports a missing separator and returns the
    /// diagnostic count after it, so that a follow-up error in that entry can be dropped as
    /// noise. Otherwise reports the token as unexpected.
    fn missing_separator(&mut self, sep: Sep, need_sep: bool) -> PResult<Option<usize>> {
        if !need_sep || sep == Sep::Free || self.at_line_start() {
            return Ok(None);
        }
        if !self.at_entry_start(sep) {
            let what = match sep {
                Sep::Comma => "`,`, a line break or `}`",
                _ => "`;`, a line break or `}`",
            };
            let help = "a statement has at most one `=`; a generator's fields go in braces: `x : Type { f = value }`";
            let help = (sep == Sep::Stmt && self.at(&TokenKind::Eq)).then_some(help);
            return Err(self.error_expected(what, help));
        }
        let (message, help) = match sep {
            Sep::Comma => ("missing `,` between fields", "separate fields with `,` or put each on its own line"),
            _ => ("missing `;` between statements", "put each statement on its own line, or separate them with `;`"),
        };
        let token_span = self.peek().span;
        let d = Diagnostic::error(
            codes::MISSING_SEPARATOR,
            message,
            token_span,
            "this starts a new entry on the same line",
        )
        .with_help(help);
        self.report(d);
        Ok(Some(self.diags.len()))
    }

    /// Returns true when the current token could start an entry of a list separated by `sep`.
    fn at_entry_start(&self, sep: Sep) -> bool {
        use TokenKind::*;
        match sep {
            Sep::Comma => self.at_ident(),
            _ => matches!(self.peek().kind, Ident(_) | At | Question | Str(_) | Int(_) | Float(_) | Minus),
        }
    }

    fn block_ends_early(&self, sep: Sep, closers: &[&str]) -> bool {
        if !self.at_line_start() {
            return false;
        }
        if self.at_item_start() {
            return true;
        }
        if sep == Sep::Comma {
            return !self.at_field_start();
        }
        let continues = matches!(self.nth(1), TokenKind::Dot | TokenKind::Eq | TokenKind::Comma | TokenKind::Colon);
        closers.iter().any(|w| self.at_word(w)) && !continues
    }

    fn at_field_start(&self) -> bool {
        self.at_ident() && matches!(self.nth(1), TokenKind::Dot | TokenKind::Eq)
    }

    fn unclosed_brace(&mut self, open: Span) {
        let (at, label) = if self.at_eof() {
            (self.after_prev(), "the file ends here".to_string())
        } else {
            (self.peek().span, format!("expected `}}` before {}", self.peek().kind))
        };
        let d = Diagnostic::error(codes::UNCLOSED_DELIMITER, "unclosed `{`", open, "this `{` has no matching `}`")
            .with_secondary(at, label)
            .with_help("add the missing `}`");
        self.report(d);
    }

    // --- Items -------------------------------------------------------------------------------

    fn items(&mut self) -> Vec<Item> {
        let mut items = Vec::new();
        while !self.at_eof() {
            if self.at(&TokenKind::RBrace) {
                self.unmatched_close();
                continue;
            }
            let start = self.peek().span;
            let start_pos = self.pos;
            let item = match self.item() {
                Ok(item) => item,
                Err(Reported) => {
                    self.sync_item(start_pos);
                    Item::Error(self.span_from(start))
                }
            };
            items.push(item);
        }
        items
    }

    fn item(&mut self) -> PResult<Item> {
        let TokenKind::Ident(word) = &self.peek().kind else {
            return Err(self.expected_item());
        };
        match word.as_str() {
            "import" => self.import().map(Item::Import),
            "schema" => self.schema().map(Item::Schema),
            "instance" => self.instance().map(Item::Instance),
            "rule" => self.rule().map(Item::Rule),
            "problem" => self.problem().map(Item::Problem),
            _ => Err(self.expected_item()),
        }
    }

    fn expected_item(&mut self) -> Reported {
        let token = self.peek().clone();
        let mut d = Diagnostic::error(
            codes::EXPECTED_ITEM,
            format!("expected an item, found {}", token.kind),
            token.span,
            "expected `schema`, `instance`, `rule`, `problem` or `import`",
        );
        if let TokenKind::Ident(word) = &token.kind {
            if let Some(s) = did_you_mean(word, ITEM_KEYWORDS) {
                d = d.with_help(format!("did you mean `{s}`?"));
            }
        }
        self.report(d.with_note("a file is a sequence of `schema`, `instance`, `rule`, `problem` and `import` items"))
    }

    fn unmatched_close(&mut self) {
        let span = self.bump().span;
        let d = Diagnostic::error(codes::UNMATCHED_CLOSE, "unmatched `}`", span, "nothing to close here")
            .with_help("remove this `}`, or look for a `{` that was closed too early");
        self.report(d);
    }

    fn import(&mut self) -> PResult<Import> {
        let start = self.bump().span;
        let path = self.string_lit("a file name in double quotes")?;
        Ok(Import { path, span: self.span_from(start) })
    }

    pub(crate) fn string_lit(&mut self, what: &str) -> PResult<StringLit> {
        if let TokenKind::Str(value) = &self.peek().kind {
            let value = value.clone();
            let span = self.bump().span;
            return Ok(StringLit { value, span });
        }
        Err(self.error_expected(what, None))
    }

    /// Parses `: Schema` after an item name, if present; `NAME Schema {` is reported and read
    /// as if the `:` were there.
    pub(crate) fn schema_annotation(&mut self, kind: &str, name: &Ident) -> PResult<Option<Ident>> {
        if self.eat(&TokenKind::Colon) {
            return self.ident("a schema name").map(Some);
        }
        if self.at_ident() && self.nth(1) == &TokenKind::LBrace {
            let schema = self.ident("a schema name")?;
            let d = Diagnostic::error(
                codes::UNEXPECTED_TOKEN,
                format!("expected `:` before the schema name `{}`", schema.text),
                Span::point(self.file, schema.span.start as usize),
                "expected `:`",
            )
            .with_help(format!("write `{kind} {} : {} {{ ... }}`", name.text, schema.text));
            self.report(d);
            return Ok(Some(schema));
        }
        Ok(None)
    }

    /// Reports an item that needs `: Schema` and lacks it.
    pub(crate) fn missing_schema(&mut self, kind: &str, name: &Ident) {
        let d = Diagnostic::error(
            codes::UNEXPECTED_TOKEN,
            format!("expected `:` and a schema name after `{kind} {}`", name.text),
            self.after_prev(),
            "expected `: Schema`",
        )
        .with_help(format!("write `{kind} {} : SchemaName {{ ... }}`", name.text));
        self.report(d);
    }
}

/// Formats `["a", "b"]` as "`a`, `b`".
pub(crate) fn quoted_list(words: &[&str]) -> String {
    let quoted: Vec<String> = words.iter().map(|w| format!("`{w}`")).collect();
    quoted.join(", ")
}

#[cfg(test)]
mod tests;
