//! Universal conditions of preconditions, goals and derived predicates' rules that one
//! negative condition cannot say become derived predicates of their own, as Fast Downward's translator does. A condition's
//! `(forall (?t) c)` is "no `?t` for which `c` fails"; where `c` failing needs a negative
//! literal (a negative condition inside a negative condition), it is `(not (aux ?free))` with
//! the new rule `(:derived (aux ?free) (exists (?t) (not c)))`, `?free` the variables of the
//! action or rule it occurs in that it uses. A negated `exists` is lifted the same way. The new
//! predicate sits one stratum above what `c` negates, so the rules stay stratified when the
//! domain's are.
//!
//! The conditions of conditional effects (`when`) have every universal condition and every
//! negated `exists` lifted, whatever its body: a block or a rule case holds literals only, so
//! FD's auxiliary predicate is the one way to say them (`when.rs` then splits the rest).

use catplan_pddl::{Condition, DerivedRule, Domain, Effect, Name, PredicateDecl, Problem, Span, Term, TypedName};
use std::collections::HashSet;

/// The domain and problem with the universal conditions of the actions' preconditions and
/// effect conditions, the goal and the derived rules lifted (unchanged where none needs it).
pub(crate) fn lift_universals(d: &Domain, p: &Problem) -> (Domain, Problem) {
    let mut out = d.clone();
    let mut problem = p.clone();
    let mut taken: HashSet<String> = d.predicates.iter().map(|p| p.name.as_str().to_string()).collect();
    if let Some(goal) = &p.goal {
        let mut lift = Lift::new(&mut taken, "goal".into());
        problem.goal = Some(lift.condition(goal, true, &[]));
        for r in lift.new {
            out.predicates.push(r.head.clone());
            out.derived.push(r);
        }
    }
    for a in &mut out.actions {
        let mut lift = Lift::new(&mut taken, a.name.as_str().to_string());
        if let Some(pre) = &a.precondition {
            a.precondition = Some(lift.condition(pre, true, &a.parameters));
        }
        if let Some(e) = &a.effect {
            a.effect = Some(lift.effect(e, &a.parameters));
        }
        for r in lift.new {
            out.predicates.push(r.head.clone());
            out.derived.push(r);
        }
    }
    let mut i = 0;
    while i < out.derived.len() {
        let rule = out.derived[i].clone();
        let mut lift = Lift::new(&mut taken, rule.head.name.as_str().to_string());
        let condition = lift.condition(&rule.condition, true, &rule.head.parameters);
        out.derived[i].condition = condition;
        for r in lift.new {
            out.predicates.push(r.head.clone());
            out.derived.push(r);
        }
        i += 1;
    }
    (out, problem)
}

/// One rule's lifting: the names in use and the rules it adds.
struct Lift<'a> {
    taken: &'a mut HashSet<String>,
    new: Vec<DerivedRule>,
    base: String,
    /// Lift every universal condition, not only those that need a negative literal inside
    /// (in the conditions of conditional effects).
    every: bool,
}

impl<'a> Lift<'a> {
    fn new(taken: &'a mut HashSet<String>, base: String) -> Self {
        Lift { taken, new: Vec::new(), base, every: false }
    }

    /// `e` with the universal conditions of its conditional effects lifted; `scope` the
    /// variables bound around it.
    fn effect(&mut self, e: &Effect, scope: &[TypedName]) -> Effect {
        match e {
            Effect::And { parts, span } => {
                Effect::And { parts: parts.iter().map(|p| self.effect(p, scope)).collect(), span: *span }
            }
            Effect::Forall { variables, body, span } => Effect::Forall {
                variables: variables.clone(),
                body: Box::new(self.effect(body, &extended(scope, variables))),
                span: *span,
            },
            Effect::When { condition, effect, span } => {
                self.every = true;
                let condition = self.condition(condition, true, scope);
                self.every = false;
                Effect::When { condition, effect: Box::new(self.effect(effect, scope)), span: *span }
            }
            other => other.clone(),
        }
    }

    /// `c` (at polarity `positive`) with what needs it lifted; `scope` the variables bound
    /// around it.
    fn condition(&mut self, c: &Condition, positive: bool, scope: &[TypedName]) -> Condition {
        match c {
            Condition::And { parts, span } => Condition::And {
                parts: parts.iter().map(|p| self.condition(p, positive, scope)).collect(),
                span: *span,
            },
            Condition::Or { parts, span } => {
                Condition::Or { parts: parts.iter().map(|p| self.condition(p, positive, scope)).collect(), span: *span }
            }
            Condition::Not { condition, span } => {
                Condition::Not { condition: Box::new(self.condition(condition, !positive, scope)), span: *span }
            }
            Condition::Imply { antecedent, consequent, span } => Condition::Imply {
                antecedent: Box::new(self.condition(antecedent, !positive, scope)),
                consequent: Box::new(self.condition(consequent, positive, scope)),
                span: *span,
            },
            Condition::Forall { variables, body, span } if positive && (self.every || needs_negative(body, false)) => {
                let not_body = Condition::Not { condition: body.clone(), span: *span };
                let aux = self.aux(c, scope, exists(variables, not_body, *span), *span);
                Condition::Not { condition: Box::new(aux), span: *span }
            }
            Condition::Exists { variables, body, span } if !positive && (self.every || needs_negative(body, true)) => {
                self.aux(c, scope, exists(variables, (**body).clone(), *span), *span)
            }
            Condition::Forall { variables, body, span } => {
                let inner = extended(scope, variables);
                Condition::Forall {
                    variables: variables.clone(),
                    body: Box::new(self.condition(body, positive, &inner)),
                    span: *span,
                }
            }
            Condition::Exists { variables, body, span } => {
                let inner = extended(scope, variables);
                Condition::Exists {
                    variables: variables.clone(),
                    body: Box::new(self.condition(body, positive, &inner)),
                    span: *span,
                }
            }
            other => other.clone(),
        }
    }

    /// A new derived predicate over the variables of `scope` that `c` uses, defined by `body`;
    /// returns its atom.
    fn aux(&mut self, c: &Condition, scope: &[TypedName], body: Condition, span: Span) -> Condition {
        let used = variables_of(c);
        let mut free: Vec<TypedName> = Vec::new();
        for v in scope.iter().rev() {
            if used.contains(v.name.as_str()) && !free.iter().any(|f| f.name.as_str() == v.name.as_str()) {
                free.push(v.clone());
            }
        }
        free.reverse();
        let mut n = self.new.len() + 1;
        let name = loop {
            let candidate = format!("{}-forall-{n}", self.base);
            if self.taken.insert(candidate.clone()) {
                break candidate;
            }
            n += 1;
        };
        let head = PredicateDecl { name: Name::new(name.clone(), span), parameters: free.clone(), span };
        self.new.push(DerivedRule { head, condition: body, span });
        let args = free.iter().map(|v| Term::Variable(v.name.clone())).collect();
        Condition::Atom(catplan_pddl::Atom { predicate: Name::new(name, span), args, span })
    }
}

/// `(exists (variables) body)`.
fn exists(variables: &[TypedName], body: Condition, span: Span) -> Condition {
    Condition::Exists { variables: variables.to_vec(), body: Box::new(body), span }
}

/// The scope with `vars` bound innermost.
fn extended(scope: &[TypedName], vars: &[TypedName]) -> Vec<TypedName> {
    scope.iter().chain(vars).cloned().collect()
}

/// Whether `c`, read at polarity `positive`, has in its normal form a negative literal (an
/// atom read negatively, or a quantifier that is itself a negative condition).
fn needs_negative(c: &Condition, positive: bool) -> bool {
    let mut stack = vec![(c, positive)];
    while let Some((c, pos)) = stack.pop() {
        match c {
            Condition::Atom(_) if !pos => return true,
            Condition::Forall { .. } if pos => return true,
            Condition::Exists { .. } if !pos => return true,
            Condition::Forall { body, .. } | Condition::Exists { body, .. } => stack.push((body, pos)),
            Condition::And { parts, .. } | Condition::Or { parts, .. } => stack.extend(parts.iter().map(|p| (p, pos))),
            Condition::Not { condition, .. } => stack.push((condition, !pos)),
            Condition::Imply { antecedent, consequent, .. } => {
                stack.extend([(&**antecedent, !pos), (&**consequent, pos)])
            }
            _ => {}
        }
    }
    false
}

/// The variable names a condition mentions.
pub(crate) fn variables_of(c: &Condition) -> HashSet<String> {
    let mut out = HashSet::new();
    let mut stack = vec![c];
    let term = |t: &Term, out: &mut HashSet<String>| {
        if let Term::Variable(n) = t {
            out.insert(n.as_str().to_string());
        }
    };
    while let Some(c) = stack.pop() {
        match c {
            Condition::Atom(a) => a.args.iter().for_each(|t| term(t, &mut out)),
            Condition::Equality { left, right, .. } => {
                term(left, &mut out);
                term(right, &mut out);
            }
            Condition::And { parts, .. } | Condition::Or { parts, .. } => stack.extend(parts),
            Condition::Not { condition, .. } => stack.push(condition),
            Condition::Imply { antecedent, consequent, .. } => stack.extend([&**antecedent, &**consequent]),
            Condition::Forall { body, .. } | Condition::Exists { body, .. } => stack.push(body),
            _ => {}
        }
    }
    out
}
