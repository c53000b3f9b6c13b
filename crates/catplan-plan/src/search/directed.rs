//! Directed successors: the matches of a state's preferred actions, found by binding the `L`
//! parts that key each relaxed action to the state's elements holding those facts. A state with
//! a million possible moves (a thousand loaves, each to any of a thousand places) then follows
//! its relaxed plan without enumerating them; the lazy search enumerates the rest only when it
//! gets to them ([`super::lazy`]).

use super::Engine;
use crate::store::StateId;
use catplan_core::{ObId, Part, SearchPlan};
use rustc_hash::{FxHashMap, FxHashSet};
use std::ops::ControlFlow;

/// Searches of a rule's `L` from some bound parts, by rule and bound parts.
pub(crate) type Plans = FxHashMap<(usize, Vec<(ObId, Part)>), SearchPlan>;

/// A state with at least this many matches has its successors directed.
pub(crate) const DIRECTED_FROM: usize = 20_000;

impl Engine<'_, '_> {
    /// Whether state `id` has at least `n` matches (counted until there are `n`).
    pub(crate) fn has_matches(&self, id: StateId, n: usize) -> bool {
        if self.ground.is_some() {
            return false;
        }
        let mut count = 0;
        let flow = self.succ.for_each_match(self.store.get(id), &mut |_, _| {
            count += 1;
            if count >= n {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        });
        flow.is_break()
    }

    /// Every match in state `id`, as [`Engine::matches`], stopping at a limit (then the
    /// matches so far, and the limit is pending).
    pub(crate) fn matches_until_limit(&mut self, id: StateId) -> Vec<(usize, Box<[Part]>)> {
        let mut out = Vec::new();
        let mut hit = None;
        let (succ, x, budget) = (&self.succ, self.store.get(id), &mut self.budget);
        let _ = succ.for_each_match(x, &mut |rule, m| {
            if out.len() % 1024 == 1023 {
                hit = budget.check(0, || 0);
                if hit.is_some() {
                    return ControlFlow::Break(());
                }
            }
            out.push((rule, succ.flatten(rule, m)));
            ControlFlow::Continue(())
        });
        if hit.is_some() {
            self.pending_limit = hit;
        }
        self.stats.matches += out.len() as u64;
        out
    }

    /// The matches, in state `id`, of the preferred ground actions `preferred` (in action
    /// order, each once): per action, its rule searched with the parts that key the action
    /// bound to elements of the state that hold their facts.
    pub(crate) fn directed_matches(&mut self, id: StateId, preferred: &FxHashSet<u32>) -> Vec<(usize, Box<[Part]>)> {
        let Some(facts) = self.facts[id as usize].clone() else { return Vec::new() };
        let mut holder: FxHashMap<u32, Part> = FxHashMap::default();
        for col in facts.iter() {
            for (p, &f) in col.iter().enumerate() {
                holder.entry(f).or_insert(p as Part);
            }
        }
        let mut actions: Vec<u32> = preferred.iter().copied().collect();
        actions.sort_unstable();
        let mut out: Vec<(usize, Box<[Part]>)> = Vec::new();
        let mut seen: FxHashSet<(usize, Box<[Part]>)> = FxHashSet::default();
        for a in actions {
            // (Actions of `forall` blocks, relaxed as rules of their own, are no rule's match.)
            let Some((rule, shape, key)) = self.heuristic.binding_of(a).filter(|b| b.0 < self.problem.rules.len())
            else {
                continue;
            };
            let Some(initial) = key.iter().map(|f| holder.get(f).copied()).collect::<Option<Vec<Part>>>() else {
                continue;
            };
            let r = &self.problem.rules[rule];
            let plan = self
                .directed
                .entry((rule, shape.clone()))
                .or_insert_with(|| SearchPlan::compile(r.lhs(), &r.hom_options(), &shape));
            let (succ, x) = (&self.succ, self.store.get(id));
            let _ = succ.compiled(rule).for_each_match_from(plan, x, &initial, &mut |m| {
                let images = succ.flatten(rule, m);
                if seen.insert((rule, images.clone())) {
                    out.push((rule, images));
                }
                ControlFlow::Continue(())
            });
        }
        self.stats.matches += out.len() as u64;
        out
    }
}
