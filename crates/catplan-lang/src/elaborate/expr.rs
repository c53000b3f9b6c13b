//! Expressions of `where` guards and `set` values: from the AST to [`catplan_core::Expr`] over
//! the variables of a rule's precondition, with their types checked.

use super::context::{article, Cx};
use super::presentation::{Built, Scope};
use crate::ast::{self, BinaryOp, UnaryOp};
use crate::diagnostic::{codes, Diagnostic};
use crate::span::Span;
use crate::suggest::did_you_mean;
use catplan_core::{BinOp, Elaborated, Expr, PathValue, UnOp, Value, ValueType};

/// The elaborated sides of a rule that expressions read from.
pub(crate) struct Env<'a> {
    /// The precondition I.
    pub i: &'a Elaborated,
    /// How I was built.
    pub ib: &'a Built,
    /// The effect O.
    pub o: &'a Elaborated,
    /// How O was built.
    pub ob: &'a Built,
    /// The scope block paths in expressions are read in (a rule's `where`, a problem's).
    pub block: usize,
    /// Whose expressions these are.
    pub owner: Owner,
}

/// Who holds the expressions: a rule (its match binds the variables) or a problem's goal.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub(crate) enum Owner {
    /// A rule's `where` and `set`.
    Rule,
    /// A problem's `where`, over the goal pattern.
    Goal,
}

/// The static type of an expression; `Any` for attribute types without a primitive type.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
enum Ty {
    Str,
    Int,
    Float,
    Bool,
    Any,
}

impl Ty {
    fn of(v: ValueType) -> Ty {
        match v {
            ValueType::String => Ty::Str,
            ValueType::Int => Ty::Int,
            ValueType::Float => Ty::Float,
            ValueType::Bool => Ty::Bool,
            ValueType::Any => Ty::Any,
        }
    }
    fn of_value(v: &Value) -> Ty {
        v.value_type().map_or(Ty::Any, Ty::of)
    }
    fn name(self) -> &'static str {
        match self {
            Ty::Str => "String",
            Ty::Int => "Int",
            Ty::Float => "Float",
            Ty::Bool => "Bool",
            Ty::Any => "value",
        }
    }
    fn numeric(self) -> bool {
        matches!(self, Ty::Int | Ty::Float | Ty::Any)
    }
    /// Whether a value of this type can be stored in a column of `want`.
    fn fits(self, want: ValueType) -> bool {
        matches!((self, want), (Ty::Any, _) | (_, ValueType::Any) | (Ty::Int, ValueType::Float | ValueType::Int))
            || Ty::of(want) == self
    }
}

fn a(t: Ty) -> String {
    format!("{} {}", article(t.name()), t.name())
}

/// A `where` guard: must be a Bool.
pub(crate) fn guard(cx: &mut Cx<'_>, scope: &mut Scope<'_>, env: &Env<'_>, e: &ast::Expr) -> Option<Expr> {
    let (x, ty) = translate(cx, scope, env, e)?;
    if matches!(ty, Ty::Bool | Ty::Any) {
        return Some(x);
    }
    let d = Diagnostic::error(
        codes::TYPE_MISMATCH,
        format!("a guard must be true or false, but this is {}", a(ty)),
        e.span(),
        a(ty),
    )
    .with_help("compare it, as in `where ?b >= 10`");
    scope.failed = true;
    cx.report(d);
    None
}

/// A rule's `cost` expression: must be a number.
pub(crate) fn number(cx: &mut Cx<'_>, scope: &mut Scope<'_>, env: &Env<'_>, e: &ast::Expr) -> Option<Expr> {
    let (x, ty) = translate(cx, scope, env, e)?;
    if ty.numeric() {
        return Some(x);
    }
    let msg = format!("a rule's cost must be a number, but this is {}", a(ty));
    mismatch(cx, scope, e.span(), msg, a(ty)).map(|(x, _)| x)
}

/// A `set` value for an attribute of type `want` (`target` names it for messages).
pub(crate) fn value(
    cx: &mut Cx<'_>,
    scope: &mut Scope<'_>,
    env: &Env<'_>,
    e: &ast::Expr,
    want: ValueType,
    target: &str,
) -> Option<Expr> {
    let (x, ty) = translate(cx, scope, env, e)?;
    if ty.fits(want) {
        return Some(x);
    }
    let d = Diagnostic::error(
        codes::TYPE_MISMATCH,
        format!("`{target}` holds {} {want}, but this is {}", article(&want.to_string()), a(ty)),
        e.span(),
        a(ty),
    );
    scope.failed = true;
    cx.report(d);
    None
}

fn mismatch(cx: &mut Cx<'_>, scope: &mut Scope<'_>, span: Span, msg: String, label: String) -> Option<(Expr, Ty)> {
    scope.failed = true;
    cx.report(Diagnostic::error(codes::TYPE_MISMATCH, msg, span, label));
    None
}

fn translate(cx: &mut Cx<'_>, scope: &mut Scope<'_>, env: &Env<'_>, e: &ast::Expr) -> Option<(Expr, Ty)> {
    let schema = env.i.cset.schema();
    match e {
        ast::Expr::Lit(l) => {
            let v = super::presentation::literal(&l.value);
            let ty = Ty::of_value(&v);
            Some((Expr::Const(v), ty))
        }
        ast::Expr::Var(v) => match env.i.vars.get(&v.name.text) {
            Some((t, value)) => {
                let ty = Ty::of(schema.attrtype(*t).ty);
                match value {
                    Value::Var(i) => Some((Expr::Var(*t, *i), ty)),
                    c => Some((Expr::Const(c.clone()), ty)),
                }
            }
            None => {
                let mut names: Vec<&String> = env.i.vars.keys().collect();
                names.sort();
                let by = if env.owner == Owner::Goal { "the goal" } else { "the precondition" };
                let mut d = Diagnostic::error(
                    codes::UNBOUND_VARIABLE,
                    format!("`?{}` is not bound by {by}", v.name.text),
                    v.span,
                    "unbound",
                );
                d = if env.owner == Owner::Rule && env.o.vars.contains_key(&v.name.text) {
                    d.with_note("it appears only in the `add` block; a value must come from the match (keep or delete)")
                } else if let Some(s) = did_you_mean(&v.name.text, &names) {
                    d.with_help(format!("did you mean `?{s}`?"))
                } else if env.owner == Owner::Goal {
                    d.with_help(format!("bind it in the goal, as in `@bot.battery = ?{}`", v.name.text))
                } else {
                    d.with_help(format!(
                        "bind it in `keep` or `delete`, as in `x : Thing {{ name = ?{} }}`",
                        v.name.text
                    ))
                };
                scope.failed = true;
                cx.report(d);
                None
            }
        },
        ast::Expr::Path(p) => {
            let (t, _) = scope.path_term(cx, env.block, p)?;
            let Some(attr) = t.attr else {
                let msg = format!("`{}` is an element, not a value", t.text);
                return mismatch(cx, scope, p.span, msg, "an element".into());
            };
            let local = env.ib.local(t.gen)?;
            let (sob, sp) = env.i.generators[local];
            let path = catplan_core::Path { start: sob, homs: t.homs.clone(), attr: None };
            let PathValue::Part(part) = env.i.cset.eval_path(sp, &path) else { return None };
            let ty = Ty::of(schema.attrtype(schema.attr_codom(attr)).ty);
            match env.i.cset.attr(part, attr) {
                Value::Var(i) => Some((Expr::Var(schema.attr_codom(attr), *i), ty)),
                c => Some((Expr::Const(c.clone()), ty)),
            }
        }
        ast::Expr::Unary(u) => {
            let (x, ty) = translate(cx, scope, env, &u.operand)?;
            match u.op {
                UnaryOp::Neg if ty.numeric() => Some((Expr::Unary(UnOp::Neg, Box::new(x)), ty)),
                UnaryOp::Not if matches!(ty, Ty::Bool | Ty::Any) => {
                    Some((Expr::Unary(UnOp::Not, Box::new(x)), Ty::Bool))
                }
                UnaryOp::Neg => mismatch(cx, scope, u.span, format!("cannot negate {}", a(ty)), a(ty)),
                UnaryOp::Not => mismatch(cx, scope, u.span, format!("`not` needs a Bool, not {}", a(ty)), a(ty)),
            }
        }
        ast::Expr::Binary(b) => {
            let l = translate(cx, scope, env, &b.lhs);
            let r = translate(cx, scope, env, &b.rhs);
            let ((lx, lt), (rx, rt)) = (l?, r?);
            let ty = binary_type(b.op, lt, rt);
            let Some(ty) = ty else {
                scope.failed = true;
                let d = Diagnostic::error(
                    codes::TYPE_MISMATCH,
                    format!("cannot apply `{}` to {} and {}", b.op.symbol(), a(lt), a(rt)),
                    b.span,
                    format!("`{}`", b.op.symbol()),
                )
                .with_secondary(b.lhs.span(), a(lt))
                .with_secondary(b.rhs.span(), a(rt));
                cx.report(d);
                return None;
            };
            Some((Expr::Binary(bin_op(b.op), Box::new(lx), Box::new(rx)), ty))
        }
        ast::Expr::Error(_) => {
            scope.failed = true;
            None
        }
    }
}

/// The result type of `l op r`, or `None` if the operator does not apply.
fn binary_type(op: BinaryOp, l: Ty, r: Ty) -> Option<Ty> {
    use BinaryOp::*;
    let num = |l: Ty, r: Ty| -> Option<Ty> {
        match (l, r) {
            (Ty::Int, Ty::Int) => Some(Ty::Int),
            (Ty::Float, Ty::Int | Ty::Float) | (Ty::Int, Ty::Float) => Some(Ty::Float),
            (Ty::Any, t) | (t, Ty::Any) if t.numeric() => Some(if t == Ty::Any { Ty::Any } else { t }),
            _ => None,
        }
    };
    match op {
        Add => match (l, r) {
            (Ty::Str, Ty::Str) | (Ty::Str, Ty::Any) | (Ty::Any, Ty::Str) => Some(Ty::Str),
            _ => num(l, r),
        },
        Sub | Mul | Div => num(l, r),
        Eq | Ne => {
            let comparable = l == r || l == Ty::Any || r == Ty::Any || (l.numeric() && r.numeric());
            comparable.then_some(Ty::Bool)
        }
        Lt | Le | Gt | Ge => {
            let ok = (l.numeric() && r.numeric())
                || matches!((l, r), (Ty::Str, Ty::Str) | (Ty::Str, Ty::Any) | (Ty::Any, Ty::Str));
            ok.then_some(Ty::Bool)
        }
        And | Or => matches!((l, r), (Ty::Bool | Ty::Any, Ty::Bool | Ty::Any)).then_some(Ty::Bool),
    }
}

fn bin_op(op: BinaryOp) -> BinOp {
    match op {
        BinaryOp::Or => BinOp::Or,
        BinaryOp::And => BinOp::And,
        BinaryOp::Eq => BinOp::Eq,
        BinaryOp::Ne => BinOp::Ne,
        BinaryOp::Lt => BinOp::Lt,
        BinaryOp::Le => BinOp::Le,
        BinaryOp::Gt => BinOp::Gt,
        BinaryOp::Ge => BinOp::Ge,
        BinaryOp::Add => BinOp::Add,
        BinaryOp::Sub => BinOp::Sub,
        BinaryOp::Mul => BinOp::Mul,
        BinaryOp::Div => BinOp::Div,
    }
}
