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

/// The negated facts, by fact and by negation, with the derived ones still to give achievers.
struct Negations {
    neg_of: FxHashMap<u32, u32>,
    pos_of: FxHashMap<u32, u32>,
    /// Negated derived facts made here (a derivation's derived condition that no negative
    /// condition forbids): they hold where their fact does not, as all negated facts.
    new: Vec<(u32, u32)>,
    todo: Vec<(u32, u32)>,
}

impl Negations {
    /// The negated fact of `f`, made if `f` is derived and has none; `None` for another fact
    /// without one.
    fn of(&mut self, f: u32, derived: bool, n_facts: &mut u32) -> Option<u32> {
        if let Some(&n) = self.neg_of.get(&f) {
            return Some(n);
        }
        if !derived {
            return None;
        }
        let n = *n_facts;
        *n_facts += 1;
        self.neg_of.insert(f, n);
        self.pos_of.insert(n, f);
        self.new.push((f, n));
        self.todo.push((f, n));
        Some(n)
    }
}

/// Gives each negated derived fact of `negated` its achievers (see the module), making the
/// negated facts of derived conditions they need; returns those new pairs `(f, ¬f)`.
/// `derived[f]` says whether fact `f` is derived, `fixed[f]` whether it holds in every state.
pub(super) fn negate_derived(
    derived: &[bool],
    fixed: &[bool],
    negated: &[(u32, u32)],
    n_facts: &mut u32,
    out: Actions<'_>,
) -> Vec<(u32, u32)> {
    let is = |v: &[bool], f: u32| v.get(f as usize).copied().unwrap_or(false);
    let todo: Vec<(u32, u32)> = negated.iter().copied().filter(|&(f, _)| is(derived, f)).collect();
    if todo.is_empty() {
        return Vec::new();
    }
    let mut by_head: FxHashMap<u32, Vec<usize>> = FxHashMap::default();
    for a in 0..out.pre.len() {
        for &f in out.add.row(a).iter().filter(|&&f| is(derived, f)) {
            by_head.entry(f).or_default().push(a);
        }
    }
    let mut negs = Negations {
        neg_of: negated.iter().copied().collect(),
        pos_of: negated.iter().map(|&(f, n)| (n, f)).collect(),
        new: Vec::new(),
        todo,
    };
    while let Some((f, nf)) = negs.todo.pop() {
        let Some(instances) = by_head.get(&f) else { continue };
        let template = instances[0];
        let mut literal = |p: u32| -> Option<Option<u32>> {
            if let Some(&h) = negs.pos_of.get(&p) {
                return Some(Some(h));
            }
            if is(fixed, p) {
                return Some(None);
            }
            negs.of(p, is(derived, p), n_facts).map(Some)
        };
        let conjuncts = normal_form(instances, out.pre, &mut literal).unwrap_or_else(|| vec![Vec::new()]);
        for c in conjuncts {
            out.pre.push(c);
            out.add.push([nf]);
            out.cost_of.push(0.0);
            out.rule_of.push(out.rule_of[template]);
            let row = out.match_facts.row(template).to_vec();
            out.match_facts.push(row);
        }
    }
    negs.new
}

/// The disjunctive normal form of "every derivation in `instances` has a failing condition",
/// `literal(p)` giving the failing literal of precondition `p` (`Some(None)`: it cannot fail);
/// `None` where a condition cannot be said or the form is too large.
fn normal_form(
    instances: &[usize],
    pre: &Rows,
    literal: &mut dyn FnMut(u32) -> Option<Option<u32>>,
) -> Option<Vec<Vec<u32>>> {
    let mut out: Vec<Vec<u32>> = vec![Vec::new()];
    for &a in instances {
        let mut clause = Vec::new();
        for &p in pre.row(a) {
            clause.extend(literal(p)?);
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
