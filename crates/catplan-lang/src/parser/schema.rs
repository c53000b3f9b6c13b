//! Parsing `schema NAME [extends A, B] { ... }` and its declarations.

use super::{ListStyle, PResult, Parser, Reported, Sep};
use crate::ast::{
    AttrDecl, AttrTypeDecl, DerivedDecl, EqDecl, HomDecl, Ident, ObDecl, Path, PrimType, Schema, SchemaDecl, UniqueDecl,
};
use crate::diagnostic::{codes, Diagnostic};
use crate::suggest::did_you_mean;
use crate::token::TokenKind;

/// The keywords that start a schema declaration.
pub(crate) const SCHEMA_KEYWORDS: [&str; 7] = ["ob", "hom", "attrtype", "attr", "eq", "unique", "derived"];

const HOM_HELP: &str = "a morphism is declared as `hom name : Domain -> Codomain`";
const ATTR_HELP: &str = "an attribute is declared as `attr name : Object -> AttrType`";

impl Parser {
    pub(crate) fn schema(&mut self) -> PResult<Schema> {
        let start = self.bump().span;
        let name = self.ident("a schema name")?;
        let mut extends = Vec::new();
        if self.at_word("extends") {
            self.bump();
            extends = self.ident_list("a schema name")?;
        }
        let style = ListStyle { sep: Sep::Free, closers: &[], keywords: &SCHEMA_KEYWORDS };
        let (decls, _) = self.braced(style, Parser::schema_decl, |s| Some(SchemaDecl::Error(s)))?;
        Ok(Schema { name, extends, decls, span: self.span_from(start) })
    }

    fn schema_decl(&mut self) -> PResult<SchemaDecl> {
        let TokenKind::Ident(word) = &self.peek().kind else {
            return Err(self.unknown_keyword(codes::UNKNOWN_SCHEMA_DECL, "schema declaration", &SCHEMA_KEYWORDS));
        };
        match word.as_str() {
            "ob" => self.ob_decl().map(SchemaDecl::Ob),
            "hom" => self.hom_decl().map(SchemaDecl::Hom),
            "attrtype" => self.attrtype_decl().map(SchemaDecl::AttrType),
            "attr" => self.attr_decl().map(SchemaDecl::Attr),
            "eq" => self.eq_decl().map(SchemaDecl::Eq),
            "unique" => self.unique_decl().map(SchemaDecl::Unique),
            "derived" => self.derived_decl().map(SchemaDecl::Derived),
            _ => Err(self.unknown_keyword(codes::UNKNOWN_SCHEMA_DECL, "schema declaration", &SCHEMA_KEYWORDS)),
        }
    }

    /// `derived R { clauses }`, the clauses as a rule's.
    fn derived_decl(&mut self) -> PResult<DerivedDecl> {
        let start = self.bump().span;
        let relation = self.ident("the derived relation's object type")?;
        let clauses = self.rule_body()?;
        Ok(DerivedDecl { relation, clauses, span: self.span_from(start) })
    }

    fn ob_decl(&mut self) -> PResult<ObDecl> {
        let start = self.bump().span;
        let names = self.ident_list("an object name")?;
        Ok(ObDecl { names, span: self.span_from(start) })
    }

    /// Parses `names : Dom -> Codom`, shared by `hom` and `attr`.
    fn arrow_decl(&mut self, what: &str, help: &str) -> PResult<(Vec<Ident>, Ident, Ident)> {
        let names = self.ident_list(what)?;
        self.expect_or_help(&TokenKind::Colon, "`:`", help)?;
        let dom = self.ident("a domain object")?;
        self.expect_or_help(&TokenKind::Arrow, "`->`", help)?;
        let codom = self.ident("a codomain")?;
        Ok((names, dom, codom))
    }

    fn hom_decl(&mut self) -> PResult<HomDecl> {
        let start = self.bump().span;
        let (names, dom, codom) = self.arrow_decl("a morphism name", HOM_HELP)?;
        Ok(HomDecl { names, dom, codom, span: self.span_from(start) })
    }

    fn attr_decl(&mut self) -> PResult<AttrDecl> {
        let start = self.bump().span;
        let (names, dom, codom) = self.arrow_decl("an attribute name", ATTR_HELP)?;
        Ok(AttrDecl { names, dom, codom, span: self.span_from(start) })
    }

    fn attrtype_decl(&mut self) -> PResult<AttrTypeDecl> {
        let start = self.bump().span;
        let name = self.ident("an attribute type name")?;
        let help = "an attribute type says which values it holds: `attrtype Name = String`";
        self.expect_or_help(&TokenKind::Eq, "`=`", help)?;
        let ty = self.ident("`String`, `Int`, `Float` or `Bool`")?;
        let Some(prim) = PrimType::from_name(&ty.text) else {
            return Err(self.unknown_prim(&ty));
        };
        Ok(AttrTypeDecl { name, prim, prim_span: ty.span, span: self.span_from(start) })
    }

    fn unknown_prim(&mut self, ty: &Ident) -> Reported {
        let names = PrimType::ALL.map(PrimType::name);
        let mut d = Diagnostic::error(
            codes::UNKNOWN_ATTR_TYPE,
            format!("unknown value type `{}`", ty.text),
            ty.span,
            "not a value type",
        );
        d = match did_you_mean(&ty.text, names) {
            Some(s) => d.with_help(format!("did you mean `{s}`?")),
            None => d.with_help("the value types are `String`, `Int`, `Float` and `Bool`"),
        };
        self.report(d)
    }

    fn eq_decl(&mut self) -> PResult<EqDecl> {
        let start = self.bump().span;
        let name = self.ident("an equation name")?;
        let help = "a path equation reads `eq Name: f.g = h`";
        self.expect_or_help(&TokenKind::Colon, "`:` after the equation's name", help)?;
        let mut lhs = self.path("a morphism name")?;
        let mut domain = None;
        if self.eat(&TokenKind::Colon) {
            domain = Some(self.single_name(lhs)?);
            lhs = self.path("a morphism name")?;
        }
        self.expect_or_help(&TokenKind::Eq, "`=`", help)?;
        let rhs = self.path("a morphism name")?;
        Ok(EqDecl { name, domain, lhs, rhs, span: self.span_from(start) })
    }

    /// Returns the only name of `path`, or reports that a single object name was expected.
    fn single_name(&mut self, mut path: Path) -> PResult<Ident> {
        if path.segments.len() == 1 {
            return Ok(path.segments.remove(0));
        }
        let d = Diagnostic::error(
            codes::UNEXPECTED_TOKEN,
            "expected an object name before the second `:`",
            path.span,
            "a path, not an object name",
        )
        .with_help("the explicit form is `eq Name: Object: f.g = h`");
        Err(self.report(d))
    }

    /// Parses `name (. name)*`.
    pub(crate) fn path(&mut self, what: &str) -> PResult<Path> {
        let first = self.ident(what)?;
        let start = first.span;
        let mut segments = vec![first];
        while self.eat(&TokenKind::Dot) {
            segments.push(self.ident("a morphism or attribute name after `.`")?);
        }
        Ok(Path { segments, span: self.span_from(start) })
    }

    fn unique_decl(&mut self) -> PResult<UniqueDecl> {
        let start = self.bump().span;
        let ob = self.ident("an object name")?;
        let help = "a uniqueness constraint reads `unique Ob(leg1, leg2)`";
        let open = self.expect_or_help(&TokenKind::LParen, "`(`", help)?;
        let legs = self.ident_list("a morphism name")?;
        self.close_paren(open)?;
        Ok(UniqueDecl { ob, legs, span: self.span_from(start) })
    }

    /// Consumes `)` or reports the `(` it should close.
    pub(crate) fn close_paren(&mut self, open: crate::span::Span) -> PResult<()> {
        if self.eat(&TokenKind::RParen) {
            return Ok(());
        }
        let found = if self.at_line_start() { "end of line".to_string() } else { self.peek().kind.to_string() };
        let at = if self.at_line_start() { self.after_prev() } else { self.peek().span };
        let d =
            Diagnostic::error(codes::UNCLOSED_DELIMITER, format!("expected `)`, found {found}"), at, "expected `)`")
                .with_secondary(open, "to close this `(`");
        Err(self.report(d))
    }
}
