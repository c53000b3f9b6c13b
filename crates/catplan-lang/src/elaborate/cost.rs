//! A rule's `cost`: a number (finite, zero or more), or an expression over the match's values
//! (`cost ?d`), evaluated per match; a match where it fails or is negative is not applicable.

use super::context::Cx;
use super::expr::{self, Env};
use super::presentation::Scope;
use crate::ast;
use crate::diagnostic::{codes, Diagnostic};
use catplan_core::expr::EvalError;
use catplan_core::{Rule, Value};

/// Sets `rule`'s cost from its `cost` clause; false (reported) if the cost is not valid.
pub(crate) fn elaborate(cx: &mut Cx<'_>, scope: &mut Scope<'_>, env: &Env<'_>, e: &ast::Expr, rule: &mut Rule) -> bool {
    let Some(x) = expr::number(cx, scope, env, e) else { return false };
    let constant = match x.eval(&|_, _| None) {
        Ok(Value::Int(n)) => n as f64,
        Ok(Value::Float(f)) => f,
        // Reads the match's values: evaluated per match, with no lower bound known but 0.
        Err(EvalError::Unknown) => {
            rule.cost_expr = Some(x);
            rule.cost = 0.0;
            return true;
        }
        Ok(_) | Err(_) => f64::NAN,
    };
    if constant.is_finite() && constant >= 0.0 {
        rule.cost = constant;
        return true;
    }
    let label = if constant.is_nan() { "not a number" } else { "negative" };
    cx.report(
        Diagnostic::error(codes::BAD_COST, format!("a rule's cost cannot be {}", cx.text(e.span())), e.span(), label)
            .with_help("costs are finite numbers, zero or more; the planner adds them up along a plan"),
    );
    false
}
