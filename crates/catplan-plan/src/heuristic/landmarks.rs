//! Landmark counting, LAMA's second estimate: the facts every plan must reach
//! ([`Relaxation::landmark_facts`]), and per state the landmarks reached on the path that led
//! to it (its parent's, and those it holds). The estimate counts the landmarks not reached
//! yet, and the goal's landmarks reached but no longer holding (they are needed again). Plans
//! move items out of the way and back, so a landmark that stops holding (the robot held the
//! vase) still counts as reached: counting only what holds now would punish progress.

use super::relaxed::{FactCols, Relaxation, UNKNOWN_FACT};

/// The landmarks of a problem, numbered, with what the count needs of them.
#[derive(Clone, Debug)]
pub(crate) struct Landmarks {
    /// Per relaxed fact: its landmark number, or `u32::MAX`.
    number: Vec<u32>,
    n: usize,
    /// The landmarks the goal itself needs (required again where they stop holding).
    goal: Box<[u64]>,
}

/// Landmarks reached, one bit each.
pub(crate) type Reached = Box<[u64]>;

impl Landmarks {
    /// The landmarks of the relaxation, if it has any.
    pub(crate) fn new(relax: &Relaxation) -> Option<Landmarks> {
        let facts = relax.landmark_facts();
        if facts.is_empty() {
            return None;
        }
        let mut number = vec![u32::MAX; relax.size().0 + 1];
        for (i, &f) in facts.iter().enumerate() {
            number[f as usize] = i as u32;
        }
        let n = facts.len();
        let mut goal = vec![0u64; n.div_ceil(64)].into_boxed_slice();
        for f in relax.goal_facts() {
            if let Some(&i) = number.get(f as usize).filter(|&&i| i != u32::MAX) {
                goal[i as usize / 64] |= 1 << (i % 64);
            }
        }
        Some(Landmarks { number, n, goal })
    }

    /// The number of landmarks.
    pub(crate) fn len(&self) -> usize {
        self.n
    }

    /// The landmarks a state holds.
    fn holding(&self, facts: &FactCols) -> Reached {
        let mut now = vec![0u64; self.n.div_ceil(64)].into_boxed_slice();
        for col in facts {
            for &f in col.iter().filter(|&&f| f != UNKNOWN_FACT) {
                if let Some(&i) = self.number.get(f as usize).filter(|&&i| i != u32::MAX) {
                    now[i as usize / 64] |= 1 << (i % 64);
                }
            }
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
        let unreached = self.n - reached.iter().map(|w| w.count_ones() as usize).sum::<usize>();
        let again: usize = reached
            .iter()
            .zip(&now)
            .zip(self.goal.iter())
            .map(|((&r, &h), &g)| (r & g & !h).count_ones() as usize)
            .sum();
        (reached, (unreached + again) as f64)
    }

    /// Whether a relaxed action adds a landmark not reached yet (LAMA's preferred operators of
    /// the landmark count).
    pub(crate) fn reaches_new(&self, relax: &Relaxation, action: u32, reached: &[u64]) -> bool {
        relax.adds(action as usize).iter().any(|&f| match self.number.get(f as usize) {
            Some(&i) if i != u32::MAX => reached[i as usize / 64] >> (i % 64) & 1 == 0,
            _ => false,
        })
    }
}
