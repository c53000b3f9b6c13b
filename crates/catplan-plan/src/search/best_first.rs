//! Eager best-first search: uniform-cost (`f = g`), A* (`f = g + h`), weighted A*
//! (`f = g + w·h`) and greedy best-first (`f = h`). Successors are evaluated when generated;
//! the goal is tested when a state is expanded, so uniform-cost search and A* with an
//! admissible heuristic return optimal plans. A state reached again more cheaply gets the
//! cheaper path; if it was already expanded it is reopened (needed for optimality when the
//! heuristic is admissible but not consistent). Greedy search can take preferred operators
//! from a second queue, alternating with the first.

use super::{Algorithm, Engine, Outcome};
use crate::store::{Lookup, StateId};
use rustc_hash::FxHashSet;
use std::cmp::{Ordering, Reverse};
use std::collections::BinaryHeap;

/// A queue entry: ordered by `f`, then `h`, then insertion order.
#[derive(Clone, Copy, Debug)]
struct Entry {
    f: f64,
    h: f64,
    seq: u64,
    id: StateId,
    g: f64,
}

impl PartialEq for Entry {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Entry {
    fn cmp(&self, o: &Self) -> Ordering {
        self.f.total_cmp(&o.f).then(self.h.total_cmp(&o.h)).then(self.seq.cmp(&o.seq))
    }
}

pub(crate) fn search(e: &mut Engine<'_, '_>, alg: Algorithm) -> Outcome {
    let w = e.config.weight;
    let greedy = alg == Algorithm::Gbfs;
    let f_of = |g: f64, h: f64| match alg {
        Algorithm::Ucs => g,
        Algorithm::Astar => g + h,
        Algorithm::Wastar => g + w * h,
        _ => h,
    };
    let use_pref = greedy && e.config.preferred_operators && e.config.heuristic.has_preferred();
    let mut open: BinaryHeap<Reverse<Entry>> = BinaryHeap::new();
    let mut pref_open: BinaryHeap<Reverse<Entry>> = BinaryHeap::new();
    let mut seq = 0u64;
    let h0 = e.evaluate(0, false).h;
    if !h0.is_finite() {
        e.stats.dead_ends += 1;
        return Outcome::Unsolvable;
    }
    open.push(Reverse(Entry { f: f_of(0.0, h0), h: h0, seq, id: 0, g: 0.0 }));
    let mut turn = 0u64;
    loop {
        turn += 1;
        let from_pref = use_pref && turn % 2 == 0 && !pref_open.is_empty();
        let popped = if from_pref { pref_open.pop() } else { open.pop().or_else(|| pref_open.pop()) };
        let Some(Reverse(entry)) = popped else { return Outcome::Unsolvable };
        let id = entry.id;
        let node = &e.nodes[id as usize];
        if node.closed || entry.g > node.g {
            continue;
        }
        if e.is_goal(id) {
            return Outcome::Solved(id);
        }
        if let Some(k) = e.limit_hit() {
            return Outcome::Limit(k);
        }
        e.nodes[id as usize].closed = true;
        e.stats.expanded += 1;
        e.tick(id, open.len() + pref_open.len());
        let preferred: FxHashSet<u32> =
            if use_pref { e.evaluate(id, true).preferred.into_iter().collect() } else { FxHashSet::default() };
        for child in e.successors(id) {
            // (Storing a successor of a huge state takes time: a limit may pass meanwhile.)
            if let Some(k) = e.limit_hit() {
                return Outcome::Limit(k);
            }
            let is_pref =
                use_pref && e.action_of(id, child.rule, &child.images).is_some_and(|a| preferred.contains(&a));
            let (lookup, g, images, rule) = e.insert(id, child);
            let c = match lookup {
                Lookup::New(c) => c,
                Lookup::Duplicate { id: c, .. } => {
                    let old = &e.nodes[c as usize];
                    if g >= old.g || old.h.is_infinite() {
                        continue;
                    }
                    if greedy {
                        // Greedy search keeps the cheaper path but does not queue the state again.
                        if !old.closed {
                            e.relink(c, id, rule, images, g);
                        }
                        continue;
                    }
                    if old.closed {
                        e.stats.reopened += 1;
                        e.nodes[c as usize].closed = false;
                    }
                    e.relink(c, id, rule, images, g);
                    c
                }
            };
            let h = e.evaluate(c, false).h;
            if !h.is_finite() {
                e.stats.dead_ends += 1;
                continue;
            }
            seq += 1;
            let entry = Entry { f: f_of(g, h), h, seq, id: c, g };
            if is_pref {
                pref_open.push(Reverse(entry));
            }
            open.push(Reverse(entry));
        }
    }
}
