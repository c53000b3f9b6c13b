//! Action splitting: a rule's relaxed matches found bag by bag, so that the relaxation of a
//! rule whose precondition joins independent choices grounds their sum, not their product.
//!
//! What a relaxed application creates depends only on the *head*: the `L` parts its created
//! parts point at, and what those point at. The kitchen's `move` of a loaf from `from` to `to`
//! creates `InOn(loaf, to)` whatever `from` is; grounded whole it has loaves x things x things
//! ground actions, a million for a thousand things. The other parts of `L` are eliminated one
//! at a time, as variable elimination (or Fast Downward's translator, splitting rules into
//! joins) does: the atoms (top parts, and the auxiliary atoms of earlier bags) that hold the
//! eliminated part are joined into a *bag*, a sub-pattern of `L` searched in the universe on
//! its own. A bag's ground actions cost nothing and add an auxiliary fact keyed by the images of
//! the bag's parts that the rest of `L` still holds; the head's ground actions need the head's
//! tops and the auxiliary facts left, cost what the rule costs and create what it creates.
//!
//! hmax is unchanged: the cheapest way to the head's binding is a minimum over the eliminated
//! parts of a maximum over atoms, and a maximum distributes over a minimum, so it can be taken
//! bag by bag. hadd likewise, except that a fact two atoms share is counted by each of their
//! bags (never less than before). Reachability, and so every proof of a dead end, is
//! unchanged, and attribute variables that two bags share are not correlated across them
//! (which only makes the relaxation more optimistic). Rules are split only when an estimate
//! of the matches says it pays ([`split`]).

use super::{
    bound_plans, existing_duplicates, number_new_facts, BoundPlan, FactTable, Grow, Probe, RelaxError, RuleParts,
};
use crate::limits::Clock;
use crate::successor::Successors;
use catplan_core::{CSet, HomOptions, ObId, ObSet, Part, Rule, SearchPlan, UNDEF};
use rustc_hash::FxHashSet;
use std::ops::ControlFlow;

/// A sub-pattern of `L` searched on its own, with what its ground actions need and add.
#[derive(Clone, Debug)]
pub(crate) struct Bag {
    /// The sub-pattern (closed under the homs).
    pub(crate) pattern: CSet,
    /// Per flat index of `L` ([`RuleParts::flat`]), its part of `pattern` (`UNDEF` if none).
    pub(crate) sub: Vec<Part>,
    /// Flat indices of the `L` tops whose facts the bag's actions need.
    pub(crate) tops: Vec<usize>,
    /// The earlier bags whose auxiliary facts the bag's actions need.
    pub(crate) joins: Vec<usize>,
    /// Flat indices of the parts whose images key the bag's auxiliary fact (the head: none).
    pub(crate) scope: Vec<usize>,
}

/// A rule's relaxation split into bags: the eliminations in order, the head last.
#[derive(Clone, Debug)]
pub(crate) struct Split {
    /// The bags in elimination order; the last one is the head.
    pub(crate) bags: Vec<Bag>,
    /// Flat indices of the head's parts: their facts key the rule's ground actions.
    pub(crate) head: Vec<usize>,
}

/// A split pays when the matches of the whole precondition are estimated at this many times
/// those of its bags together...
const GAIN: f64 = 4.0;

/// ... and at this many at least (the relaxation's cap on ground actions): below it the whole
/// rule is grounded as before, since a split relaxation's relaxed plans choose other achievers
/// (Taskography's lazy GBFS expanded 3,123 states instead of 699 with its rules split).
pub(crate) const WORTH_SPLITTING: f64 = super::MAX_ACTIONS as f64;

/// An atom of the elimination: the flat indices it holds, and whether it is a top of `L` or
/// the auxiliary fact of a bag.
#[derive(Clone, Debug)]
struct Atom {
    scope: Vec<bool>,
    kind: AtomKind,
}

#[derive(Clone, Copy, Debug)]
enum AtomKind {
    Top(usize),
    Aux(usize),
}

/// The shape of `L` the elimination reads: per flat index its type and the flat indices its
/// homs point at.
struct Shape<'a> {
    flat: &'a [(ObId, Part)],
    points_at: Vec<Vec<usize>>,
}

impl Shape<'_> {
    /// `set` with everything its parts point at, transitively.
    fn close(&self, mut set: Vec<bool>) -> Vec<bool> {
        let mut stack: Vec<usize> = (0..set.len()).filter(|&i| set[i]).collect();
        while let Some(i) = stack.pop() {
            for &j in &self.points_at[i] {
                if !std::mem::replace(&mut set[j], true) {
                    stack.push(j);
                }
            }
        }
        set
    }

    /// An estimate of the matches of the sub-pattern `set` in a relaxed universe, where the
    /// relations rules change (`fluent`) may hold every combination of their legs: the product
    /// of the sizes of its free parts, those neither bound nor pointed at by a part of a type
    /// no rule changes.
    fn cost(&self, set: &[bool], bound: &[bool], fluent: &[bool], sizes: &[f64]) -> f64 {
        let mut determined = bound.to_vec();
        for i in (0..set.len()).filter(|&i| set[i] && !fluent[self.flat[i].0.idx()]) {
            for &j in &self.points_at[i] {
                determined[j] = true;
            }
        }
        (0..set.len())
            .filter(|&i| set[i] && !determined[i] && !fluent[self.flat[i].0.idx()])
            .map(|i| sizes[self.flat[i].0.idx()].max(1.0))
            .product()
    }
}

/// The split of a rule's relaxation, if it pays. `bound` marks the flat indices every
/// relevant binding fixes, `fluent` the object types some rule creates or deletes, `sizes` the
/// number of initial parts per type. Only rules whose created parts are all merged into
/// duplicates by a `unique` on kept parts (`probe`), and that keep no negated facts, are split.
/// Rules whose whole precondition is estimated at fewer than `from` matches are not split.
pub(crate) fn split(
    rule: &Rule,
    parts: &RuleParts,
    (bound, fluent, sizes): (&[bool], &[bool], &[f64]),
    from: f64,
) -> Option<Split> {
    let l = rule.lhs();
    let s = l.schema();
    let flat = &parts.flat;
    let mut offsets = vec![0usize; s.n_obs()];
    let mut n = 0;
    for o in s.obs() {
        offsets[o.idx()] = n;
        n += l.n_parts(o) as usize;
    }
    let idx = |o: ObId, p: Part| offsets[o.idx()] + p as usize;
    let points_at = flat
        .iter()
        .map(|&(o, p)| {
            let targets = s.homs_out(o).iter().map(|&h| (s.hom(h).codom, l.subpart(p, h)));
            targets.filter(|&(_, y)| y != UNDEF).map(|(c, y)| idx(c, y)).filter(|&j| j != idx(o, p)).collect()
        })
        .collect();
    let shape = Shape { flat, points_at };
    // The head: what the created parts point at (all kept, else no split), closed.
    let mut support = vec![false; n];
    for &(o, rp, _) in &parts.added {
        for &h in s.homs_out(o) {
            let (c, y) = (s.hom(h).codom, rule.rhs().subpart(rp, h));
            let k = rule.glue().parts(c).find(|&k| rule.r().at(c, k) == y)?;
            support[idx(c, rule.l().at(c, k))] = true;
        }
    }
    let head = shape.close(support);
    if !head.contains(&true) {
        return None;
    }
    let mut atoms: Vec<Atom> = parts
        .tops
        .iter()
        .map(|&(o, p)| {
            let mut one = vec![false; n];
            one[idx(o, p)] = true;
            Atom { scope: shape.close(one), kind: AtomKind::Top(idx(o, p)) }
        })
        .collect();
    let mut bags: Vec<(Vec<bool>, Vec<Atom>, Vec<bool>)> = Vec::new();
    loop {
        let held = |v: usize, atoms: &[Atom]| atoms.iter().any(|a| a.scope[v]);
        let candidates: Vec<usize> = (0..n).filter(|&v| !head[v] && held(v, &atoms)).collect();
        let best = candidates
            .iter()
            .map(|&v| {
                let (joined, rest): (Vec<Atom>, Vec<Atom>) = atoms.iter().cloned().partition(|a| a.scope[v]);
                let bag = union(joined.iter().map(|a| &a.scope), n);
                let keep = union(rest.iter().map(|a| &a.scope).chain([&head]), n);
                let scope: Vec<bool> = (0..n).map(|i| bag[i] && keep[i]).collect();
                let key = (shape.cost(&bag, bound, fluent, sizes), scope.iter().filter(|&&b| b).count());
                (key, bag, joined, rest, scope)
            })
            .min_by(|a, b| a.0 .0.total_cmp(&b.0 .0).then(a.0 .1.cmp(&b.0 .1)));
        let Some((_, bag, joined, rest, scope)) = best else { break };
        atoms = rest;
        atoms.push(Atom { scope: scope.clone(), kind: AtomKind::Aux(bags.len()) });
        bags.push((bag, joined, scope));
    }
    if bags.is_empty() {
        return None;
    }
    let whole = shape.cost(&vec![true; n], bound, fluent, sizes);
    let split_cost: f64 = bags.iter().map(|(bag, _, _)| shape.cost(bag, bound, fluent, sizes)).sum::<f64>()
        + shape.cost(&head, bound, fluent, sizes);
    if whole < GAIN * split_cost || whole < from {
        return None;
    }
    let head_bag = union(atoms.iter().map(|a| &a.scope).chain([&head]), n);
    bags.push((head_bag, atoms, vec![false; n]));
    let bags = bags.into_iter().map(|(set, joined, scope)| bag(l, flat, &offsets, &set, &joined, &scope)).collect();
    Some(Split { bags, head: (0..n).filter(|&i| head[i]).collect() })
}

/// The union of some sets of flat indices.
fn union<'a>(sets: impl Iterator<Item = &'a Vec<bool>>, n: usize) -> Vec<bool> {
    let mut out = vec![false; n];
    for set in sets {
        for (o, &b) in out.iter_mut().zip(set) {
            *o |= b;
        }
    }
    out
}

/// The bag of the hom-closed set `set` of `L`'s flat indices, joining `joined`.
fn bag(l: &CSet, flat: &[(ObId, Part)], offsets: &[usize], set: &[bool], joined: &[Atom], scope: &[bool]) -> Bag {
    let s = l.schema();
    let mut pattern = CSet::new(s.clone());
    for t in s.attrtypes() {
        pattern.set_n_vars(t, l.n_vars(t));
    }
    let mut sub = vec![UNDEF; flat.len()];
    for (i, &(o, _)) in flat.iter().enumerate().filter(|&(i, _)| set[i]) {
        sub[i] = pattern.add_part(o);
    }
    for (i, &(o, p)) in flat.iter().enumerate().filter(|&(i, _)| set[i]) {
        for &h in s.homs_out(o) {
            let y = l.subpart(p, h);
            if y != UNDEF {
                pattern.set_subpart(sub[i], h, sub[offsets[s.hom(h).codom.idx()] + y as usize]);
            }
        }
        for &a in s.attrs_of(o) {
            pattern.set_attr(sub[i], a, l.attr(p, a).clone());
        }
        pattern.set_label(o, sub[i], l.label_arc(o, p).cloned());
    }
    let tops = joined.iter().filter_map(|a| if let AtomKind::Top(t) = a.kind { Some(t) } else { None }).collect();
    let joins = joined.iter().filter_map(|a| if let AtomKind::Aux(b) = a.kind { Some(b) } else { None }).collect();
    Bag { pattern, sub, tops, joins, scope: (0..flat.len()).filter(|&i| scope[i]).collect() }
}

/// A split rule's searches, and what grounding it has made so far.
pub(crate) struct SplitGrounding {
    split: Split,
    /// Per bag: its searches from the relevant bindings restricted to it.
    plans: Vec<Vec<BoundPlan>>,
    /// The whole precondition searched from the head's parts, for a rewrite that creates.
    whole: SearchPlan,
    /// Per bag: its auxiliary facts by the facts of its scope.
    aux: Vec<FactTable<u32>>,
    /// Per bag: the facts of the matches grounded.
    done: Vec<FxHashSet<Box<[u32]>>>,
}

/// What a split rule reads of the relaxation: its parts, the offsets of its flat matches,
/// its relaxed rule and its probe.
pub(crate) type RuleView<'a> = (&'a RuleParts, &'a [usize], &'a Rule, Option<&'a Probe>);

impl SplitGrounding {
    /// The searches of `split` for the relevant `bindings` of `rule`.
    pub(crate) fn new(split: Split, rule: &Rule, parts: &RuleParts, bindings: &[super::Binding]) -> Self {
        let plans = split.bags.iter().map(|b| bound_plans(&b.pattern, &parts.flat, &b.sub, bindings)).collect();
        let opts = HomOptions { monic: ObSet::None, ..Default::default() };
        let head: Vec<(ObId, Part)> = split.head.iter().map(|&i| parts.flat[i]).collect();
        let whole = SearchPlan::compile(rule.lhs(), &opts, &head);
        let n = split.bags.len();
        SplitGrounding { split, plans, whole, aux: vec![FactTable::default(); n], done: vec![FxHashSet::default(); n] }
    }

    /// Grounds every bag's new matches in the universe, in elimination order; returns whether
    /// it made a ground action.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn ground(
        &mut self,
        ri: usize,
        rule: &Rule,
        (rp, offsets, relaxed, probe): RuleView<'_>,
        index: &mut FactTable<u32>,
        made: &mut FactTable<Box<[u32]>>,
        succ: &Successors<'_>,
        out: &mut Grow<'_>,
        clock: &mut Clock,
        max_actions: usize,
    ) -> Result<bool, RelaxError> {
        let n = rp.flat.len();
        let mut changed = false;
        let mut found: Vec<Part> = Vec::new();
        for bi in 0..self.split.bags.len() {
            let bag = &self.split.bags[bi];
            let members: Vec<usize> = (0..n).filter(|&i| bag.sub[i] != UNDEF).collect();
            found.clear();
            for (_, plan, values) in &self.plans[bi] {
                for vs in values {
                    let _ = plan.run(out.u, vs, None, &mut |a| {
                        found.extend(members.iter().map(|&i| a.get(rp.flat[i].0, bag.sub[i])));
                        ControlFlow::Continue(())
                    });
                }
            }
            let is_head = bi + 1 == self.split.bags.len();
            for m in found.chunks(members.len()) {
                if clock.expired() {
                    return Err(RelaxError::Deadline);
                }
                let mut images = vec![UNDEF; n];
                for (&i, &y) in members.iter().zip(m) {
                    images[i] = y;
                }
                let fact = |gid: &[Vec<u32>], i: usize| gid[rp.flat[i].0.idx()][images[i] as usize];
                let key: Box<[u32]> = members.iter().map(|&i| fact(out.gid, i)).collect();
                if self.done[bi].contains(&key) {
                    continue;
                }
                let aux_of = |j: usize| -> Option<u32> {
                    let k: Box<[u32]> = self.split.bags[j].scope.iter().map(|&i| fact(out.gid, i)).collect();
                    self.aux[j].get(&k).copied()
                };
                let Some(joined) = bag.joins.iter().map(|&j| aux_of(j)).collect::<Option<Vec<u32>>>() else { continue };
                let mut needs: Vec<u32> = bag.tops.iter().map(|&i| fact(out.gid, i)).chain(joined).collect();
                needs.sort_unstable();
                needs.dedup();
                let (cost, adds): (f64, Box<[u32]>) = if is_head {
                    let ckey: Box<[u32]> = rp
                        .creation_key()
                        .map(|(o, x)| out.gid[o.idx()][images[offsets[o.idx()] + x as usize] as usize])
                        .collect();
                    if !made.contains_key(&ckey) {
                        let created = self.create(ri, &images, rp, offsets, relaxed, probe, succ, out)?;
                        made.insert(ckey.clone(), created);
                    }
                    index.insert(key.clone(), out.cost_of.len() as u32);
                    (rule.cost, made[&ckey].clone())
                } else {
                    let scope: Box<[u32]> = bag.scope.iter().map(|&i| fact(out.gid, i)).collect();
                    let next = *out.n_facts;
                    let f = *self.aux[bi].entry(scope).or_insert_with(|| next);
                    if f == next {
                        *out.n_facts += 1;
                        out.auxiliary.push(f);
                    }
                    (0.0, Box::new([f]))
                };
                self.done[bi].insert(key.clone());
                out.push(ri, cost, &needs, &adds, &key);
                if out.cost_of.len() > max_actions {
                    return Err(RelaxError::TooLarge { what: "ground actions", cap: max_actions });
                }
                changed = true;
            }
        }
        Ok(changed)
    }

    /// The facts a relaxed application at the head's `images` (flat, the rest `UNDEF`)
    /// creates: duplicates that exist, else those of a rewrite at some whole match.
    #[allow(clippy::too_many_arguments)]
    fn create(
        &self,
        ri: usize,
        images: &[Part],
        rp: &RuleParts,
        offsets: &[usize],
        relaxed: &Rule,
        probe: Option<&Probe>,
        succ: &Successors<'_>,
        out: &mut Grow<'_>,
    ) -> Result<Box<[u32]>, RelaxError> {
        let added = &rp.added;
        if let Some(dups) = existing_duplicates(out.u, probe, images, offsets) {
            return Ok(dups.iter().zip(added).map(|(&y, &(o, _, _))| out.gid[o.idx()][y as usize]).collect());
        }
        let head: Vec<Part> = self.split.head.iter().map(|&i| images[i]).collect();
        let mut whole: Option<Vec<Part>> = None;
        let _ = self.whole.run(out.u, &head, None, &mut |a| {
            whole = Some(rp.flat.iter().map(|&(o, x)| a.get(o, x)).collect());
            ControlFlow::Break(())
        });
        let err = |e: String| RelaxError::Rewrite { rule: relaxed.name.clone(), err: e };
        let whole = whole.ok_or_else(|| err("no whole match extends the head's".into()))?;
        *out.rewrites += 1;
        let m = succ.unflatten(ri, &whole, out.u);
        let u = std::mem::replace(out.u, CSet::new(out.u.schema().clone()));
        let rw = relaxed.rewrite_owned(u, &m).map_err(|e| err(e.to_string()))?;
        let (grown, created) = number_new_facts(rw, out.gid, out.n_facts, added)?;
        *out.u = grown;
        Ok(created)
    }
}

#[cfg(test)]
mod tests {
    use super::super::{Relaxation, RelaxedKind, MAX_ACTIONS};
    use crate::builder::{instance, Block, GoalBuilder, RuleBuilder};
    use crate::problem::Problem;
    use crate::successor::Successors;
    use catplan_core::SchemaBuilder;
    use std::sync::Arc;

    /// Carts in rooms and boxes on carts: `push` moves a cart through a door, `shift` moves a
    /// box between two carts in one room (whose relaxation, grounded whole, has carts x carts
    /// x rooms actions). `at[c]` is cart c's room, `on[b]` box b's cart; the goal puts box 0
    /// on a cart in the last room.
    fn building(rooms: usize, at: &[usize], on: &[usize]) -> Problem {
        let mut b = SchemaBuilder::new();
        let [room, door, cart, bx, cart_at, box_on] =
            ["Room", "Door", "Cart", "Box", "CartAt", "BoxOn"].map(|n| b.add_ob(n).unwrap());
        b.add_hom("door_from", door, room).unwrap();
        b.add_hom("door_to", door, room).unwrap();
        let ca = [b.add_hom("cart_of", cart_at, cart).unwrap(), b.add_hom("cart_room", cart_at, room).unwrap()];
        let bo = [b.add_hom("box_of", box_on, bx).unwrap(), b.add_hom("box_cart", box_on, cart).unwrap()];
        b.add_unique(cart_at, ca.to_vec()).unwrap();
        b.add_unique(box_on, bo.to_vec()).unwrap();
        let s = Arc::new(b.build());
        let mut init = Block::new();
        for r in 0..rooms {
            init = init.gen(&format!("r{r}"), "Room");
        }
        for r in 0..rooms - 1 {
            for (d, (x, y)) in [(r, r + 1), (r + 1, r)].into_iter().enumerate() {
                let n = format!("d{r}_{d}");
                init = init
                    .gen(&n, "Door")
                    .eq(&format!("{n}.door_from"), &format!("r{x}"))
                    .eq(&format!("{n}.door_to"), &format!("r{y}"));
            }
        }
        for (c, &r) in at.iter().enumerate() {
            let n = format!("a{c}");
            init = init.gen(&format!("c{c}"), "Cart").gen(&n, "CartAt");
            init = init.eq(&format!("{n}.cart_of"), &format!("c{c}")).eq(&format!("{n}.cart_room"), &format!("r{r}"));
        }
        for (i, &c) in on.iter().enumerate() {
            let n = format!("o{i}");
            init = init.gen(&format!("b{i}"), "Box").gen(&n, "BoxOn");
            init = init.eq(&format!("{n}.box_of"), &format!("b{i}")).eq(&format!("{n}.box_cart"), &format!("c{c}"));
        }
        let push = RuleBuilder::new(&s, "push")
            .keep("c", "Cart")
            .keep("d", "Door")
            .keep("x", "Room")
            .keep("y", "Room")
            .eq("d.door_from", "x")
            .eq("d.door_to", "y")
            .delete("a", "CartAt")
            .eq("a.cart_of", "c")
            .eq("a.cart_room", "x")
            .add("a2", "CartAt")
            .eq("a2.cart_of", "c")
            .eq("a2.cart_room", "y");
        let shift = RuleBuilder::new(&s, "shift")
            .keep("b", "Box")
            .keep("c1", "Cart")
            .keep("c2", "Cart")
            .keep("r", "Room")
            .keep("a1", "CartAt")
            .eq("a1.cart_of", "c1")
            .eq("a1.cart_room", "r")
            .keep("a2", "CartAt")
            .eq("a2.cart_of", "c2")
            .eq("a2.cart_room", "r")
            .delete("o", "BoxOn")
            .eq("o.box_of", "b")
            .eq("o.box_cart", "c1")
            .add("o2", "BoxOn")
            .eq("o2.box_of", "b")
            .eq("o2.box_cart", "c2");
        let goal = Block::new()
            .gen("b0", "Box")
            .gen("c", "Cart")
            .gen(&format!("r{}", rooms - 1), "Room")
            .gen("o", "BoxOn")
            .eq("o.box_of", "b0")
            .eq("o.box_cart", "c")
            .gen("a", "CartAt")
            .eq("a.cart_of", "c")
            .eq("a.cart_room", &format!("r{}", rooms - 1));
        let goal = GoalBuilder::new(&s, goal).pin_same(&["b0", &format!("r{}", rooms - 1)]).build().unwrap();
        let rules = vec![push.build().unwrap(), shift.build().unwrap()];
        Problem::new(s.clone(), instance(&s, &init).unwrap(), rules, goal).unwrap()
    }

    /// The relaxation of `p` from its initial state, split where it pays or never.
    fn relaxation(p: &Problem, split: bool) -> Relaxation {
        let init = crate::replay::keep_labels(&p.init, &p.identifying_labels());
        let succ = Successors::new(&p.rules);
        // (Every rule whose split pays is split, however small the problem.)
        let from = split.then_some(0.0);
        Relaxation::build_with((p, &init, None), &succ, (false, &[], &[]), from, MAX_ACTIONS, (&[], &[]), None).unwrap()
    }

    #[test]
    fn split_relaxations_estimate_as_whole_ones_do() {
        // Carts spread over the rooms, boxes on various carts: hmax and the dead-end verdicts
        // agree, hadd never drops, and the split grounds fewer actions.
        // Rooms, carts and boxes, placed by a fixed pseudo-random walk (enough carts that the
        // split pays).
        let mut seed = 7u64;
        let mut next = |n: usize| {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 33) as usize % n
        };
        let mut cases = Vec::new();
        for (rooms, carts, boxes) in [(4, 20, 2), (5, 30, 3), (3, 25, 1), (6, 24, 3), (2, 40, 4)] {
            let at: Vec<usize> = (0..carts).map(|_| next(rooms)).collect();
            let on: Vec<usize> = (0..boxes).map(|_| next(carts)).collect();
            cases.push((rooms, at, on));
        }
        for (rooms, at, on) in cases {
            let p = building(rooms, &at, &on);
            let (mut whole, mut split) = (relaxation(&p, false), relaxation(&p, true));
            let (fw, fs) = (whole.init_facts(), split.init_facts());
            for kind in [RelaxedKind::Max, RelaxedKind::Add, RelaxedKind::Ff] {
                let (hw, _) = whole.evaluate(&fw, kind, true, false);
                let (hs, pref) = split.evaluate(&fs, kind, true, false);
                match kind {
                    RelaxedKind::Max => assert_eq!(hw, hs, "hmax, {rooms} rooms, carts at {at:?}, boxes on {on:?}"),
                    _ => assert!(hs >= hw && hs.is_finite() == hw.is_finite(), "{kind:?}: {hs} vs {hw}"),
                }
                assert!(hs == 0.0 || !pref.is_empty(), "a relaxed plan with no preferred action");
            }
            assert!(split.size().1 < whole.size().1, "{:?} vs {:?}", split.size(), whole.size());
        }
    }

    #[test]
    fn many_carts_ground_linearly() {
        // 300 carts in 3 rooms: shift grounded whole has 300 x 300 x 3 matches.
        let at: Vec<usize> = (0..300).map(|c| c % 3).collect();
        let p = building(3, &at, &[0]);
        let mut split = relaxation(&p, true);
        let actions = split.size().1;
        assert!(actions < 20_000, "{actions} ground actions");
        let f = split.init_facts();
        assert_eq!(split.evaluate(&f, RelaxedKind::Max, false, false).0, 2.0);
    }
}
