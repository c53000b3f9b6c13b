//! Derived facts in the ground form: each derivation's matches in the universe are ground
//! axioms (the fluents they need, the fact sets their negative conditions forbid, the fluent
//! they derive), and after every action the derived fluents are cleared and derived again,
//! stratum by stratum to the least fixpoint, as Fast Downward evaluates axioms.

use crate::bits::{clear_bit, has_bit, set_bit};
use crate::rows::Rows;

/// The ground axioms of a task.
#[derive(Debug, Default)]
pub(crate) struct Axioms {
    /// Per axiom: the fluents it needs.
    pub(crate) pre: Rows,
    /// Per axiom: its forbidden fact sets (rows of the task's `forbidden`).
    pub(crate) nacs: Rows,
    /// Per axiom: the fluent it derives.
    pub(crate) head: Vec<u32>,
    /// The axioms of each stratum, lowest first.
    pub(crate) strata: Vec<Vec<u32>>,
    /// Every derived fluent.
    pub(crate) derived: Vec<u32>,
}

impl Axioms {
    /// Whether the task derives nothing.
    pub(crate) fn is_empty(&self) -> bool {
        self.derived.is_empty()
    }

    /// Replaces the derived fluents of `state` by the least fixpoint of the axioms on the
    /// others (`forbidden` the task's forbidden fact sets).
    pub(crate) fn close(&self, state: &mut [u64], forbidden: &Rows) {
        for &f in &self.derived {
            clear_bit(state, f);
        }
        for stratum in &self.strata {
            loop {
                let mut changed = false;
                for &a in stratum {
                    let a = a as usize;
                    if !has_bit(state, self.head[a]) && self.fires(state, a, forbidden) {
                        set_bit(state, self.head[a]);
                        changed = true;
                    }
                }
                if !changed {
                    break;
                }
            }
        }
    }

    /// Whether axiom `a`'s fluents hold in `state` and none of its forbidden sets does.
    fn fires(&self, state: &[u64], a: usize, forbidden: &Rows) -> bool {
        let holds = |facts: &[u32]| facts.iter().all(|&f| has_bit(state, f));
        holds(self.pre.row(a)) && !self.nacs.row(a).iter().any(|&i| holds(forbidden.row(i as usize)))
    }
}
