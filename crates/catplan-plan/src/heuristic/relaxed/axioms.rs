//! Negated derived facts in the relaxation: Fast Downward's negated axioms, where they are
//! small.
//!
//! A negative condition on a derived fact `f` asks that no derivation of `f` fire. The negated
//! fact `¬f` of `negation.rs` has no deleting action to achieve it, since a derived fact goes
//! away only by being derived no more. Here each such `¬f` gets the achievers that say so: the
//! ground derivations whose effect is `f` each fire where all their conditions hold, so `¬f`
//! holds where each of them has a failing condition (a precondition `g` absent, `¬g`; the fact
//! `h` of a negative condition present, `h`). Conditions that always hold (initial facts that
//! no action deletes) cannot fail and are left out. The conjunction over the derivations of
//! the disjunction of their failing conditions, in disjunctive normal form, gives one action
//! of cost 0 per disjunct. Where a failing condition has no relaxed fact (a precondition
//! without a negated fact) or the normal form passes [`MAX_DISJUNCTS`], `¬f` gets an achiever
//! without preconditions: the negative condition is ignored, as the plain relaxation does.
//! Every real plan stays a relaxed plan either way (a real step that needs `f` absent follows
//! a state where every derivation of `f` fails), so hmax stays admissible.

use super::{Rows, RuleParts};
use rustc_hash::FxHashMap;

/// At most this many achievers per negated derived fact.
const MAX_DISJUNCTS: usize = 16;

/// The ground actions being built, to which the achievers are appended.
pub(super) struct Actions<'a> {
    pub(super) pre: &'a mut Rows,
    pub(super) add: &'a mut Rows,
    pub(super) cost_of: &'a mut Vec<f64>,
    pub(super) rule_of: &'a mut Vec<u32>,
    pub(super) match_facts: &'a mut Rows,
}

/// Per fact: whether some ground action deletes it.
pub(super) fn deleted_facts(
    rule_of: &[u32],
    match_facts: &Rows,
    parts: &[RuleParts],
    offsets: &[Vec<usize>],
    n_facts: usize,
) -> Vec<bool> {
    let mut out = vec![false; n_facts];
    for (a, &r) in rule_of.iter().enumerate() {
        let (rp, off, facts) = (&parts[r as usize], &offsets[r as usize], match_facts.row(a));
        for &(o, x) in &rp.deleted {
            out[facts[off[o.idx()] + x as usize] as usize] = true;
        }
    }
    out
}

/// Gives each negated derived fact of `negated` its achievers (see the module).
/// `derived[f]` says whether fact `f` is derived, `fixed[f]` whether it holds in every state.
pub(super) fn negate_derived(derived: &[bool], fixed: &[bool], negated: &[(u32, u32)], out: Actions<'_>) {
    let is = |v: &[bool], f: u32| v.get(f as usize).copied().unwrap_or(false);
    if !negated.iter().any(|&(f, _)| is(derived, f)) {
        return;
    }
    let neg_of: FxHashMap<u32, u32> = negated.iter().copied().collect();
    let pos_of: FxHashMap<u32, u32> = negated.iter().map(|&(f, n)| (n, f)).collect();
    let mut by_head: FxHashMap<u32, Vec<usize>> = FxHashMap::default();
    for a in 0..out.pre.len() {
        for &f in out.add.row(a).iter().filter(|&&f| is(derived, f) && neg_of.contains_key(&f)) {
            by_head.entry(f).or_default().push(a);
        }
    }
    for &(f, nf) in negated.iter().filter(|&&(f, _)| is(derived, f)) {
        let Some(instances) = by_head.get(&f) else { continue };
        let template = instances[0];
        let conjuncts = normal_form(instances, out.pre, fixed, &neg_of, &pos_of).unwrap_or_else(|| vec![Vec::new()]);
        for c in conjuncts {
            out.pre.push(c);
            out.add.push([nf]);
            out.cost_of.push(0.0);
            out.rule_of.push(out.rule_of[template]);
            let row = out.match_facts.row(template).to_vec();
            out.match_facts.push(row);
        }
    }
}

/// The disjunctive normal form of "every derivation in `instances` has a failing condition";
/// `None` where a condition cannot be said or the form is too large.
fn normal_form(
    instances: &[usize],
    pre: &Rows,
    fixed: &[bool],
    neg_of: &FxHashMap<u32, u32>,
    pos_of: &FxHashMap<u32, u32>,
) -> Option<Vec<Vec<u32>>> {
    let mut out: Vec<Vec<u32>> = vec![Vec::new()];
    for &a in instances {
        let mut clause = Vec::new();
        for &p in pre.row(a) {
            if let Some(&h) = pos_of.get(&p) {
                clause.push(h);
            } else if !fixed.get(p as usize).copied().unwrap_or(false) {
                clause.push(*neg_of.get(&p)?);
            }
        }
        clause.sort_unstable();
        clause.dedup();
        let mut next: Vec<Vec<u32>> = Vec::new();
        for c in &out {
            for &l in &clause {
                let mut d = c.clone();
                if let Err(at) = d.binary_search(&l) {
                    d.insert(at, l);
                }
                if !next.contains(&d) {
                    next.push(d);
                }
            }
        }
        if next.len() > MAX_DISJUNCTS {
            return None;
        }
        out = next;
    }
    Some(out)
}
