//! Conditional effects whose conditions are anything Fast Downward's translator accepts (`or`,
//! `imply`, `exists`, `forall`, their negations, equality), brought to what a rule's case or a
//! `forall` block says, as FD's translator does: `axioms.rs` has lifted their universal
//! conditions (and negated `exists`) into auxiliary derived predicates; each condition is then
//! brought to its disjunctive normal form (`disjunction.rs`), and
//! - `(when (or c1 c2) e)` is `(when c1 e)` and `(when c2 e)`: one conditional effect per
//!   disjunct, the same effect (a fact added or deleted twice is added or deleted once);
//! - a disjunct's `exists` variables become a `forall` around it, `(forall (?v) (when c e))`:
//!   `e` happens where some `?v` makes `c` hold, once however many do;
//! - a `when` inside a `when` conjoins the two conditions, and a `forall` inside a `when` takes
//!   the `when` inside it.
//!
//! Conditions that are already conjunctions of literals are left as they are.

use super::axioms::variables_of;
use super::disjunction::{self, Conj};
use super::error::PddlError;
use super::normalize::Ctx;
use super::rename;
use catplan_pddl::{Condition, Domain, Effect, Span, TypedName};

/// The domain with the conditions of its actions' conditional effects split into
/// conjunctions of literals (each inside a `forall` over its `exists` variables, if any).
///
/// # Errors
/// A condition with more than [`disjunction::MAX_DISJUNCTS`] disjuncts.
pub(crate) fn split(d: &Domain, c: &Ctx<'_>) -> Result<Domain, PddlError> {
    let mut out = d.clone();
    for a in &mut out.actions {
        let Some(e) = &a.effect else { continue };
        let what = format!("a condition of a conditional effect of `{}`", a.name);
        let mut bound: Vec<String> = a.parameters.iter().map(|p| p.name.as_str().to_string()).collect();
        a.effect = Some(Split { c, what: &what }.effect(e, &mut bound)?);
    }
    Ok(out)
}

/// One action's splitting, with what errors name.
struct Split<'a> {
    c: &'a Ctx<'a>,
    what: &'a str,
}

impl Split<'_> {
    /// `e` with its conditional effects split; `bound` the variables bound around it.
    fn effect(&self, e: &Effect, bound: &mut Vec<String>) -> Result<Effect, PddlError> {
        match e {
            Effect::And { parts, span } => {
                let parts = parts.iter().map(|p| self.effect(p, bound)).collect::<Result<_, _>>()?;
                Ok(Effect::And { parts, span: *span })
            }
            Effect::Forall { variables, body, span } => {
                let n = bound.len();
                bound.extend(variables.iter().map(|v| v.name.as_str().to_string()));
                let body = self.effect(body, bound);
                bound.truncate(n);
                Ok(Effect::Forall { variables: variables.clone(), body: Box::new(body?), span: *span })
            }
            Effect::When { condition, effect, span } => self.when(condition, effect, *span, bound),
            other => Ok(other.clone()),
        }
    }

    /// `(when cond eff)`: nested `when`s and `forall`s of `eff` taken apart, its adds, deletes
    /// and costs one conditional effect per disjunct of `cond`.
    fn when(&self, cond: &Condition, eff: &Effect, span: Span, bound: &mut Vec<String>) -> Result<Effect, PddlError> {
        let (mut plain, mut out) = (Vec::new(), Vec::new());
        let mut stack = vec![eff];
        while let Some(e) = stack.pop() {
            match e {
                Effect::And { parts, .. } => stack.extend(parts.iter().rev()),
                Effect::When { condition, effect, span } => {
                    let both = Condition::And { parts: vec![cond.clone(), condition.clone()], span: *span };
                    out.push(self.when(&both, effect, *span, bound)?);
                }
                Effect::Forall { variables, body, span: at } => {
                    let inner = inside_forall(cond, variables, body, span, bound);
                    out.push(
                        self.effect(&Effect::Forall { variables: inner.0, body: Box::new(inner.1), span: *at }, bound)?,
                    );
                }
                other => plain.push(other.clone()),
            }
        }
        if !plain.is_empty() {
            let cases = self.cases(cond, &Effect::And { parts: plain, span }, span, bound)?;
            out.splice(0..0, cases);
        }
        Ok(Effect::And { parts: out, span })
    }

    /// One conditional effect `eff` per disjunct of `cond`, inside a `forall` over the
    /// disjunct's `exists` variables where it has some.
    fn cases(&self, cond: &Condition, eff: &Effect, span: Span, bound: &[String]) -> Result<Vec<Effect>, PddlError> {
        if is_literals(cond) {
            return Ok(vec![Effect::When { condition: cond.clone(), effect: Box::new(eff.clone()), span }]);
        }
        let mut out = Vec::new();
        for conj in disjunction::normal_form(self.c, cond, self.what)? {
            let (variables, parts) = flatten(conj, bound);
            let w = Effect::When { condition: Condition::And { parts, span }, effect: Box::new(eff.clone()), span };
            out.push(if variables.is_empty() { w } else { Effect::Forall { variables, body: Box::new(w), span } });
        }
        Ok(out)
    }
}

/// `(when cond (forall (variables) body))` as `(forall (variables') (when cond body'))`: the
/// variables renamed apart from those `cond` and `bound` name.
fn inside_forall(
    cond: &Condition,
    variables: &[TypedName],
    body: &Effect,
    span: Span,
    bound: &[String],
) -> (Vec<TypedName>, Effect) {
    let used = variables_of(cond);
    let mut vars: Vec<TypedName> = Vec::new();
    let mut body = body.clone();
    for v in variables {
        let taken =
            |n: &str| used.contains(n) || bound.iter().any(|b| b == n) || vars.iter().any(|w| w.name.as_str() == n);
        let name = rename::fresh(&v.name, &taken);
        if name.as_str() != v.name.as_str() {
            body = rename::effect(&body, v.name.as_str(), &name);
        }
        vars.push(TypedName { name, ty: v.ty.clone() });
    }
    (vars, Effect::When { condition: cond.clone(), effect: Box::new(body), span })
}

/// Whether `c` is a conjunction of literals: atoms, equalities and their negations.
fn is_literals(c: &Condition) -> bool {
    let mut stack = vec![c];
    while let Some(c) = stack.pop() {
        match c {
            Condition::And { parts, .. } => stack.extend(parts),
            Condition::Atom(_) | Condition::Equality { .. } => {}
            Condition::Not { condition, .. }
                if matches!(**condition, Condition::Atom(_) | Condition::Equality { .. }) => {}
            _ => return false,
        }
    }
    true
}

/// A disjunct's `exists` variables (renamed apart from `bound` and each other) and its
/// literals.
fn flatten(conj: Conj, bound: &[String]) -> (Vec<TypedName>, Vec<Condition>) {
    let (mut vars, mut lits): (Vec<TypedName>, Vec<Condition>) = (Vec::new(), Vec::new());
    let mut stack: Vec<Condition> = conj.into_iter().rev().collect();
    while let Some(c) = stack.pop() {
        match c {
            Condition::Exists { variables, body, .. } => {
                let mut body = *body;
                for v in variables {
                    let taken = |n: &str| bound.iter().any(|b| b == n) || vars.iter().any(|w| w.name.as_str() == n);
                    let name = rename::fresh(&v.name, &taken);
                    if name.as_str() != v.name.as_str() {
                        body = rename::condition(&body, v.name.as_str(), &name);
                    }
                    vars.push(TypedName { name, ty: v.ty });
                }
                stack.push(body);
            }
            Condition::And { parts, .. } => stack.extend(parts.into_iter().rev()),
            lit => lits.push(lit),
        }
    }
    (vars, lits)
}
