//! Richter, Helmert and Westphal's landmarks (2008; Fast Downward's `lm_rhw`), found by
//! back-chaining from the goal in the relaxation. For a landmark not holding at the start,
//! its possible first achievers are the actions adding it whose preconditions the relaxation
//! reaches without any of its achievers; a fact all of them need is a landmark ordered
//! greedy-necessarily before it, and so is a disjunction of facts of one predicate (one
//! object type) of which each of them needs one, up to [`MAX_DISJUNCTION`] facts (Fast
//! Downward groups by predicate alone, and so do we).
//!
//! The goal itself is the first landmark (the relaxation's goal fact, whose achievers are the
//! goal's matches), left out of the result. Facts of split rules' intermediate steps are
//! chained through and left out too (their orderings pass to their neighbours as natural
//! ones); negated and numeric facts, which no state holds, are never landmarks.

use super::graph::{Graph, Order};
use super::reach::Reach;
use crate::heuristic::relaxed::Relaxation;
use catplan_core::ObId;
use rustc_hash::{FxHashMap, FxHashSet};
use std::collections::VecDeque;
use std::time::Instant;

/// The largest disjunctive landmark kept (Fast Downward's bound: fewer than five facts).
pub(crate) const MAX_DISJUNCTION: usize = 4;

/// The RHW landmarks of a relaxation, with their greedy-necessary orderings (those found
/// by `deadline`, if it passes first: fewer landmarks, each still one).
pub(crate) fn rhw_landmarks(relax: &Relaxation, reach: &mut Reach<'_>, deadline: Option<Instant>) -> Graph {
    // Every fact landmark of the relaxation is one of Zhu and Givan's: the only facts
    // forward orders can reach.
    let mut candidates = vec![false; relax.size().0 + 1];
    relax.landmark_facts().into_iter().for_each(|f| candidates[f as usize] = true);
    let mut b = Builder {
        relax,
        countable: relax.countable_facts(),
        candidates,
        types: relax.fact_types(),
        graph: Graph::default(),
        open: VecDeque::new(),
        later: Vec::new(),
    };
    let root = b.graph.add(Box::new([relax.goal_fact()]));
    b.open.push_back(root);
    // (Each step sweeps the whole relaxation: the clock is read every time.)
    while let Some(i) = b.open.pop_front() {
        if deadline.is_some_and(|d| Instant::now() >= d) {
            break;
        }
        if !b.graph.is_removed(i) {
            b.back_chain(reach, i);
        }
    }
    b.add_forward_orders();
    let goal: Vec<u32> = b.graph.parents(root).keys().copied().filter(|&p| !b.graph.is_disjunctive(p)).collect();
    goal.into_iter().for_each(|p| b.graph.set_goal(p));
    let aux = |g: &Graph, i: u32| i == root || g.facts(i).iter().any(|&f| relax.is_auxiliary(f));
    let graph = b.graph;
    let drop: Vec<bool> = (0..graph.slots() as u32).map(|i| !graph.is_removed(i) && aux(&graph, i)).collect();
    graph.without(|i| drop[i as usize])
}

/// The graph being built and the landmarks still to chain back from.
struct Builder<'r> {
    relax: &'r Relaxation,
    countable: Vec<bool>,
    /// The facts forward orders may reach (the label-propagation landmarks).
    candidates: Vec<bool>,
    types: Vec<Option<ObId>>,
    graph: Graph,
    open: VecDeque<u32>,
    /// Per landmark chained back from: the facts reachable only after it (Fast Downward's
    /// forward orders: it is ordered naturally before those that are fact landmarks).
    later: Vec<(u32, Vec<u32>)>,
}

impl Builder<'_> {
    /// Finds the landmarks ordered before landmark `i` from its possible first achievers.
    fn back_chain(&mut self, reach: &mut Reach<'_>, i: u32) {
        let facts: Box<[u32]> = self.graph.facts(i).into();
        if facts.iter().any(|&f| reach.at_start(f)) {
            return;
        }
        let (first, later) = first_achievers(self.relax, reach, &facts, &self.candidates);
        self.later.push((i, later));
        if first.is_empty() {
            return;
        }
        for p in shared_needs(self.relax, &first) {
            if self.countable[p as usize] || self.relax.is_auxiliary(p) {
                let j = self.fact_landmark(p);
                self.graph.order(j, i, Order::GreedyNecessary);
            }
        }
        for set in self.disjunctions(&first) {
            if let Some(j) = self.disjunctive_landmark(reach, set) {
                self.graph.order(j, i, Order::GreedyNecessary);
            }
        }
    }

    /// Orders each landmark naturally before the fact landmarks reachable only after it.
    fn add_forward_orders(&mut self) {
        for (i, later) in std::mem::take(&mut self.later) {
            let after: Vec<u32> = later.into_iter().filter_map(|f| self.graph.simple(f)).collect();
            if !self.graph.is_removed(i) {
                after.into_iter().for_each(|j| self.graph.order(i, j, Order::Natural));
            }
        }
    }

    /// The fact landmark of `f`, added (and queued) if new; a disjunctive landmark holding
    /// `f` gives way to it.
    fn fact_landmark(&mut self, f: u32) -> u32 {
        if let Some(j) = self.graph.simple(f) {
            return j;
        }
        if let Some(d) = self.graph.disjunctive_of(f) {
            self.graph.remove(d);
        }
        let j = self.graph.add(Box::new([f]));
        self.open.push_back(j);
        j
    }

    /// The disjunctive landmark of `set`: the one there, or a new one (queued); none if a
    /// fact of it holds at the start, is a fact landmark, or is in another disjunction.
    fn disjunctive_landmark(&mut self, reach: &Reach<'_>, set: Box<[u32]>) -> Option<u32> {
        if set.iter().any(|&f| reach.at_start(f) || self.graph.simple(f).is_some()) {
            return None;
        }
        let held: Vec<u32> = set.iter().filter_map(|&f| self.graph.disjunctive_of(f)).collect();
        match held.first() {
            Some(&d) if held.len() == set.len() && held.iter().all(|&x| x == d) && self.graph.facts(d) == &*set => {
                Some(d)
            }
            Some(_) => None,
            None => {
                let j = self.graph.add(set);
                self.open.push_back(j);
                Some(j)
            }
        }
    }

    /// The disjunctions of the first achievers' preconditions: per object type, the facts of
    /// it that some achiever needs (fact landmarks aside), where every achiever needs one
    /// and there are two to [`MAX_DISJUNCTION`].
    fn disjunctions(&self, first: &[u32]) -> Vec<Box<[u32]>> {
        let mut by_type: FxHashMap<ObId, (Vec<u32>, usize, u32)> = FxHashMap::default();
        for (k, &a) in first.iter().enumerate() {
            for &p in self.relax.needs(a as usize) {
                let Some(o) = self.types[p as usize].filter(|_| self.countable[p as usize]) else { continue };
                if self.graph.simple(p).is_some() {
                    continue;
                }
                let (facts, users, last) = by_type.entry(o).or_insert((Vec::new(), 0, u32::MAX));
                facts.push(p);
                if *last != k as u32 {
                    *users += 1;
                    *last = k as u32;
                }
            }
        }
        let mut out: Vec<Box<[u32]>> = by_type
            .into_values()
            .filter(|(_, users, _)| *users == first.len())
            .map(|(mut facts, _, _)| {
                facts.sort_unstable();
                facts.dedup();
                facts.into_boxed_slice()
            })
            .filter(|f| (2..=MAX_DISJUNCTION).contains(&f.len()))
            .collect();
        out.sort_unstable();
        out
    }
}

/// The achievers of `facts` whose preconditions the relaxation reaches without any of them,
/// and the `candidates` it does not reach so that no achiever of `facts` adds (so they
/// hold only strictly after one of `facts` has).
fn first_achievers(
    relax: &Relaxation,
    reach: &mut Reach<'_>,
    facts: &[u32],
    candidates: &[bool],
) -> (Vec<u32>, Vec<u32>) {
    let mut all: Vec<u32> = facts.iter().flat_map(|&f| reach.achievers(f).iter().copied()).collect();
    all.sort_unstable();
    all.dedup();
    let with: FxHashSet<u32> = all.iter().flat_map(|&a| relax.adds(a as usize).iter().copied()).collect();
    let reached = reach.without(facts);
    let later = (0..reached.len() as u32)
        .filter(|&f| !reached[f as usize] && candidates[f as usize] && !with.contains(&f))
        .collect();
    all.retain(|&a| relax.needs(a as usize).iter().all(|&p| reached[p as usize]));
    (all, later)
}

/// The facts every one of the actions `first` (at least one) needs.
fn shared_needs(relax: &Relaxation, first: &[u32]) -> Vec<u32> {
    let mut common = relax.needs(first[0] as usize).to_vec();
    for &a in &first[1..] {
        let needs = relax.needs(a as usize);
        common.retain(|p| needs.contains(p));
    }
    common
}
