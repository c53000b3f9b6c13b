//! Interval evaluation of guards: what an expression can be when each number it reads lies
//! somewhere in an interval (the interval relaxation of Metric-FF and ENHSP). Every value the
//! expression takes on numbers inside the intervals is inside the result, so a guard that
//! can hold on some real values is reported satisfiable: the test never rules out more than
//! the real one does.

use catplan_core::{BinOp, Expr, UnOp, Value};

/// What an expression can be: a number in `[lo, hi]`, a truth value that may be false and/or
/// may be true, or anything (strings, unknown variables, operations not tracked).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Range {
    Num(f64, f64),
    Truth { may_false: bool, may_true: bool },
    Any,
}

/// Both truth values.
const EITHER: Range = Range::Truth { may_false: true, may_true: true };

impl Range {
    /// A number interval, or anything where the bounds make no sense (NaN).
    fn num(lo: f64, hi: f64) -> Range {
        if lo.is_nan() || hi.is_nan() {
            Range::Any
        } else {
            Range::Num(lo, hi)
        }
    }

    /// The truth values, anything counting as either.
    fn truth(self) -> Option<(bool, bool)> {
        match self {
            Range::Truth { may_false, may_true } => Some((may_false, may_true)),
            Range::Any => Some((true, true)),
            Range::Num(..) => None,
        }
    }
}

/// Whether a guard may hold, each variable (`Expr::Var(_, slot)`) ranging over `var(slot)`.
pub(super) fn may_hold(e: &Expr, var: &dyn Fn(u32) -> Range) -> bool {
    match eval(e, var) {
        Range::Truth { may_true, .. } => may_true,
        Range::Any => true,
        Range::Num(..) => false,
    }
}

/// The range of `e` (expressions are as deep as the parser lets them be, as in the core's
/// evaluator).
pub(super) fn eval(e: &Expr, var: &dyn Fn(u32) -> Range) -> Range {
    match e {
        Expr::Const(v) => constant(v),
        Expr::Var(_, slot) => var(*slot),
        Expr::Unary(op, a) => match (op, eval(a, var)) {
            (UnOp::Neg, Range::Num(lo, hi)) => Range::num(-hi, -lo),
            (UnOp::Not, Range::Truth { may_false, may_true }) => {
                Range::Truth { may_false: may_true, may_true: may_false }
            }
            (UnOp::Not, Range::Any) => EITHER,
            _ => Range::Any,
        },
        Expr::Binary(op, a, b) => binary(*op, eval(a, var), eval(b, var)),
    }
}

/// The range of a constant.
fn constant(v: &Value) -> Range {
    match v {
        Value::Int(i) => Range::Num(*i as f64, *i as f64),
        Value::Float(f) => Range::num(*f, *f),
        Value::Bool(b) => Range::Truth { may_false: !b, may_true: *b },
        _ => Range::Any,
    }
}

/// The range of a binary operation.
fn binary(op: BinOp, a: Range, b: Range) -> Range {
    use BinOp::*;
    match op {
        And | Or => {
            let (Some((af, at)), Some((bf, bt))) = (a.truth(), b.truth()) else { return Range::Any };
            if op == And {
                Range::Truth { may_false: af || bf, may_true: at && bt }
            } else {
                Range::Truth { may_false: af && bf, may_true: at || bt }
            }
        }
        _ => {
            let (Range::Num(al, ah), Range::Num(bl, bh)) = (a, b) else {
                return if matches!(op, Eq | Ne | Lt | Le | Gt | Ge) { EITHER } else { Range::Any };
            };
            arithmetic(op, (al, ah), (bl, bh))
        }
    }
}

/// The range of an operation on two number intervals.
fn arithmetic(op: BinOp, (al, ah): (f64, f64), (bl, bh): (f64, f64)) -> Range {
    use BinOp::*;
    let cmp = |may_true: bool, may_false: bool| Range::Truth { may_false, may_true };
    let point_equal = al == ah && bl == bh && al == bl;
    match op {
        Add => Range::num(al + bl, ah + bh),
        Sub => Range::num(al - bh, ah - bl),
        Mul => {
            let p = [al * bl, al * bh, ah * bl, ah * bh];
            if p.iter().any(|x| x.is_nan()) {
                return Range::Any;
            }
            Range::num(
                p.iter().copied().fold(f64::INFINITY, f64::min),
                p.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            )
        }
        // Integer division rounds, and a divisor may be 0: not tracked.
        Div => Range::Any,
        Lt => cmp(al < bh, ah >= bl),
        Le => cmp(al <= bh, ah > bl),
        Gt => cmp(ah > bl, al <= bh),
        Ge => cmp(ah >= bl, al < bh),
        Eq => cmp(al <= bh && bl <= ah, !point_equal),
        Ne => cmp(!point_equal, al <= bh && bl <= ah),
        And | Or => Range::Any,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use catplan_core::AttrTypeId;

    fn var() -> Expr {
        Expr::Var(AttrTypeId(0), 0)
    }

    fn int(i: i64) -> Expr {
        Expr::Const(Value::Int(i))
    }

    fn bin(op: BinOp, a: Expr, b: Expr) -> Expr {
        Expr::Binary(op, Box::new(a), Box::new(b))
    }

    #[test]
    fn a_guard_holds_where_some_value_in_the_interval_satisfies_it() {
        let ge1 = bin(BinOp::Ge, var(), int(1));
        assert!(!may_hold(&ge1, &|_| Range::Num(0.0, 0.0)));
        assert!(may_hold(&ge1, &|_| Range::Num(0.0, 1.0)));
        let lt4 = bin(BinOp::Lt, bin(BinOp::Sub, var(), int(1)), int(3));
        assert!(!may_hold(&lt4, &|_| Range::Num(4.0, 9.0)));
        assert!(may_hold(&lt4, &|_| Range::Num(3.0, 9.0)));
        let both = bin(BinOp::And, ge1.clone(), bin(BinOp::Le, var(), int(0)));
        assert!(!may_hold(&both, &|_| Range::Num(0.0, 0.0)));
        assert!(may_hold(&both, &|_| Range::Num(0.0, 1.0)), "the relaxation does not tie a variable's two reads");
        assert!(may_hold(&ge1, &|_| Range::Any));
        let not = Expr::Unary(UnOp::Not, Box::new(ge1));
        assert!(!may_hold(&not, &|_| Range::Num(2.0, 5.0)));
    }
}
