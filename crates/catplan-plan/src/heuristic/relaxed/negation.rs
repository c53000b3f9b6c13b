//! Negative conditions in the relaxation: a negated fact `¬f` for each fact `f` that a
//! negative condition forbids, as Fast Downward's translator makes a negated atom.
//!
//! A NAC that forbids exactly one fact on elements the match fixes (PDDL's `(not (holds ?a
//! ?i))`: one relation part whose legs all point into `L`) becomes, for each ground action,
//! the precondition `¬f` on the universe fact `f` it forbids. `¬f` holds in a state without
//! `f`, and the actions that delete `f` add it. Every real plan stays a relaxed plan: where a
//! real step needs `f` absent, `f` was absent from the start or a step deleted it (rewrites
//! delete only what `L` holds outside the glue), and that step's ground action adds `¬f`. So
//! hmax stays admissible and an infinite value still proves a dead end, while hadd and hFF now
//! count the steps that clear the way (putting an item down before picking the next).
//!
//! Other NACs (several parts, attributes, a leg to the forbidden part itself, a map that
//! identifies parts, a fact on elements of a type some rule creates: see [`keep_exact`]) are
//! left out of the relaxation as before, which is sound.

use super::{Rows, RuleParts};
use catplan_core::{CSet, HomId, ObId, Part, Rule};
use rustc_hash::FxHashMap;

/// A NAC of a rule that forbids one fact: its type and, per hom of the type, the `L` part
/// the fact's leg points at.
#[derive(Clone, Debug)]
pub(super) struct Forbidden {
    pub(super) ob: ObId,
    pub(super) legs: Vec<(HomId, ObId, Part)>,
}

/// The NACs of a rule that forbid one fact each.
pub(super) fn forbidden_facts(rule: &Rule) -> Vec<Forbidden> {
    let s = rule.lhs().schema();
    rule.nacs()
        .iter()
        .filter(|nac| nac.map.is_monic())
        .filter_map(|nac| {
            let in_image = |o: ObId, y: Part| rule.lhs().parts(o).find(|&x| nac.map.at(o, x) == y);
            let mut extra =
                s.obs().flat_map(|o| nac.n.parts(o).map(move |y| (o, y))).filter(|&(o, y)| in_image(o, y).is_none());
            let ((ob, y), None) = (extra.next()?, extra.next()) else { return None };
            if !s.attrs_of(ob).is_empty() {
                return None;
            }
            let legs = s.homs_out(ob).iter().map(|&h| {
                let c = s.hom(h).codom;
                in_image(c, nac.n.subpart(y, h)).map(|x| (h, c, x))
            });
            Some(Forbidden { ob, legs: legs.collect::<Option<_>>()? })
        })
        .collect()
}

/// Keeps the single-fact NACs whose facts point only at elements of types no rule creates.
///
/// The universe may fold several real elements that rules create into one fact, so a fact on
/// created elements can stand for a real element on other elements than the match's; its
/// presence would then forbid a step the real NAC allows, and the relaxation would no longer
/// be optimistic. Elements of types no rule creates are the initial ones, one fact each.
pub(super) fn keep_exact(parts: &mut [RuleParts], s: &catplan_core::Schema) {
    let created = created_types(parts, s);
    for rp in parts.iter_mut() {
        rp.forbidden.retain(|fb| fb.legs.iter().all(|&(_, c, _)| !created[c.idx()]));
    }
}

/// Per object type: whether some rule creates parts of it.
pub(super) fn created_types(parts: &[RuleParts], s: &catplan_core::Schema) -> Vec<bool> {
    let mut created = vec![false; s.n_obs()];
    for rp in parts {
        for &(o, _, _) in &rp.added {
            created[o.idx()] = true;
        }
    }
    created
}

/// The ground actions as the relaxation built them, to be given negated facts.
pub(super) struct Grounded<'a> {
    /// The universe.
    pub(super) u: &'a CSet,
    /// Per object type, per universe element: its fact.
    pub(super) gid: &'a [Vec<u32>],
    /// Per ground action: its rule.
    pub(super) rule_of: &'a [u32],
    /// Per ground action: the facts of its match, flat.
    pub(super) match_facts: &'a Rows,
}

/// Adds the negated facts: numbers them from `n_facts` on, appends them to the preconditions of
/// the actions whose NACs forbid their facts and to the effects of the actions that delete
/// those facts; the facts of `also` (those the goal forbids) are negated too. Returns the
/// pairs `(f, ¬f)`.
pub(super) fn add_negations(
    g: &Grounded<'_>,
    parts: &[RuleParts],
    offsets: &[Vec<usize>],
    also: &[u32],
    n_facts: &mut u32,
    pre: &mut Rows,
    add: &mut Rows,
) -> Vec<(u32, u32)> {
    // Without single-fact NACs there is nothing to add (and split rules' actions, which only
    // plain relaxations have, keep no whole match to read).
    if also.is_empty() && parts.iter().all(|rp| rp.forbidden.is_empty()) {
        return Vec::new();
    }
    let mut elem_of: Vec<Part> = vec![0; *n_facts as usize];
    for col in g.gid {
        for (x, &f) in col.iter().enumerate() {
            elem_of[f as usize] = x as Part;
        }
    }
    let mut neg_of: FxHashMap<u32, u32> = FxHashMap::default();
    let mut pairs = Vec::new();
    for &f in also {
        neg_of.insert(f, *n_facts);
        pairs.push((f, *n_facts));
        *n_facts += 1;
    }
    let n_actions = g.rule_of.len();
    let mut new_pre = Rows::new();
    for a in 0..n_actions {
        let (rp, off) = (&parts[g.rule_of[a] as usize], &offsets[g.rule_of[a] as usize]);
        let facts = g.match_facts.row(a);
        let image = |o: ObId, x: Part| elem_of[facts[off[o.idx()] + x as usize] as usize];
        let mut row: Vec<u32> = pre.row(a).to_vec();
        for fb in &rp.forbidden {
            let Some(f) = forbidden_fact(g, fb, image) else { continue };
            // A fact the match itself holds is no condition on the state: leave it out (sound).
            let (start, end) = (off[fb.ob.idx()], off.get(fb.ob.idx() + 1).copied());
            let held = facts[start..end.unwrap_or(facts.len())].contains(&f);
            if held {
                continue;
            }
            let nf = *neg_of.entry(f).or_insert_with(|| {
                pairs.push((f, *n_facts));
                *n_facts += 1;
                *n_facts - 1
            });
            row.push(nf);
        }
        new_pre.push(row);
    }
    let mut new_add = Rows::new();
    for a in 0..n_actions {
        let (rp, off) = (&parts[g.rule_of[a] as usize], &offsets[g.rule_of[a] as usize]);
        let facts = g.match_facts.row(a);
        let negated = rp.deleted.iter().filter_map(|&(o, x)| neg_of.get(&facts[off[o.idx()] + x as usize]).copied());
        new_add.push(add.row(a).iter().copied().chain(negated));
    }
    *pre = new_pre;
    *add = new_add;
    pairs
}

/// The universe fact a single-fact NAC forbids at a match (`image` of `L` parts), if the
/// universe has it.
fn forbidden_fact(g: &Grounded<'_>, fb: &Forbidden, image: impl Fn(ObId, Part) -> Part) -> Option<u32> {
    let ((h0, c0, x0), rest) = fb.legs.split_first()?;
    let y =
        g.u.incident(image(*c0, *x0), *h0)
            .iter()
            .copied()
            .find(|&y| rest.iter().all(|&(h, c, x)| g.u.subpart(y, h) == image(c, x)))?;
    Some(g.gid[fb.ob.idx()][y as usize])
}
