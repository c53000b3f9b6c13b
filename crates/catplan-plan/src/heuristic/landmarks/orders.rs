//! Reasonable orderings (Hoffmann, Porteous and Sebastia 2004, as Fast Downward's
//! `lm_reasonable_orders_hps` approximates them): `a` is reasonably ordered before `b` when
//! reaching `b` first would mean undoing `b` on the way to `a` (they *interfere*). Tried for a
//! goal landmark `b` against every landmark, for another `b` against the landmarks that share
//! a later landmark with it and their ancestors.
//!
//! Without Fast Downward's mutex groups, two facts are taken as mutually exclusive where they
//! do not both hold at the start and every action adding one deletes the other and does not
//! add it (then no reachable state holds both).

use super::graph::{Graph, Order};
use super::reach::Reach;
use crate::heuristic::relaxed::Relaxation;
use crate::limits::Clock;
use rustc_hash::{FxHashMap, FxHashSet};
use std::cell::RefCell;
use std::time::Instant;

/// Adds the reasonable orderings between the graph's fact landmarks (those found by
/// `deadline`).
pub(crate) fn add_reasonable_orders(
    graph: &mut Graph,
    relax: &Relaxation,
    reach: &Reach<'_>,
    deadline: Option<Instant>,
) {
    let facts: Vec<Option<u32>> =
        (0..graph.slots() as u32).map(|i| Some(graph.facts(i)).filter(|f| f.len() == 1).map(|f| f[0])).collect();
    let it = Interference { relax, reach, deletes: RefCell::default() };
    let mut clock = Clock::new(deadline);
    let mut found = Vec::new();
    for (b, fb) in facts.iter().enumerate().filter_map(|(b, f)| Some((b as u32, (*f)?))) {
        if reach.at_start(fb) {
            continue;
        }
        let candidates: Vec<u32> =
            if graph.is_goal(b) { (0..graph.slots() as u32).collect() } else { siblings(graph, b) };
        for a in candidates.into_iter().filter(|&a| a != b) {
            if clock.expired() {
                return found.into_iter().for_each(|(a, b)| graph.order(a, b, Order::Reasonable));
            }
            let Some(fa) = facts[a as usize] else { continue };
            if it.interferes(graph, a, fa, fb, &facts) {
                found.push((a, b));
            }
        }
    }
    found.into_iter().for_each(|(a, b)| graph.order(a, b, Order::Reasonable));
}

/// The landmarks that, with `b` ordered greedy-necessarily before some landmark, are
/// ordered (naturally or more) before it too, and their ancestors.
fn siblings(graph: &Graph, b: u32) -> Vec<u32> {
    let mut seen: FxHashSet<u32> = FxHashSet::default();
    let mut stack = Vec::new();
    for (&c, _) in graph.children(b).iter().filter(|(_, &k)| k >= Order::GreedyNecessary) {
        for (&p, _) in graph.parents(c).iter().filter(|(&p, &k)| k >= Order::Natural && p != b) {
            if seen.insert(p) {
                stack.push(p);
            }
        }
    }
    while let Some(x) = stack.pop() {
        for (&p, _) in graph.parents(x).iter().filter(|(_, &k)| k >= Order::Natural) {
            if seen.insert(p) {
                stack.push(p);
            }
        }
    }
    let mut out: Vec<u32> = seen.into_iter().collect();
    out.sort_unstable();
    out
}

/// What the interference test reads: the achievers and the real deletes of the actions.
struct Interference<'a> {
    relax: &'a Relaxation,
    reach: &'a Reach<'a>,
    /// The real deletes of the actions looked at so far.
    deletes: RefCell<FxHashMap<u32, Vec<u32>>>,
}

impl Interference<'_> {
    /// Whether reaching fact `fb` (landmark `b`'s) before fact `fa` (landmark `a`'s) forces
    /// undoing `fb` to reach `fa`: they are exclusive, every achiever of `fa` deletes `fb`
    /// or adds a fact exclusive with it, or a greedy-necessary predecessor of `a` is.
    fn interferes(&self, graph: &Graph, a: u32, fa: u32, fb: u32, facts: &[Option<u32>]) -> bool {
        let achievers = self.rule_achievers(fa);
        if !achievers.is_empty() && achievers.iter().all(|&x| self.deletes(x, fb)) {
            return true;
        }
        if self.exclusive(fa, fb) {
            return true;
        }
        let mut shared: Vec<u32> = achievers.first().map_or_else(Vec::new, |&x| self.relax.adds(x as usize).to_vec());
        for &x in achievers.iter().skip(1) {
            let adds = self.relax.adds(x as usize);
            shared.retain(|e| adds.contains(e));
        }
        if shared.iter().any(|&e| e != fa && self.exclusive(e, fb)) {
            return true;
        }
        let gn = graph.parents(a).iter().filter(|(_, &k)| k == Order::GreedyNecessary);
        gn.filter_map(|(&x, _)| facts[x as usize]).any(|fx| self.exclusive(fx, fb))
    }

    /// Whether action `a` deletes fact `f` in the real problem.
    fn deletes(&self, a: u32, f: u32) -> bool {
        let mut known = self.deletes.borrow_mut();
        known.entry(a).or_insert_with(|| self.relax.deletes(a as usize)).binary_search(&f).is_ok()
    }

    /// The rule actions (goal actions aside) adding `f`.
    fn rule_achievers(&self, f: u32) -> Vec<u32> {
        let n = self.relax.rule_actions() as u32;
        self.reach.achievers(f).iter().copied().filter(|&x| x < n).collect()
    }

    /// Whether no reachable state holds both facts (as far as the deletes show).
    fn exclusive(&self, f: u32, g: u32) -> bool {
        if f == g || (self.reach.at_start(f) && self.reach.at_start(g)) {
            return false;
        }
        let undoes = |x: u32, y: u32| {
            self.rule_achievers(x).iter().all(|&a| self.deletes(a, y) && !self.relax.adds(a as usize).contains(&y))
        };
        undoes(f, g) && undoes(g, f)
    }
}
