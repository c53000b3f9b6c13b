//! Disjunctive, implicative and universal conditions (`or`, `imply`, `forall`) brought to what
//! a rule can say: a disjunction of conjunctions (the condition's disjunctive normal form), each
//! conjunction of literals, positive `exists` and negative conditions. An action whose
//! precondition has several disjuncts becomes one rule per disjunct (the action as a coproduct
//! of rules, its plan steps still named by the action); `(imply a b)` is `(or (not a) b)`;
//! `(forall (?x - t) body)` is "no `?x` of type `t` for which the body fails", a negative
//! condition, where the body's negation is a disjunction of conjunctions of positive atoms and
//! inequalities (one negative condition per disjunct). Conditions without `or`, `imply` and
//! `forall` are left as they are.

use super::error::{PddlError, PddlErrorKind};
use super::normalize::Ctx;
use catplan_pddl::{Condition, Span};

/// At most this many disjuncts per condition.
pub(crate) const MAX_DISJUNCTS: usize = 64;

/// One conjunction of the normal form: conditions a [`super::condition::Reader`] reads.
pub(crate) type Conj = Vec<Condition>;

/// The disjuncts of `cond`, each an `and` of what a rule can say (`cond` itself if it holds no
/// `or`, `imply` or `forall`); `what` names the condition in errors ("the precondition of
/// `stop`").
///
/// # Errors
/// More than [`MAX_DISJUNCTS`] disjuncts, or a `forall` (or a negated `exists`) whose body
/// would need a negative literal inside a negative condition.
pub(crate) fn disjuncts(c: &Ctx<'_>, cond: &Condition, what: &str) -> Result<Vec<Condition>, PddlError> {
    if !needs_normal_form(cond) {
        return Ok(vec![cond.clone()]);
    }
    let nf = Normal { c, what, span: cond.span(), full: false };
    let out = nf.dnf(cond, true)?;
    Ok(out.into_iter().map(|parts| Condition::And { parts, span: cond.span() }).collect())
}

/// The full disjunctive normal form of `cond`, a condition whose universal conditions are
/// lifted (`axioms.rs`): each disjunct a list of literals (atoms, equalities and their
/// negations) and positive `exists` over such lists; `what` as for [`disjuncts`].
///
/// # Errors
/// As [`disjuncts`].
pub(crate) fn normal_form(c: &Ctx<'_>, cond: &Condition, what: &str) -> Result<Vec<Conj>, PddlError> {
    Normal { c, what, span: cond.span(), full: true }.dnf(cond, true)
}

/// Whether a condition holds `or`, `imply` or `forall` somewhere.
fn needs_normal_form(cond: &Condition) -> bool {
    let mut stack = vec![cond];
    while let Some(c) = stack.pop() {
        match c {
            Condition::Or { .. } | Condition::Imply { .. } | Condition::Forall { .. } => return true,
            Condition::And { parts, .. } => stack.extend(parts),
            Condition::Not { condition, .. } => stack.push(condition),
            Condition::Exists { body, .. } => stack.push(body),
            _ => {}
        }
    }
    false
}

/// The normal form's construction, with what errors name.
struct Normal<'a> {
    c: &'a Ctx<'a>,
    what: &'a str,
    span: Span,
    /// Push negations down to the literals and distribute every `exists` (not only where an
    /// `or`, `imply` or `forall` needs it).
    full: bool,
}

impl Normal<'_> {
    /// The disjunctive normal form of `cond` (of its negation where `!positive`).
    fn dnf(&self, cond: &Condition, positive: bool) -> Result<Vec<Conj>, PddlError> {
        match (cond, positive) {
            (Condition::And { parts, .. }, true) | (Condition::Or { parts, .. }, false) => self.all(parts, positive),
            (Condition::Or { parts, .. }, true) => self.any(parts.iter().map(|p| (p, true))),
            (Condition::And { parts, .. }, false) if self.full || needs_normal_form(cond) => {
                self.any(parts.iter().map(|p| (p, false)))
            }
            (Condition::Not { condition, .. }, _) => self.dnf(condition, !positive),
            (Condition::Imply { antecedent, consequent, .. }, true) => {
                self.any([(&**antecedent, false), (&**consequent, true)].into_iter())
            }
            (Condition::Imply { antecedent, consequent, .. }, false) => {
                let (a, b) = (self.dnf(antecedent, true)?, self.dnf(consequent, false)?);
                self.product(a, b)
            }
            (Condition::Exists { variables, body, span }, true) if self.full || needs_normal_form(body) => {
                let each = self.dnf(body, true)?;
                Ok(each.into_iter().map(|d| vec![exists(variables, d, *span)]).collect())
            }
            (Condition::Forall { variables, body, span }, false) => {
                let each = self.dnf(body, false)?;
                Ok(each.into_iter().map(|d| vec![exists(variables, d, *span)]).collect())
            }
            (Condition::Exists { variables, body, span }, false) if needs_normal_form(body) => {
                Ok(vec![self.none_of(variables, self.dnf(body, true)?, *span)?])
            }
            (Condition::Forall { variables, body, span }, true) => {
                Ok(vec![self.none_of(variables, self.dnf(body, false)?, *span)?])
            }
            (other, true) => Ok(vec![vec![other.clone()]]),
            (other, false) => Ok(vec![vec![negated(other)]]),
        }
    }

    /// The conjunction of `parts` (each read with `positive`).
    fn all(&self, parts: &[Condition], positive: bool) -> Result<Vec<Conj>, PddlError> {
        let mut out: Vec<Conj> = vec![Vec::new()];
        for p in parts {
            out = self.product(out, self.dnf(p, positive)?)?;
        }
        Ok(out)
    }

    /// The disjunction of the conditions (each with its polarity).
    fn any<'c>(&self, parts: impl Iterator<Item = (&'c Condition, bool)>) -> Result<Vec<Conj>, PddlError> {
        let mut out = Vec::new();
        for (p, positive) in parts {
            out.extend(self.dnf(p, positive)?);
            self.check(out.len())?;
        }
        Ok(out)
    }

    /// Every disjunct of `a` with every disjunct of `b`.
    fn product(&self, a: Vec<Conj>, b: Vec<Conj>) -> Result<Vec<Conj>, PddlError> {
        self.check(a.len() * b.len())?;
        Ok(a.iter().flat_map(|x| b.iter().map(move |y| x.iter().chain(y).cloned().collect())).collect())
    }

    /// "No binding of `variables` makes one of the disjuncts true": one negative condition
    /// per disjunct, each a conjunction of positive atoms and inequalities.
    fn none_of(&self, variables: &[catplan_pddl::TypedName], each: Vec<Conj>, span: Span) -> Result<Conj, PddlError> {
        for d in &each {
            if d.iter().any(
                |l| matches!(l, Condition::Not { condition, .. } if !matches!(**condition, Condition::Equality { .. })),
            ) {
                let msg = format!(
                    "universal conditions (`forall`, or a negated `exists`) in {} whose body, negated, needs a negative literal (a negative condition inside a negative condition)",
                    self.what
                );
                return Err(self.c.unsupported(span, &msg));
            }
        }
        Ok(each.into_iter().map(|d| negated(&exists(variables, d, span))).collect())
    }

    fn check(&self, n: usize) -> Result<(), PddlError> {
        if n <= MAX_DISJUNCTS {
            return Ok(());
        }
        let msg = format!(
            "{} has more than {MAX_DISJUNCTS} disjuncts in disjunctive normal form (one rule each); catplan refuses conditions that large",
            self.what
        );
        Err(self.c.err(PddlErrorKind::Unsupported, self.span, msg))
    }
}

/// `(exists (variables) (and parts))`.
fn exists(variables: &[catplan_pddl::TypedName], parts: Conj, span: Span) -> Condition {
    Condition::Exists { variables: variables.to_vec(), body: Box::new(Condition::And { parts, span }), span }
}

/// `(not cond)`.
fn negated(cond: &Condition) -> Condition {
    match cond {
        Condition::Not { condition, .. } => (**condition).clone(),
        other => Condition::Not { condition: Box::new(other.clone()), span: other.span() },
    }
}
