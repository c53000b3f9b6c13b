//! Renaming a variable in conditions and effects, for quantifiers that the translation moves
//! outward (`when.rs`): free occurrences only (a quantifier that binds the same name hides
//! them). Numeric terms are left as they are: no construct that reaches here holds variables
//! in them.

use catplan_pddl::{Atom, Condition, Effect, Name, Term, TypedName};

/// `c` with the free variable `from` (lowercase) renamed to `to`.
pub(crate) fn condition(c: &Condition, from: &str, to: &Name) -> Condition {
    let cond = |x: &Condition| Box::new(condition(x, from, to));
    match c {
        Condition::And { parts, span } => {
            Condition::And { parts: parts.iter().map(|p| condition(p, from, to)).collect(), span: *span }
        }
        Condition::Or { parts, span } => {
            Condition::Or { parts: parts.iter().map(|p| condition(p, from, to)).collect(), span: *span }
        }
        Condition::Not { condition: x, span } => Condition::Not { condition: cond(x), span: *span },
        Condition::Imply { antecedent, consequent, span } => {
            Condition::Imply { antecedent: cond(antecedent), consequent: cond(consequent), span: *span }
        }
        Condition::Exists { variables, body, span } if !binds(variables, from) => {
            Condition::Exists { variables: variables.clone(), body: cond(body), span: *span }
        }
        Condition::Forall { variables, body, span } if !binds(variables, from) => {
            Condition::Forall { variables: variables.clone(), body: cond(body), span: *span }
        }
        Condition::Atom(a) => Condition::Atom(atom(a, from, to)),
        Condition::Equality { left, right, span } => {
            Condition::Equality { left: term(left, from, to), right: term(right, from, to), span: *span }
        }
        other => other.clone(),
    }
}

/// `e` with the free variable `from` (lowercase) renamed to `to`.
pub(crate) fn effect(e: &Effect, from: &str, to: &Name) -> Effect {
    match e {
        Effect::And { parts, span } => {
            Effect::And { parts: parts.iter().map(|p| effect(p, from, to)).collect(), span: *span }
        }
        Effect::Add(a) => Effect::Add(atom(a, from, to)),
        Effect::Delete { atom: a, span } => Effect::Delete { atom: atom(a, from, to), span: *span },
        Effect::Forall { variables, body, span } if !binds(variables, from) => {
            Effect::Forall { variables: variables.clone(), body: Box::new(effect(body, from, to)), span: *span }
        }
        Effect::When { condition: c, effect: x, span } => {
            Effect::When { condition: condition(c, from, to), effect: Box::new(effect(x, from, to)), span: *span }
        }
        other => other.clone(),
    }
}

/// Whether a quantifier over `variables` binds `name`.
fn binds(variables: &[TypedName], name: &str) -> bool {
    variables.iter().any(|v| v.name.as_str() == name)
}

fn atom(a: &Atom, from: &str, to: &Name) -> Atom {
    Atom { predicate: a.predicate.clone(), args: a.args.iter().map(|t| term(t, from, to)).collect(), span: a.span }
}

fn term(t: &Term, from: &str, to: &Name) -> Term {
    match t {
        Term::Variable(n) if n.as_str() == from => Term::Variable(to.clone()),
        other => other.clone(),
    }
}

/// A name like `base` that none of `taken` (lowercase) is: `base` itself, else `base-2`, ...
pub(crate) fn fresh(base: &Name, taken: &dyn Fn(&str) -> bool) -> Name {
    if !taken(base.as_str()) {
        return base.clone();
    }
    let mut n = 2;
    loop {
        let candidate = format!("{}-{n}", base.original());
        if !taken(&candidate.to_lowercase()) {
            return Name::new(candidate, base.span());
        }
        n += 1;
    }
}
