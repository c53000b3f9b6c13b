//! Reading universally quantified effects, `(forall (?v - t ...) e)` with `(when c e)` inside:
//! each becomes one or more [`NForall`] blocks over the action's parameters, the constants and
//! the block's own variables (`NTerm::Own`), which the translation turns into `forall` blocks
//! of the rule (PDDL.md, "Universal effects").
//!
//! A block's deletions must match what they delete, so a deleted atom that is not among the
//! block's conditions gets a block of its own with the atom as a further condition: an absent
//! atom then simply has no extension, and the block's other effects do not depend on it.

use super::condition::Reader;
use super::error::PddlError;
use super::normalize::{Ctx, NAtom, NParam, NTerm};
use catplan_pddl::{Condition, Effect, Span};

/// One block: for every binding of `vars` (any objects, parameters' included) under which the
/// atoms `pos` hold, the atoms `neg` do not and the inequalities `neq` hold, in the state the
/// action is applied in, the atoms `del` are deleted and `add` added.
#[derive(Clone, Debug, Default)]
pub(crate) struct NForall {
    pub(crate) vars: Vec<NParam>,
    pub(crate) pos: Vec<NAtom<NTerm>>,
    pub(crate) neg: Vec<NAtom<NTerm>>,
    /// Pairs of terms that must be different objects.
    pub(crate) neq: Vec<(NTerm, NTerm)>,
    /// Pairs of terms that must be one object.
    pub(crate) eq: Vec<(NTerm, NTerm)>,
    pub(crate) add: Vec<NAtom<NTerm>>,
    pub(crate) del: Vec<NAtom<NTerm>>,
}

/// The effect without its `forall` parts (at the top, or inside its top `and`s), and those
/// parts.
pub(crate) fn split(e: &Effect) -> (Effect, Vec<&Effect>) {
    let mut foralls = Vec::new();
    let rest = without_foralls(e, &mut foralls);
    (rest, foralls)
}

fn without_foralls<'a>(e: &'a Effect, out: &mut Vec<&'a Effect>) -> Effect {
    match e {
        Effect::And { parts, span } => {
            let parts = parts
                .iter()
                .filter_map(|p| match p {
                    Effect::Forall { .. } => {
                        out.push(p);
                        None
                    }
                    other => Some(without_foralls(other, out)),
                })
                .collect();
            Effect::And { parts, span: *span }
        }
        Effect::Forall { span, .. } => {
            out.push(e);
            Effect::And { parts: Vec::new(), span: *span }
        }
        other => other.clone(),
    }
}

/// The pairs of terms, none a variable of the block, whose equality a block's condition
/// names: the action's rules are split by whether each pair is one object
/// (`blocks.rs` then keeps the block where its condition may hold).
pub(crate) fn rule_pairs(blocks: &[NForall]) -> Vec<(NTerm, NTerm)> {
    let own = |t: &NTerm| matches!(t, NTerm::Own(_));
    let mut out: Vec<(NTerm, NTerm)> = Vec::new();
    for &(l, r) in blocks.iter().flat_map(|b| b.eq.iter().chain(&b.neq)) {
        let pair = (l.min(r), l.max(r));
        if !own(&l) && !own(&r) && l != r && !out.contains(&pair) {
            out.push(pair);
        }
    }
    out
}

/// The blocks of the `forall` effects `foralls` of an action read by `reader`.
pub(crate) fn read_all(c: &Ctx<'_>, reader: &mut Reader<'_>, foralls: &[&Effect]) -> Result<Vec<NForall>, PddlError> {
    let mut out = Vec::new();
    for e in foralls {
        let mut vars = Vec::new();
        let depth = reader.depth();
        read(c, reader, e, &mut vars, &mut out)?;
        reader.truncate(depth);
    }
    Ok(out.into_iter().flat_map(split_deletes).collect())
}

/// Reads an effect under the quantified variables `vars` (in scope as `NTerm::Own`), adding a
/// block for its unconditional part and one per conditional effect.
fn read(
    c: &Ctx<'_>,
    reader: &mut Reader<'_>,
    e: &Effect,
    vars: &mut Vec<NParam>,
    out: &mut Vec<NForall>,
) -> Result<(), PddlError> {
    let mut plain = NForall::default();
    let mut whens: Vec<(&Condition, &Effect)> = Vec::new();
    let mut inner: Vec<&Effect> = Vec::new();
    collect(c, reader, e, vars, &mut plain, Some(&mut whens), &mut inner)?;
    if !plain.add.is_empty() || !plain.del.is_empty() {
        plain.vars = vars.clone();
        out.push(plain);
    }
    for (cond, eff) in whens {
        let mut b = NForall::default();
        literals(c, reader, cond, vars, &mut b)?;
        let mut nested = Vec::new();
        collect(c, reader, eff, vars, &mut b, None, &mut nested)?;
        if let Some(f) = nested.first() {
            return Err(c.unsupported(span_of(f), "`forall` inside a conditional effect"));
        }
        b.vars = vars.clone();
        out.push(b);
    }
    for f in inner {
        let Effect::Forall { variables, body, .. } = f else { continue };
        let depth = reader.depth();
        let n = vars.len();
        let declared = reader.declare_own(variables, vars)?;
        vars.extend(declared);
        read(c, reader, body, vars, out)?;
        vars.truncate(n);
        reader.truncate(depth);
    }
    Ok(())
}

fn span_of(e: &Effect) -> Span {
    match e {
        Effect::Forall { span, .. } | Effect::When { span, .. } | Effect::And { span, .. } => *span,
        Effect::Delete { span, .. } | Effect::Numeric { span, .. } => *span,
        Effect::Add(a) => a.span,
    }
}

/// The adds and deletes of `e` into `b`, its conditional effects into `whens` (`None`: inside
/// one, where they are refused) and its nested `forall`s into `inner`.
#[allow(clippy::too_many_arguments)]
fn collect<'e>(
    c: &Ctx<'_>,
    reader: &Reader<'_>,
    e: &'e Effect,
    vars: &[NParam],
    b: &mut NForall,
    mut whens: Option<&mut Vec<(&'e Condition, &'e Effect)>>,
    inner: &mut Vec<&'e Effect>,
) -> Result<(), PddlError> {
    match e {
        Effect::And { parts, .. } => {
            parts.iter().try_for_each(|p| collect(c, reader, p, vars, b, whens.as_deref_mut(), inner))
        }
        Effect::Add(a) => {
            b.add.push(reader.atom(a, vars)?);
            Ok(())
        }
        Effect::Delete { atom, .. } => {
            b.del.push(reader.atom(atom, vars)?);
            Ok(())
        }
        Effect::When { condition, effect, span } => match whens {
            Some(w) => {
                w.push((condition, effect));
                Ok(())
            }
            None => Err(c.unsupported(*span, "nested conditional effects (`when` inside `when`)")),
        },
        Effect::Forall { .. } => {
            inner.push(e);
            Ok(())
        }
        Effect::Numeric { span, .. } => Err(c.unsupported(*span, "numeric effects inside `forall`")),
    }
}

/// The condition of a conditional effect inside a `forall`: atoms, negated atoms, and
/// equalities and inequalities that name a variable of the block.
fn literals(
    c: &Ctx<'_>,
    reader: &Reader<'_>,
    cond: &Condition,
    vars: &[NParam],
    b: &mut NForall,
) -> Result<(), PddlError> {
    let refuse = |span: Span| {
        c.unsupported(span, "conditions of conditional effects inside `forall` other than conjunctions of literals")
    };
    match cond {
        Condition::And { parts, .. } => parts.iter().try_for_each(|p| literals(c, reader, p, vars, b)),
        Condition::Atom(a) => {
            b.pos.push(reader.atom(a, vars)?);
            Ok(())
        }
        Condition::Equality { left, right, .. } => {
            b.eq.push((reader.term(left)?, reader.term(right)?));
            Ok(())
        }
        Condition::Not { condition, span } => match condition.as_ref() {
            Condition::Atom(a) => {
                b.neg.push(reader.atom(a, vars)?);
                Ok(())
            }
            Condition::Equality { left, right, .. } => {
                b.neq.push((reader.term(left)?, reader.term(right)?));
                Ok(())
            }
            _ => Err(refuse(*span)),
        },
        other => Err(refuse(other.span())),
    }
}

/// `b` with each deleted atom that is not among its conditions moved to a block of its own
/// that has it as a condition too.
fn split_deletes(mut b: NForall) -> Vec<NForall> {
    let (inside, outside): (Vec<_>, Vec<_>) = b.del.drain(..).partition(|a| b.pos.contains(a));
    b.del = inside;
    let mut out = Vec::new();
    for a in outside {
        let mut d = NForall { add: Vec::new(), del: vec![a.clone()], ..b.clone() };
        d.pos.push(a);
        out.push(d);
    }
    if !b.add.is_empty() || !b.del.is_empty() {
        out.insert(0, b);
    }
    out
}
