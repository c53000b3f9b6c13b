//! Parsing presentations: instance items, `{ ... }` bodies, generators, equations and terms.

use super::{ListStyle, PResult, Parser, Reported, Sep};
use crate::ast::{
    AttrVar, Body, Equation, FieldEq, GenDecl, Ident, Instance, LitValue, Literal, PathStart, PathTerm, Stmt, Term,
};
use crate::diagnostic::{codes, Diagnostic};
use crate::span::Span;
use crate::token::TokenKind;

const TERM: &str = "a term (a name, `@label`, `?variable` or a literal)";

impl Parser {
    pub(crate) fn instance(&mut self) -> PResult<Instance> {
        let start = self.bump().span;
        let name = self.ident("an instance name")?;
        let schema = self.schema_annotation("instance", &name)?;
        if schema.is_none() {
            self.missing_schema("instance", &name);
        }
        let body = self.body(&[])?;
        Ok(Instance { name, schema, body, span: self.span_from(start) })
    }

    /// Parses `{ stmt; stmt ... }`; `closers` are the enclosing clause keywords.
    pub(crate) fn body(&mut self, closers: &'static [&'static str]) -> PResult<Body> {
        let (stmts, span) =
            self.braced(ListStyle { sep: Sep::Stmt, closers, keywords: &[] }, Parser::stmt, |s| Some(Stmt::Error(s)))?;
        Ok(Body { stmts, span })
    }

    fn stmt(&mut self) -> PResult<Stmt> {
        let is_gen = self.at_ident() && matches!(self.nth(1), TokenKind::Comma | TokenKind::Colon);
        if is_gen {
            return self.gen_decl().map(Stmt::Gen);
        }
        self.equation().map(Stmt::Eq)
    }

    fn gen_decl(&mut self) -> PResult<GenDecl> {
        let start = self.peek().span;
        let names = self.ident_list("a generator name")?;
        if let Some(literal) = names.iter().find(|n| n.text == "true" || n.text == "false") {
            let d = Diagnostic::error(
                codes::UNEXPECTED_TOKEN,
                format!("`{}` is a literal and cannot name a generator", literal.text),
                literal.span,
                "a literal",
            )
            .with_help("choose another name");
            return Err(self.report(d));
        }
        let help = "a generator is declared as `name : Type`, or `a, b : Type`";
        self.expect_or_help(&TokenKind::Colon, "`:`", help)?;
        let ty = self.ident("an object type")?;
        let mut fields = Vec::new();
        if self.at(&TokenKind::LBrace) {
            (fields, _) =
                self.braced(ListStyle { sep: Sep::Comma, closers: &[], keywords: &[] }, Parser::field_eq, |_| None)?;
        }
        Ok(GenDecl { names, ty, fields, span: self.span_from(start) })
    }

    fn field_eq(&mut self) -> PResult<FieldEq> {
        let path = self.path("a morphism or attribute name")?;
        let help = "a field reads `morphism = value`, as in `slice_of = bread`";
        self.expect_or_help(&TokenKind::Eq, "`=`", help)?;
        let value = self.term()?;
        let span = path.span.to(value.span());
        Ok(FieldEq { path, value, span })
    }

    fn equation(&mut self) -> PResult<Equation> {
        let lhs = self.term()?;
        if !self.at(&TokenKind::Eq) {
            return Err(self.equation_without_eq(&lhs));
        }
        self.bump();
        let rhs = self.term()?;
        let span = lhs.span().to(rhs.span());
        Ok(Equation { lhs, rhs, span })
    }

    fn equation_without_eq(&mut self, lhs: &Term) -> Reported {
        match lhs {
            Term::Path(PathTerm { start: PathStart::Gen(name), homs, .. }) if homs.is_empty() => {
                let help = format!(
                    "declare a generator with `{0} : Type`, or state an equation such as `{0}.f = value`",
                    name.text
                );
                self.error_expected("`:` or `=`", Some(&help))
            }
            _ => self.error_expected("`=`", Some("a statement is a generator `x : Type` or an equation `lhs = rhs`")),
        }
    }

    /// Parses a term: a path from a generator or `@label`, an attribute variable or a literal.
    pub(crate) fn term(&mut self) -> PResult<Term> {
        let token = self.peek().clone();
        match &token.kind {
            TokenKind::Ident(w) if w == "true" || w == "false" => {
                self.bump();
                Ok(Term::Lit(Literal { value: LitValue::Bool(w == "true"), span: token.span }))
            }
            TokenKind::Ident(_) | TokenKind::At => self.path_term().map(Term::Path),
            TokenKind::Question => self.attr_var().map(Term::Var),
            TokenKind::Str(_) | TokenKind::Int(_) | TokenKind::Float(_) | TokenKind::Minus => {
                self.number_or_string().map(Term::Lit)
            }
            _ => Err(self.error_expected(TERM, None)),
        }
    }

    /// Parses `x.f.g` or `@label.f.g`.
    pub(crate) fn path_term(&mut self) -> PResult<PathTerm> {
        let first = self.peek().span;
        let start = if self.eat(&TokenKind::At) {
            PathStart::Label(self.adjacent_ident("a label name after `@`")?)
        } else {
            PathStart::Gen(self.ident("a generator name")?)
        };
        let mut homs = Vec::new();
        while self.eat(&TokenKind::Dot) {
            homs.push(self.ident("a morphism or attribute name after `.`")?);
        }
        Ok(PathTerm { start, homs, span: self.span_from(first) })
    }

    /// Parses `?name`.
    pub(crate) fn attr_var(&mut self) -> PResult<AttrVar> {
        let start = self.bump().span;
        let name = self.adjacent_ident("a variable name after `?`")?;
        Ok(AttrVar { name, span: self.span_from(start) })
    }

    /// Parses a name that must follow the previous token without a line break.
    pub(crate) fn adjacent_ident(&mut self, what: &str) -> PResult<Ident> {
        if self.at_line_start() {
            return Err(self.error_expected(what, None));
        }
        self.ident(what)
    }

    /// Parses a string or a number, with an optional minus sign before a number.
    pub(crate) fn number_or_string(&mut self) -> PResult<Literal> {
        let start = self.peek().span;
        let negative = self.eat(&TokenKind::Minus);
        let token = self.peek().clone();
        let value = match token.kind {
            TokenKind::Str(s) if !negative => LitValue::Str(s),
            TokenKind::Int(n) => LitValue::Int(self.signed(n, negative, start.to(token.span))),
            TokenKind::Float(x) => LitValue::Float(if negative { -x } else { x }),
            _ => return Err(self.error_expected(if negative { "a number after `-`" } else { TERM }, None)),
        };
        self.bump();
        Ok(Literal { value, span: self.span_from(start) })
    }

    /// Converts an unsigned literal to `i64`, reporting one that does not fit.
    fn signed(&mut self, n: u64, negative: bool, span: Span) -> i64 {
        match (negative, i64::try_from(n)) {
            (false, Ok(v)) => v,
            (true, Ok(v)) => -v,
            (true, Err(_)) => i64::MIN,
            (false, Err(_)) => {
                let d = Diagnostic::error(
                    codes::INTEGER_TOO_LARGE,
                    "integer literal is too large",
                    span,
                    "larger than 9223372036854775807",
                )
                .with_note("integers are 64-bit signed, from -9223372036854775808 to 9223372036854775807");
                self.report(d);
                0
            }
        }
    }
}
