//! Expressions over attribute variables: the guards (`where ?b >= 10`) and computed values
//! (`set x.charge = ?b - 1`) of rewrite rules.

use crate::schema::AttrTypeId;
use crate::value::Value;
use std::sync::Arc;
use thiserror::Error;

/// A binary operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinOp {
    /// `+` (numbers; also joins strings).
    Add,
    /// `-`.
    Sub,
    /// `*`.
    Mul,
    /// `/` (integer division on integers).
    Div,
    /// `==`.
    Eq,
    /// `!=`.
    Ne,
    /// `<`.
    Lt,
    /// `<=`.
    Le,
    /// `>`.
    Gt,
    /// `>=`.
    Ge,
    /// `and`.
    And,
    /// `or`.
    Or,
}

/// A unary operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UnOp {
    /// Arithmetic negation.
    Neg,
    /// Boolean negation.
    Not,
}

/// An expression over a rule's attribute variables.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// A constant.
    Const(Value),
    /// A variable of the rule's left-hand side, by attribute type and index.
    Var(AttrTypeId, u32),
    /// A unary operation.
    Unary(UnOp, Box<Expr>),
    /// A binary operation.
    Binary(BinOp, Box<Expr>, Box<Expr>),
}

/// Why an expression has no value.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum EvalError {
    /// A variable is unbound or bound to an unknown value.
    #[error("variable has no known value")]
    Unknown,
    /// The operator does not apply to these values.
    #[error("cannot apply `{op}` to {a} and {b}")]
    Type {
        /// The operator.
        op: &'static str,
        /// The first operand.
        a: String,
        /// The second operand (empty for unary).
        b: String,
    },
    /// Division by zero or overflow.
    #[error("arithmetic error: {0}")]
    Arithmetic(&'static str),
}

impl Expr {
    /// Evaluates the expression, looking variables up with `var`.
    ///
    /// # Errors
    /// Unknown variables, ill-typed operands, division by zero and overflow.
    pub fn eval(&self, var: &dyn Fn(AttrTypeId, u32) -> Option<Value>) -> Result<Value, EvalError> {
        match self {
            Expr::Const(v) => Ok(v.clone()),
            Expr::Var(t, i) => match var(*t, *i) {
                Some(Value::Var(_)) | None => Err(EvalError::Unknown),
                Some(v) => Ok(v),
            },
            Expr::Unary(op, e) => {
                let v = e.eval(var)?;
                match (op, &v) {
                    (UnOp::Neg, Value::Int(i)) => {
                        i.checked_neg().map(Value::Int).ok_or(EvalError::Arithmetic("overflow"))
                    }
                    (UnOp::Neg, Value::Float(f)) => Ok(Value::Float(-f)),
                    (UnOp::Not, Value::Bool(b)) => Ok(Value::Bool(!b)),
                    _ => Err(EvalError::Type {
                        op: if *op == UnOp::Neg { "-" } else { "not" },
                        a: v.to_string(),
                        b: String::new(),
                    }),
                }
            }
            Expr::Binary(op, a, b) => binary(*op, a.eval(var)?, b.eval(var)?),
        }
    }

    /// Whether the expression holds (a guard): it evaluates to `true`.
    pub fn holds(&self, var: &dyn Fn(AttrTypeId, u32) -> Option<Value>) -> bool {
        matches!(self.eval(var), Ok(Value::Bool(true)))
    }
}

fn op_name(op: BinOp) -> &'static str {
    match op {
        BinOp::Add => "+",
        BinOp::Sub => "-",
        BinOp::Mul => "*",
        BinOp::Div => "/",
        BinOp::Eq => "==",
        BinOp::Ne => "!=",
        BinOp::Lt => "<",
        BinOp::Le => "<=",
        BinOp::Gt => ">",
        BinOp::Ge => ">=",
        BinOp::And => "and",
        BinOp::Or => "or",
    }
}

fn binary(op: BinOp, a: Value, b: Value) -> Result<Value, EvalError> {
    use Value::*;
    let type_err = |a: &Value, b: &Value| EvalError::Type { op: op_name(op), a: a.to_string(), b: b.to_string() };
    let as_f = |v: &Value| match v {
        Int(i) => Some(*i as f64),
        Float(f) => Some(*f),
        _ => None,
    };
    match op {
        BinOp::Eq => return Ok(Bool(a == b || matches!((as_f(&a), as_f(&b)), (Some(x), Some(y)) if x == y))),
        BinOp::Ne => return binary(BinOp::Eq, a, b).map(|v| Bool(v == Bool(false))),
        BinOp::And | BinOp::Or => {
            return match (&a, &b) {
                (Bool(x), Bool(y)) => Ok(Bool(if op == BinOp::And { *x && *y } else { *x || *y })),
                _ => Err(type_err(&a, &b)),
            }
        }
        _ => {}
    }
    match (&a, &b) {
        (Int(x), Int(y)) => {
            let (x, y) = (*x, *y);
            let r = match op {
                BinOp::Add => x.checked_add(y),
                BinOp::Sub => x.checked_sub(y),
                BinOp::Mul => x.checked_mul(y),
                BinOp::Div if y == 0 => return Err(EvalError::Arithmetic("division by zero")),
                BinOp::Div => x.checked_div(y),
                BinOp::Lt => return Ok(Bool(x < y)),
                BinOp::Le => return Ok(Bool(x <= y)),
                BinOp::Gt => return Ok(Bool(x > y)),
                BinOp::Ge => return Ok(Bool(x >= y)),
                _ => unreachable!("handled above"),
            };
            r.map(Int).ok_or(EvalError::Arithmetic("overflow"))
        }
        (Str(x), Str(y)) => match op {
            BinOp::Add => Ok(Str(Arc::from(format!("{x}{y}").as_str()))),
            BinOp::Lt => Ok(Bool(x < y)),
            BinOp::Le => Ok(Bool(x <= y)),
            BinOp::Gt => Ok(Bool(x > y)),
            BinOp::Ge => Ok(Bool(x >= y)),
            _ => Err(type_err(&a, &b)),
        },
        _ => match (as_f(&a), as_f(&b)) {
            (Some(x), Some(y)) => Ok(match op {
                BinOp::Add => Float(x + y),
                BinOp::Sub => Float(x - y),
                BinOp::Mul => Float(x * y),
                BinOp::Div => Float(x / y),
                BinOp::Lt => Bool(x < y),
                BinOp::Le => Bool(x <= y),
                BinOp::Gt => Bool(x > y),
                BinOp::Ge => Bool(x >= y),
                _ => unreachable!("handled above"),
            }),
            _ => Err(type_err(&a, &b)),
        },
    }
}
