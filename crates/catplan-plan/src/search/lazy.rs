//! Lazy greedy best-first search (deferred evaluation): the successors of a state are queued
//! as (state, rule, match) with the state's estimate and are rewritten and evaluated only when
//! taken from the queue. The goal is tested when a successor is taken and stored.
//!
//! Queues are taken in turn, as in Fast Downward's lazy search: per estimate one of all
//! successors and one of the preferred ones (successors the estimates' relaxed plans start
//! with). Each time a state beats an estimate's best value so far the preferred queues are
//! boosted: taken the next [`BOOST`] times. With
//! [`SearchConfig::alternate`](super::SearchConfig::alternate) a relaxed heuristic whose
//! relaxation keeps negative conditions gives two estimates: the relaxed plan without them,
//! and the sum of that and the relaxed plan with them. A search that runs long adds LAMA's
//! landmark count to the first estimate and prefers successors that reach a new landmark
//! ([`SearchConfig::landmarks_after`](super::SearchConfig::landmarks_after)).
//!
//! LAMA's search ([`Algorithm::Lama`]) counts the landmarks from the start, with their
//! orderings, as an estimate of its own: its queue and its preferred queue take turns with the
//! relaxed plan's. As in Fast Downward's lama-first (`landmark_sum(..., pref=false)`), the
//! preferred successors there are the relaxed plan's alone: also preferring successors that
//! reach a new landmark lost woodworking p01 and p11 of the IPC sample (solved without).
//!
//! With a weight `w` (the anytime search's iterations, as LAMA's lazy weighted A*) a
//! successor is queued at `g + w·h`, `g` its path's cost and `h` its parent's estimates; the
//! landmark count is an estimate of its own whenever there are landmarks; paths that cost the
//! engine's bound or more are not followed, and a state reached again more cheaply is
//! expanded again, so a search that runs out of queued successors proves that no plan cheaper
//! than the bound exists.
//!
//! Where the start state has [`DIRECTED_FROM`] matches or more (no ground form), an expanded
//! state queues only its preferred successors, found from the relaxed plan's actions
//! ([`super::directed`]), and one entry for all its successors at its estimate, which
//! enumerates and queues them when taken: complete as before, without enumerating a million
//! moves per state the preferred queue leads past.

use super::directed::DIRECTED_FROM;
use super::{free_later, Algorithm, Engine, Outcome};
use crate::store::{Lookup, StateId};
use catplan_core::Part;
use rustc_hash::{FxHashMap, FxHashSet};
use std::cmp::{Ordering, Reverse};
use std::collections::BinaryHeap;

/// How many turns the preferred queues get after progress (Fast Downward's default boost).
const BOOST: i64 = 1000;

/// The rule of an [`Op`] that stands for all the successors of its parent.
const ALL: usize = usize::MAX;

/// A queued successor (or, with rule [`ALL`], all the successors of `parent`).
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

/// The queues: per estimate `i`, all successors at `2i` and the preferred ones at `2i + 1`.
/// The non-empty queue with the lowest priority is taken next, and a take raises its
/// priority by one.
struct Queues {
    heaps: Vec<BinaryHeap<Reverse<Entry>>>,
    priority: Vec<i64>,
    /// Per estimate, the best value seen.
    best: Vec<f64>,
    use_pref: bool,
}

impl Queues {
    fn new(estimates: usize, use_pref: bool) -> Queues {
        let n = 2 * estimates;
        Queues {
            heaps: (0..n).map(|_| BinaryHeap::new()).collect(),
            priority: vec![0; n],
            best: vec![f64::INFINITY; estimates],
            use_pref,
        }
    }

    fn pop(&mut self) -> Option<Entry> {
        let k = (0..self.heaps.len()).filter(|&k| !self.heaps[k].is_empty()).min_by_key(|&k| (self.priority[k], k))?;
        self.priority[k] += 1;
        self.heaps[k].pop().map(|Reverse(e)| e)
    }

    /// Queues a successor with each estimate's value.
    fn push(&mut self, hs: &[f64], seq: u64, preferred: bool) {
        for (i, &h) in hs.iter().enumerate() {
            self.heaps[2 * i].push(Reverse(Entry { h, seq }));
            if preferred {
                self.heaps[2 * i + 1].push(Reverse(Entry { h, seq }));
            }
        }
    }

    /// Records a state's estimates, boosting the preferred queues on progress.
    fn progress(&mut self, hs: &[f64]) {
        let mut better = false;
        for (b, &h) in self.best.iter_mut().zip(hs) {
            if h < *b {
                *b = h;
                better = true;
            }
        }
        if better && self.use_pref {
            self.priority.iter_mut().skip(1).step_by(2).for_each(|p| *p -= BOOST);
        }
    }

    fn len(&self) -> usize {
        self.heaps.iter().map(BinaryHeap::len).sum()
    }
}

/// Lazy greedy best-first search, or (with `weight`) lazy weighted A* bounded by the engine's
/// bound.
pub(crate) fn search(e: &mut Engine<'_, '_>, weight: Option<f64>) -> Outcome {
    let use_pref = e.config.preferred_operators && e.config.heuristic.has_preferred();
    let plain = e.config.alternate && e.heuristic.has_plain();
    if e.is_goal(0) {
        return Outcome::Solved(0);
    }
    let lm_queue = (e.config.algorithm == Algorithm::Lama || weight.is_some()) && e.start_landmarks();
    let mut ops: Vec<Op> = Vec::new();
    let mut q = Queues::new(1 + plain as usize + lm_queue as usize, use_pref);
    let directed = use_pref && e.has_matches(0, DIRECTED_FROM);
    // The estimates of the states whose successors an `ALL` entry stands for.
    let mut all_h: FxHashMap<StateId, Vec<f64>> = FxHashMap::default();
    let mut x = Expansion { plain, lm_queue, weight, directed, ops: &mut ops, q: &mut q, all_h: &mut all_h };
    let outcome = if x.expand(e, 0) { x.run(e) } else { Outcome::Unsolvable };
    // (Millions of queued successors: freeing them would hold up the answer.)
    free_later((ops, q, all_h));
    outcome
}

/// What an expansion queues into.
struct Expansion<'a> {
    plain: bool,
    /// Whether the landmark count is an estimate of its own (LAMA's search).
    lm_queue: bool,
    /// The weight of weighted A*; `None`: greedy.
    weight: Option<f64>,
    directed: bool,
    ops: &'a mut Vec<Op>,
    q: &'a mut Queues,
    all_h: &'a mut FxHashMap<StateId, Vec<f64>>,
}

impl Expansion<'_> {
    /// Takes queued successors until a goal, an empty queue or a limit.
    fn run(&mut self, e: &mut Engine<'_, '_>) -> Outcome {
        loop {
            let Some(entry) = self.q.pop() else { return Outcome::Unsolvable };
            let op = &mut self.ops[entry.seq as usize];
            if op.done {
                continue;
            }
            op.done = true;
            let (parent, rule, images) = (op.parent, op.rule, std::mem::take(&mut op.images));
            if let Some(k) = e.limit_hit() {
                return Outcome::Limit(k);
            }
            if rule == ALL {
                self.queue_all(e, parent);
                continue;
            }
            let Some(child) = e.apply(parent, rule, images) else { continue };
            let Some(c) = self.store(e, parent, child) else { continue };
            if e.is_goal(c) {
                return Outcome::Solved(c);
            }
            self.expand(e, c);
        }
    }

    /// Stores a successor taken from the queue; the state to expand: a new one (greedy), or
    /// with a weight one reached more cheaply than before, on a path cheaper than the bound.
    fn store(&mut self, e: &mut Engine<'_, '_>, parent: StateId, child: super::Child) -> Option<StateId> {
        let (lookup, g, images, rule) = e.insert(parent, child);
        let c = match lookup {
            Lookup::New(c) => c,
            Lookup::Duplicate { id, .. } if self.weight.is_some() => {
                let old = &e.nodes[id as usize];
                if g >= old.g || old.h.is_infinite() {
                    return None;
                }
                e.stats.reopened += u64::from(old.closed);
                e.relink(id, parent, rule, images, g);
                id
            }
            Lookup::Duplicate { .. } => return None,
        };
        (g < e.bound).then_some(c)
    }

    /// Evaluates a state and queues its successors (directed: its preferred ones and an
    /// [`ALL`] entry); `false` if it is a dead end.
    fn expand(&mut self, e: &mut Engine<'_, '_>, id: StateId) -> bool {
        let ev = e.evaluate(id, self.q.use_pref);
        if !ev.h.is_finite() {
            e.stats.dead_ends += 1;
            return false;
        }
        let mut preferred: FxHashSet<u32> = ev.preferred.into_iter().collect();
        let mut hs = if self.plain {
            let without = e.evaluate_plain(id, self.q.use_pref);
            preferred.extend(without.preferred);
            vec![without.h, without.h + ev.h]
        } else {
            vec![ev.h]
        };
        let landmarks =
            self.lm_queue || e.config.landmarks_after.is_some_and(|n| e.stats.expanded >= n) && e.start_landmarks();
        if self.lm_queue {
            hs.push(e.evaluate_landmarks(id));
        } else if landmarks {
            hs[0] += e.evaluate_landmarks(id);
        }
        e.nodes[id as usize].closed = true;
        e.stats.expanded += 1;
        e.tick(id, self.q.len());
        self.q.progress(&hs);
        if self.directed {
            for (rule, images) in e.directed_matches(id, &preferred) {
                self.queue(e, id, rule, images, &hs, true);
            }
            self.queue(e, id, ALL, Box::new([]), &hs, false);
            self.all_h.insert(id, hs);
            return true;
        }
        for (rule, images) in e.matches(id) {
            let is_pref = self.q.use_pref
                && (e.action_of(id, rule, &images).is_some_and(|a| preferred.contains(&a))
                    || landmarks && !self.lm_queue && e.reaches_new_landmark(id, rule, &images));
            self.queue(e, id, rule, images, &hs, is_pref);
        }
        true
    }

    /// Queues every successor of `parent` (its [`ALL`] entry was taken), at its estimates.
    fn queue_all(&mut self, e: &mut Engine<'_, '_>, parent: StateId) {
        let hs = self.all_h.remove(&parent).unwrap_or_default();
        for (rule, images) in e.matches_until_limit(parent) {
            self.queue(e, parent, rule, images, &hs, false);
        }
    }

    /// Queues one successor at its parent's estimates `hs` (with a weight, at `g + w·h`).
    fn queue(
        &mut self,
        e: &Engine<'_, '_>,
        parent: StateId,
        rule: usize,
        images: Box<[Part]>,
        hs: &[f64],
        preferred: bool,
    ) {
        let seq = self.ops.len() as u64;
        let g = match self.weight {
            Some(_) if rule != ALL => e.nodes[parent as usize].g + e.step_cost(rule, &images),
            _ => e.nodes[parent as usize].g,
        };
        self.ops.push(Op { parent, rule, images, done: false });
        match self.weight {
            None => self.q.push(hs, seq, preferred),
            Some(w) => self.q.push(&hs.iter().map(|h| g + w * h).collect::<Vec<f64>>(), seq, preferred),
        }
    }
}
