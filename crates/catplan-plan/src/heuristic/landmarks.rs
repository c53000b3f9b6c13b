//! Landmark counting, LAMA's second estimate: the facts every plan must reach
//! ([`Relaxation::landmark_facts`]), and per state the landmarks reached on the path that led
//! to it (its parent's, and those it holds). The estimate counts the landmarks not reached
//! yet, and the goal's landmarks reached but no longer holding (they are needed again). Plans
//! move items out of the way and back, so a landmark that stops holding (the robot held the
//! vase) still counts as reached: counting only what holds now would punish progress.
//!
//! With orderings (LAMA's search), a landmark `f` ordered before a landmark `g` (`f` holds
//! before every action that adds `g`: a necessary ordering, which is greedy-necessary too)
//! is needed again while `g` is not reached and `f` does not hold, as LAMA counts.

use super::relaxed::{FactCols, Relaxation, UNKNOWN_FACT};
use crate::bits::{has_bit, ones, set_bit};

/// The landmarks of a problem, numbered, with what the count needs of them.
#[derive(Clone, Debug)]
pub(crate) struct Landmarks {
    /// Per relaxed fact: its landmark number, or `u32::MAX`.
    number: Vec<u32>,
    n: usize,
    /// The landmarks the goal itself needs (required again where they stop holding).
    goal: Box<[u64]>,
    /// Per landmark: the landmarks ordered before it (empty without orderings).
    before: Vec<Box<[u32]>>,
    /// Per landmark: what it counts, if not one (plus-one costs).
    weight: Option<Vec<f64>>,
}

/// Landmarks reached, one bit each.
pub(crate) type Reached = Box<[u64]>;

impl Landmarks {
    /// The landmarks of the relaxation, if it has any, with their orderings if `ordered`.
    pub(crate) fn new(relax: &Relaxation, ordered: bool) -> Option<Landmarks> {
        let facts = relax.landmark_facts();
        if facts.is_empty() {
            return None;
        }
        let mut number = vec![u32::MAX; relax.size().0 + 1];
        for (i, &f) in facts.iter().enumerate() {
            number[f as usize] = i as u32;
        }
        let n = facts.len();
        let goal = vec![0u64; n.div_ceil(64)].into_boxed_slice();
        let mut landmarks = Landmarks { number, n, goal, before: vec![Box::new([]); n], weight: None };
        let goal: Vec<u32> = relax.goal_facts().into_iter().filter_map(|f| landmarks.index(f)).collect();
        goal.into_iter().for_each(|i| set_bit(&mut landmarks.goal, i));
        if ordered {
            landmarks.before = landmarks.orderings(relax);
        }
        Some(landmarks)
    }

    /// Counts each landmark as its cheapest achiever's given cost plus one where the rules'
    /// costs differ (LAMA's plus-one costs), instead of one.
    pub(crate) fn use_plus_one_costs(&mut self, relax: &Relaxation) {
        if !relax.has_varied_costs() {
            return;
        }
        let mut weight = vec![f64::INFINITY; self.n];
        for a in 0..relax.rule_actions() {
            for i in relax.adds(a).iter().filter_map(|&f| self.index(f)) {
                weight[i as usize] = weight[i as usize].min(relax.given_cost(a) + 1.0);
            }
        }
        // (A landmark that holds at the start may have no achiever: it counts one.)
        weight.iter_mut().filter(|w| w.is_infinite()).for_each(|w| *w = 1.0);
        self.weight = Some(weight);
    }

    /// Per landmark not holding at the start: the landmarks every action adding it needs
    /// (necessary orderings: they hold just before it is first reached).
    fn orderings(&self, relax: &Relaxation) -> Vec<Box<[u32]>> {
        let start = self.holding(&relax.init_facts());
        let mut common: Vec<Option<Vec<u32>>> = vec![None; self.n];
        for a in 0..relax.rule_actions() {
            for g in relax.adds(a).iter().filter_map(|&f| self.index(f)) {
                if has_bit(&start, g) {
                    continue;
                }
                let needs = relax.needs(a).iter().filter_map(|&f| self.index(f)).filter(|&f| f != g);
                common[g as usize] = Some(match common[g as usize].take() {
                    None => needs.collect(),
                    Some(c) => {
                        let here: Vec<u32> = needs.collect();
                        c.into_iter().filter(|f| here.contains(f)).collect()
                    }
                });
            }
        }
        common.into_iter().map(|c| c.unwrap_or_default().into_boxed_slice()).collect()
    }

    /// The landmark number of a relaxed fact, if it is a landmark.
    fn index(&self, f: u32) -> Option<u32> {
        self.number.get(f as usize).copied().filter(|&i| i != u32::MAX)
    }

    /// The number of landmarks.
    pub(crate) fn len(&self) -> usize {
        self.n
    }

    /// The landmarks a state holds.
    fn holding(&self, facts: &FactCols) -> Reached {
        let mut now = vec![0u64; self.n.div_ceil(64)].into_boxed_slice();
        for col in facts {
            col.iter()
                .filter(|&&f| f != UNKNOWN_FACT)
                .filter_map(|&f| self.index(f))
                .for_each(|i| set_bit(&mut now, i));
        }
        now
    }

    /// The landmarks reached at a state (its parent's reached ones, `None` at the start, and
    /// those it holds) and the estimate there.
    pub(crate) fn evaluate(&self, parent: Option<&[u64]>, facts: &FactCols) -> (Reached, f64) {
        let now = self.holding(facts);
        let mut reached = now.clone();
        if let Some(p) = parent {
            reached.iter_mut().zip(p).for_each(|(r, &q)| *r |= q);
        }
        let wanted = self.wanted(&reached);
        // The landmarks counted: those not reached, and those needed again.
        let mut counted: Vec<u64> =
            reached.iter().zip(&now).zip(wanted.iter()).map(|((&r, &h), &w)| !r | (r & w & !h)).collect();
        if let (Some(last), rest @ 1..) = (counted.last_mut(), self.n % 64) {
            *last &= (1u64 << rest) - 1;
        }
        let h = match &self.weight {
            None => counted.iter().map(|w| f64::from(w.count_ones())).sum(),
            Some(weight) => ones(&counted).map(|i| weight[i]).sum(),
        };
        (reached, h)
    }

    /// The landmarks needed where they do not hold: the goal's, and those ordered before a
    /// landmark not reached yet.
    fn wanted(&self, reached: &[u64]) -> Reached {
        let mut wanted = self.goal.clone();
        for g in (0..self.n as u32).filter(|&g| !has_bit(reached, g)) {
            self.before[g as usize].iter().for_each(|&f| set_bit(&mut wanted, f));
        }
        wanted
    }

    /// Whether a relaxed action adds a landmark not reached yet (LAMA's preferred operators of
    /// the landmark count).
    pub(crate) fn reaches_new(&self, relax: &Relaxation, action: u32, reached: &[u64]) -> bool {
        relax.adds(action as usize).iter().any(|&f| self.index(f).is_some_and(|i| !has_bit(reached, i)))
    }
}
