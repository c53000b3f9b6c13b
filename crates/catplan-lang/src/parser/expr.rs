//! Parsing expressions of `where` guards and `set` updates, by precedence climbing.
//!
//! Loosest first: `or`, `and`, `not`, comparisons (which do not chain), `+ -`, `* /`, unary
//! `-`, then atoms: `?var`, literals, `true`/`false`, paths and parentheses.

use super::{PResult, Parser};
use crate::ast::{BinaryExpr, BinaryOp, Expr, LitValue, Literal, UnaryExpr, UnaryOp};
use crate::diagnostic::{codes, Diagnostic};
use crate::token::TokenKind;

const OPERAND: &str = "an expression (a `?variable`, a number, a string, `true`, `false`, a path or `(`)";

impl Parser {
    /// Parses an expression.
    pub(crate) fn expr(&mut self) -> PResult<Expr> {
        self.nested(|p| p.binary_level(1))
    }

    /// Parses operators of precedence `level` and tighter (1 = `or` ... 5 = `*`).
    fn binary_level(&mut self, level: u8) -> PResult<Expr> {
        if level > 5 {
            return self.unary();
        }
        if level == 3 {
            return self.comparison();
        }
        let operand = |p: &mut Parser| if level == 2 { p.not_expr() } else { p.binary_level(level + 1) };
        let mut lhs = operand(self)?;
        // Each operator of a chain deepens the (left-leaning) tree, so it counts as a level.
        let outer = self.depth;
        let result = loop {
            let Some(op) = self.binary_op().filter(|op| op.precedence() == level) else { break Ok(lhs) };
            if let Err(e) = self.deeper() {
                break Err(e);
            }
            self.bump();
            match operand(self) {
                Ok(rhs) => lhs = binary(op, lhs, rhs),
                Err(e) => break Err(e),
            }
        };
        self.depth = outer;
        result
    }

    /// Parses `not e` (binding looser than comparisons) or a comparison.
    fn not_expr(&mut self) -> PResult<Expr> {
        if !self.at_word("not") {
            return self.binary_level(3);
        }
        let start = self.bump().span;
        let operand = self.nested(Parser::not_expr)?;
        let span = start.to(operand.span());
        Ok(Expr::Unary(UnaryExpr { op: UnaryOp::Not, operand: Box::new(operand), span }))
    }

    /// Parses `sum [cmp sum]`, reporting `=` for `==` and chained comparisons.
    fn comparison(&mut self) -> PResult<Expr> {
        let lhs = self.binary_level(4)?;
        let Some(op) = self.comparison_op() else { return Ok(lhs) };
        self.bump();
        let rhs = self.binary_level(4)?;
        let expr = binary(op, lhs, rhs);
        if self.comparison_op().is_some() && !self.at_line_start() {
            let d = Diagnostic::error(
                codes::CHAINED_COMPARISON,
                "comparisons cannot be chained",
                self.peek().span,
                "second comparison",
            )
            .with_help("split it with `and`: `a < b and b < c`");
            return Err(self.report(d));
        }
        Ok(expr)
    }

    /// Returns the comparison at the cursor; a lone `=` is reported and read as `==`.
    fn comparison_op(&mut self) -> Option<BinaryOp> {
        if self.at(&TokenKind::Eq) && !self.at_line_start() {
            let d = Diagnostic::error(codes::ASSIGN_IN_EXPR, "`=` in an expression", self.peek().span, "use `==` here")
                .with_help("equality is tested with `==`; `=` only appears in equations and `set`");
            self.report(d);
            return Some(BinaryOp::Eq);
        }
        self.binary_op().filter(|op| op.is_comparison())
    }

    fn binary_op(&self) -> Option<BinaryOp> {
        Some(match &self.peek().kind {
            TokenKind::Ident(w) if w == "or" => BinaryOp::Or,
            TokenKind::Ident(w) if w == "and" => BinaryOp::And,
            TokenKind::EqEq => BinaryOp::Eq,
            TokenKind::NotEq => BinaryOp::Ne,
            TokenKind::Lt => BinaryOp::Lt,
            TokenKind::Le => BinaryOp::Le,
            TokenKind::Gt => BinaryOp::Gt,
            TokenKind::Ge => BinaryOp::Ge,
            TokenKind::Plus => BinaryOp::Add,
            TokenKind::Minus => BinaryOp::Sub,
            TokenKind::Star => BinaryOp::Mul,
            TokenKind::Slash => BinaryOp::Div,
            _ => return None,
        })
    }

    /// Parses unary minus (folded into a number literal that follows it) and atoms.
    fn unary(&mut self) -> PResult<Expr> {
        if !self.at(&TokenKind::Minus) {
            return self.atom();
        }
        if matches!(self.nth(1), TokenKind::Int(_) | TokenKind::Float(_)) {
            return self.number_or_string().map(Expr::Lit);
        }
        let start = self.bump().span;
        let operand = self.nested(Parser::unary)?;
        let span = start.to(operand.span());
        Ok(Expr::Unary(UnaryExpr { op: UnaryOp::Neg, operand: Box::new(operand), span }))
    }

    fn atom(&mut self) -> PResult<Expr> {
        let token = self.peek().clone();
        match &token.kind {
            TokenKind::Ident(w) if w == "true" || w == "false" => {
                self.bump();
                Ok(Expr::Lit(Literal { value: LitValue::Bool(w == "true"), span: token.span }))
            }
            TokenKind::Ident(_) | TokenKind::At => self.path_term().map(Expr::Path),
            TokenKind::Question => self.attr_var().map(Expr::Var),
            TokenKind::Str(_) | TokenKind::Int(_) | TokenKind::Float(_) => self.number_or_string().map(Expr::Lit),
            TokenKind::LParen => {
                let open = self.bump().span;
                let inner = self.expr()?;
                self.close_paren(open)?;
                Ok(inner)
            }
            _ => Err(self.error_expected(OPERAND, None)),
        }
    }
}

fn binary(op: BinaryOp, lhs: Expr, rhs: Expr) -> Expr {
    let span = lhs.span().to(rhs.span());
    Expr::Binary(BinaryExpr { op, lhs: Box::new(lhs), rhs: Box::new(rhs), span })
}
