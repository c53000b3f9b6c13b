//! What a ground action does to a state (a bit set of fluents, then the value slots): when it
//! applies, what it leads to, and when the goal holds.

use super::values::Pool;
use super::GroundTask;
use crate::bits::{clear_bit, has_bit, set_bit};

impl GroundTask {
    /// Whether every fluent of `facts` holds in `state`.
    fn all_hold(state: &[u64], facts: &[u32]) -> bool {
        facts.iter().all(|&f| has_bit(state, f))
    }

    /// Whether action `a` applies in `state` as far as facts and conditions on values say:
    /// its preconditions hold, no forbidden fact set of its negative conditions holds
    /// entirely, and its conditions on values hold (whether its new values compute is
    /// [`GroundTask::computes`]).
    fn applicable(&self, state: &[u64], a: usize, pool: &Pool) -> bool {
        Self::all_hold(state, self.pre.row(a))
            && !self.forbids(state, self.nacs.row(a))
            && self
                .values
                .actions
                .get(a)
                .and_then(Option::as_ref)
                .map_or(true, |ops| self.values.hold(state, pool, &ops.conds))
    }

    /// Whether the new values of action `a` compute in `state` (a failed computation makes
    /// it not applicable).
    pub(crate) fn computes(&self, state: &[u64], a: usize, pool: &Pool) -> bool {
        self.values.actions.get(a).and_then(Option::as_ref).map_or(true, |ops| self.values.computes(state, pool, ops))
    }

    /// Whether one of these forbidden fact sets holds entirely in `state`.
    fn forbids(&self, state: &[u64], sets: &[u32]) -> bool {
        sets.iter().any(|&i| Self::all_hold(state, self.forbidden.row(i as usize)))
    }

    /// Calls `f` with each action applicable in `state` (see [`GroundTask::applicable`]):
    /// those filed under a fluent it holds, and those without fluent preconditions; with value
    /// slots, in action order (rule by rule, as a C-set's matches come).
    pub(crate) fn for_each_applicable(&self, state: &[u64], pool: &Pool, f: &mut dyn FnMut(usize) -> bool) -> bool {
        if self.values.is_empty() {
            return self.for_each_candidate(state, &mut |a| self.applicable(state, a, pool) && f(a));
        }
        let mut found = Vec::new();
        self.for_each_candidate(state, &mut |a| {
            if self.applicable(state, a, pool) {
                found.push(a as u32);
            }
            false
        });
        found.sort_unstable();
        found.into_iter().any(|a| f(a as usize))
    }

    /// Calls `f` with each action filed under a fluent `state` holds, then those without
    /// fluent preconditions, until it returns true.
    fn for_each_candidate(&self, state: &[u64], f: &mut dyn FnMut(usize) -> bool) -> bool {
        // The set bits by hand rather than by `bits::ones`: this is breadth-first search's
        // inner loop, and the iterator measured a few percent slower here.
        for (w, &word) in state[..self.values.bit_words].iter().enumerate() {
            let mut bits = word;
            while bits != 0 {
                let fluent = w * 64 + bits.trailing_zeros() as usize;
                bits &= bits - 1;
                if self.by_pivot.row(fluent).iter().any(|&a| f(a as usize)) {
                    return true;
                }
            }
        }
        self.free.iter().any(|&a| f(a as usize))
    }

    /// The successor of `state` by action `a`, written into `out`; false if one of its new
    /// values fails to compute (then `out` is garbage).
    pub(crate) fn apply(&self, state: &[u64], a: usize, out: &mut [u64], pool: &mut Pool) -> bool {
        out.copy_from_slice(state);
        if self.conditional.is_empty() {
            for &f in self.del.row(a) {
                clear_bit(out, f);
            }
            for &f in self.add.row(a) {
                set_bit(out, f);
            }
        } else {
            let (mut del, mut add) = (self.del.row(a).to_vec(), self.add.row(a).to_vec());
            self.conditional.fire(state, a, &|sets| self.forbids(state, sets), &mut del, &mut add);
            super::conditional::write(out, &del, &add);
        }
        if !self.axioms.is_empty() {
            self.axioms.close(out, &self.forbidden);
        }
        match self.values.actions.get(a).and_then(Option::as_ref) {
            Some(ops) => self.values.write(state, pool, ops, out),
            None => true,
        }
    }

    /// Whether the goal holds in `state`: some instance's fluents and conditions on values
    /// hold and none of its forbidden fact sets does.
    pub(crate) fn is_goal(&self, state: &[u64], pool: &Pool) -> bool {
        (0..self.goal_need.len()).any(|i| {
            Self::all_hold(state, self.goal_need.row(i))
                && !self.forbids(state, self.goal_forbid.row(i))
                && self.values.goal.get(i).map_or(true, |c| self.values.hold(state, pool, c))
        })
    }

    /// Whether `state` holds every fluent and condition on values of some instance of an
    /// avoided pattern.
    pub(crate) fn is_avoided(&self, state: &[u64], pool: &Pool) -> bool {
        (0..self.avoid.len()).any(|i| {
            Self::all_hold(state, self.avoid.row(i))
                && self.values.avoid.get(i).map_or(true, |c| self.values.hold(state, pool, c))
        })
    }
}
