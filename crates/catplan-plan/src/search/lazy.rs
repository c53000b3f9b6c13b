//! Lazy greedy best-first search (deferred evaluation): the successors of a state are queued
//! as (state, rule, match) with the state's estimate and are rewritten and evaluated only when
//! taken from the queue. Preferred operators go into a second queue taken in turn with the
//! first. The goal is tested when a successor is taken and stored.

use super::{Engine, Outcome};
use crate::store::{Lookup, StateId};
use catplan_core::Part;
use rustc_hash::FxHashSet;
use std::cmp::{Ordering, Reverse};
use std::collections::BinaryHeap;

/// A queued successor.
struct Op {
    parent: StateId,
    rule: usize,
    images: Box<[Part]>,
    done: bool,
}

#[derive(Clone, Copy, Debug)]
struct Entry {
    h: f64,
    seq: u64,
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
        self.h.total_cmp(&o.h).then(self.seq.cmp(&o.seq))
    }
}

pub(crate) fn search(e: &mut Engine<'_, '_>) -> Outcome {
    let use_pref = e.config.preferred_operators && e.config.heuristic.has_preferred();
    if e.is_goal(0) {
        return Outcome::Solved(0);
    }
    let mut ops: Vec<Op> = Vec::new();
    let mut open: BinaryHeap<Reverse<Entry>> = BinaryHeap::new();
    let mut pref_open: BinaryHeap<Reverse<Entry>> = BinaryHeap::new();
    if !expand(e, 0, use_pref, &mut ops, &mut open, &mut pref_open) {
        return Outcome::Unsolvable;
    }
    let mut turn = 0u64;
    loop {
        turn += 1;
        let from_pref = use_pref && turn % 2 == 0 && !pref_open.is_empty();
        let popped = if from_pref { pref_open.pop() } else { open.pop().or_else(|| pref_open.pop()) };
        let Some(Reverse(entry)) = popped else { return Outcome::Unsolvable };
        let op = &mut ops[entry.seq as usize];
        if op.done {
            continue;
        }
        op.done = true;
        let (parent, rule, images) = (op.parent, op.rule, std::mem::take(&mut op.images));
        if let Some(k) = e.limit_hit() {
            return Outcome::Limit(k);
        }
        let child = e.apply(parent, rule, images);
        let (lookup, ..) = e.insert(parent, child);
        let Lookup::New(c) = lookup else { continue };
        if e.is_goal(c) {
            return Outcome::Solved(c);
        }
        expand(e, c, use_pref, &mut ops, &mut open, &mut pref_open);
    }
}

/// Evaluates a state and queues its successors; `false` if it is a dead end.
fn expand(
    e: &mut Engine<'_, '_>,
    id: StateId,
    use_pref: bool,
    ops: &mut Vec<Op>,
    open: &mut BinaryHeap<Reverse<Entry>>,
    pref_open: &mut BinaryHeap<Reverse<Entry>>,
) -> bool {
    let ev = e.evaluate(id, use_pref);
    if !ev.h.is_finite() {
        e.stats.dead_ends += 1;
        return false;
    }
    e.nodes[id as usize].closed = true;
    e.stats.expanded += 1;
    e.tick(id, open.len() + pref_open.len());
    let preferred: FxHashSet<u32> = ev.preferred.into_iter().collect();
    for (rule, images) in e.matches(id) {
        let is_pref = use_pref && e.action_of(id, rule, &images).is_some_and(|a| preferred.contains(&a));
        let seq = ops.len() as u64;
        ops.push(Op { parent: id, rule, images, done: false });
        let entry = Entry { h: ev.h, seq };
        if is_pref {
            pref_open.push(Reverse(entry));
        }
        open.push(Reverse(entry));
    }
    true
}
