//! Parsing `rule NAME [: Schema] { ... }` and its clauses.

use super::{ListStyle, PResult, Parser, Sep};
use crate::ast::{
    Block, BlockKind, CostClause, ForallClause, NonmonicClause, Rule, RuleClause, SetClause, WhereClause,
};
use crate::diagnostic::{codes, Diagnostic};
use crate::span::Span;
use crate::token::TokenKind;

/// The keywords that start a rule clause.
pub(crate) const RULE_KEYWORDS: [&str; 9] =
    ["keep", "delete", "add", "forbid", "where", "set", "nonmonic", "cost", "forall"];

/// The keywords that start a clause of a `forall` block.
const FORALL_KEYWORDS: [&str; 6] = ["keep", "delete", "add", "forbid", "where", "set"];

impl Parser {
    pub(crate) fn rule(&mut self) -> PResult<Rule> {
        let start = self.bump().span;
        let name = self.ident("a rule name")?;
        let schema = self.schema_annotation("rule", &name)?;
        let clauses = self.rule_body()?;
        let rule = Rule { name, schema, clauses, span: self.span_from(start) };
        self.check_single_cost(&rule);
        Ok(rule)
    }

    /// `{ clauses }` of a rule (or a derivation).
    pub(crate) fn rule_body(&mut self) -> PResult<Vec<RuleClause>> {
        let style = ListStyle { sep: Sep::Free, closers: &[], keywords: &RULE_KEYWORDS };
        let (clauses, _) = self.braced(style, Parser::rule_clause, |s| Some(RuleClause::Error(s)))?;
        Ok(clauses)
    }

    fn rule_clause(&mut self) -> PResult<RuleClause> {
        let kind = match &self.peek().kind {
            TokenKind::Ident(w) => w.clone(),
            _ => String::new(),
        };
        match kind.as_str() {
            "keep" => self.block(BlockKind::Keep, &RULE_KEYWORDS).map(RuleClause::Block),
            "delete" => self.block(BlockKind::Delete, &RULE_KEYWORDS).map(RuleClause::Block),
            "add" => self.block(BlockKind::Add, &RULE_KEYWORDS).map(RuleClause::Block),
            "forbid" => self.block(BlockKind::Forbid, &RULE_KEYWORDS).map(RuleClause::Block),
            "where" => self.where_clause().map(RuleClause::Where),
            "set" => self.set_clause().map(RuleClause::Set),
            "nonmonic" => self.nonmonic_clause().map(RuleClause::Nonmonic),
            "cost" => self.cost_clause().map(RuleClause::Cost),
            "forall" => self.forall_clause().map(RuleClause::Forall),
            _ => Err(self.unknown_keyword(codes::UNKNOWN_RULE_CLAUSE, "rule clause", &RULE_KEYWORDS)),
        }
    }

    /// `forall { ... }`: pattern blocks, `where` and `set` (no `cost`, `nonmonic` or nested
    /// `forall`: E0115).
    fn forall_clause(&mut self) -> PResult<ForallClause> {
        let keyword_span = self.bump().span;
        let style = ListStyle { sep: Sep::Free, closers: &[], keywords: &RULE_KEYWORDS };
        let (clauses, _) = self.braced(style, Parser::forall_part, |s| Some(RuleClause::Error(s)))?;
        Ok(ForallClause { keyword_span, clauses, span: self.span_from(keyword_span) })
    }

    fn forall_part(&mut self) -> PResult<RuleClause> {
        let word = match &self.peek().kind {
            TokenKind::Ident(w) => w.clone(),
            _ => String::new(),
        };
        if !FORALL_KEYWORDS.contains(&word.as_str()) && RULE_KEYWORDS.contains(&word.as_str()) {
            let d = Diagnostic::error(
                codes::NOT_IN_FORALL,
                format!("`{word}` cannot be part of a `forall` block"),
                self.peek().span,
                "not allowed here",
            )
            .with_help("a `forall` block holds `keep`, `delete`, `add`, `forbid`, `where` and `set`; `cost` and `nonmonic` belong to the rule");
            return Err(self.report(d));
        }
        if word.is_empty() || !FORALL_KEYWORDS.contains(&word.as_str()) {
            return Err(self.unknown_keyword(codes::UNKNOWN_RULE_CLAUSE, "forall clause", &FORALL_KEYWORDS));
        }
        self.rule_clause()
    }

    /// Parses `keyword { body }` for a pattern block; `closers` end a block missing its `}`.
    pub(crate) fn block(&mut self, kind: BlockKind, closers: &'static [&'static str]) -> PResult<Block> {
        let keyword_span = self.bump().span;
        let body = self.body(closers)?;
        Ok(Block { kind, keyword_span, span: keyword_span.to(body.span), body })
    }

    /// `where EXPR`, in a rule or a problem.
    pub(crate) fn where_clause(&mut self) -> PResult<WhereClause> {
        let start = self.bump().span;
        let expr = self.expr()?;
        Ok(WhereClause { expr, span: self.span_from(start) })
    }

    fn set_clause(&mut self) -> PResult<SetClause> {
        let start = self.bump().span;
        let help = "an update reads `set x.attr = expression`";
        if self.at(&TokenKind::Question) {
            let d = Diagnostic::error(
                codes::UNEXPECTED_TOKEN,
                "cannot `set` an attribute variable",
                self.var_span(),
                "a variable, not an attribute",
            )
            .with_help("set the attribute that holds the value instead, as in `set r.battery = ?b - 1`");
            return Err(self.report(d));
        }
        if !self.at_ident() && !self.at(&TokenKind::At) {
            return Err(self.error_expected("an attribute path such as `x.battery`", Some(help)));
        }
        let target = self.path_term()?;
        self.expect_or_help(&TokenKind::Eq, "`=`", help)?;
        let value = self.expr()?;
        Ok(SetClause { target, value, span: self.span_from(start) })
    }

    /// Returns the span of `?name` at the cursor (just the `?` if no name follows).
    fn var_span(&self) -> Span {
        match self.nth(1) {
            TokenKind::Ident(_) => self.peek().span.to(self.nth_span(1)),
            _ => self.peek().span,
        }
    }

    fn nonmonic_clause(&mut self) -> PResult<NonmonicClause> {
        let start = self.bump().span;
        let names = self.adjacent_ident_list("a generator name")?;
        Ok(NonmonicClause { names, span: self.span_from(start) })
    }

    fn cost_clause(&mut self) -> PResult<CostClause> {
        let start = self.bump().span;
        let help = "a rule's cost is a number or an expression over the match's values, as in `cost 1` or `cost ?d`";
        if self.at_line_start() {
            return Err(self.error_expected("a cost", Some(help)));
        }
        let value = self.expr()?;
        Ok(CostClause { value, span: self.span_from(start) })
    }

    fn check_single_cost(&mut self, rule: &Rule) {
        let costs: Vec<Span> = rule
            .clauses
            .iter()
            .filter_map(|c| match c {
                RuleClause::Cost(c) => Some(c.span),
                _ => None,
            })
            .collect();
        for &again in costs.iter().skip(1) {
            self.duplicate_clause("cost", again, costs[0]);
        }
    }

    /// Reports a clause that may appear once, pointing at both occurrences.
    pub(crate) fn duplicate_clause(&mut self, keyword: &str, again: Span, first: Span) {
        let d =
            Diagnostic::error(codes::DUPLICATE_CLAUSE, format!("`{keyword}` given twice"), again, "second occurrence")
                .with_secondary(first, "first given here")
                .with_help(format!("keep one `{keyword}` clause"));
        self.report(d);
    }
}
