//! Lazy greedy best-first search (deferred evaluation): the successors of a state are queued
//! as (state, rule, match) with the state's estimate and are rewritten and evaluated only when
//! taken from the queue. Preferred operators go into a second queue taken in turn with the
//! first; each time a state beats the best estimate so far the preferred queue is boosted
//! (taken the next [`BOOST`] times), as Fast Downward's lazy search does. The goal is tested
//! when a successor is taken and stored.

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

/// How many turns the preferred queue gets after progress (Fast Downward's default boost).
const BOOST: i64 = 1000;

/// The plain and preferred queues and the turns between them: the queue with the lower
/// priority is taken next, and each take raises its priority by one.
struct Queues {
    open: BinaryHeap<Reverse<Entry>>,
    pref: BinaryHeap<Reverse<Entry>>,
    priority: [i64; 2],
    best_h: f64,
}

impl Queues {
    fn pop(&mut self) -> Option<Entry> {
        let take_pref = !self.pref.is_empty() && (self.open.is_empty() || self.priority[1] < self.priority[0]);
        let (queue, k) = if take_pref { (&mut self.pref, 1) } else { (&mut self.open, 0) };
        self.priority[k] += 1;
        queue.pop().map(|Reverse(e)| e)
    }
    /// Records a state's estimate, boosting the preferred queue on progress.
    fn progress(&mut self, h: f64, use_pref: bool) {
        if h < self.best_h {
            self.best_h = h;
            if use_pref {
                self.priority[1] -= BOOST;
            }
        }
    }
    fn len(&self) -> usize {
        self.open.len() + self.pref.len()
    }
}

pub(crate) fn search(e: &mut Engine<'_, '_>) -> Outcome {
    let use_pref = e.config.preferred_operators && e.config.heuristic.has_preferred();
    if e.is_goal(0) {
        return Outcome::Solved(0);
    }
    let mut ops: Vec<Op> = Vec::new();
    let mut q = Queues { open: BinaryHeap::new(), pref: BinaryHeap::new(), priority: [0, 0], best_h: f64::INFINITY };
    if !expand(e, 0, use_pref, &mut ops, &mut q) {
        return Outcome::Unsolvable;
    }
    loop {
        let Some(entry) = q.pop() else { return Outcome::Unsolvable };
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
        expand(e, c, use_pref, &mut ops, &mut q);
    }
}

/// Evaluates a state and queues its successors; `false` if it is a dead end.
fn expand(e: &mut Engine<'_, '_>, id: StateId, use_pref: bool, ops: &mut Vec<Op>, q: &mut Queues) -> bool {
    let ev = e.evaluate(id, use_pref);
    if !ev.h.is_finite() {
        e.stats.dead_ends += 1;
        return false;
    }
    e.nodes[id as usize].closed = true;
    e.stats.expanded += 1;
    e.tick(id, q.len());
    q.progress(ev.h, use_pref);
    let preferred: FxHashSet<u32> = ev.preferred.into_iter().collect();
    for (rule, images) in e.matches(id) {
        let is_pref = use_pref && e.action_of(id, rule, &images).is_some_and(|a| preferred.contains(&a));
        let seq = ops.len() as u64;
        ops.push(Op { parent: id, rule, images, done: false });
        let entry = Entry { h: ev.h, seq };
        if is_pref {
            q.pref.push(Reverse(entry));
        }
        q.open.push(Reverse(entry));
    }
    true
}
