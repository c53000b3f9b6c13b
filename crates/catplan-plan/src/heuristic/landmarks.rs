//! Landmark counting, LAMA's second estimate: the landmarks every plan must reach, and per
//! state the landmarks reached (accepted) on the path that led to it. The estimate counts
//! the landmarks not reached yet, and those reached but needed again where they no longer
//! hold: the goal's, and those ordered greedy-necessarily before a landmark not reached yet.
//! Plans move items out of the way and back, so a landmark that stops holding (the robot held
//! the vase) still counts as reached: counting only what holds now would punish progress.
//!
//! Without orderings the landmarks are the facts of Zhu and Givan's label propagation
//! (`Relaxation::landmark_facts`). LAMA's search counts Richter, Helmert and Westphal's
//! landmarks (`rhw`), disjunctive ones included (reached where any of their facts holds),
//! with their greedy-necessary and reasonable orderings (`orders`), counted as Fast
//! Downward's `landmark_sum` does: a landmark is needed while it is not reached, where it does
//! not hold and the goal needs it or it is greedy-necessarily before one not reached, and
//! while a landmark reasonably ordered before it is not reached; once needed it stays so until
//! it holds (Fast Downward asks that it be newly reached: a landmark that holds throughout
//! counts as reached here).

mod graph;
mod orders;
mod reach;
mod report;
mod rhw;

use super::relaxed::{FactCols, Relaxation, UNKNOWN_FACT};
use crate::bits::{has_bit, ones, set_bit};
pub(crate) use graph::Graph;
pub use graph::Order;
pub(crate) use reach::Reach;
pub use report::{landmark_report, LandmarkReport};
use rhw::rhw_landmarks;
use std::time::Instant;

/// The landmarks of a problem, numbered, with what the count needs of them.
#[derive(Clone, Debug)]
pub(crate) struct Landmarks {
    /// Per relaxed fact: its landmark number, or `u32::MAX`.
    number: Vec<u32>,
    n: usize,
    /// The landmarks the goal itself needs (required again where they stop holding).
    goal: Box<[u64]>,
    /// Per landmark: the landmarks reasonably ordered after it (needed while it is not reached).
    reasonable_children: Vec<Box<[u32]>>,
    /// The landmarks reasonably ordered after another.
    after_reasonable: Box<[u64]>,
    /// Per landmark: the landmarks it is ordered greedy-necessarily before.
    gn_children: Vec<Box<[u32]>>,
    /// Per landmark: what it counts, if not one (plus-one costs).
    weight: Option<Vec<f64>>,
}

/// Landmarks reached, one bit each.
pub(crate) type Reached = Box<[u64]>;

/// The landmark graph of a relaxation: RHW's with reasonable orderings if `ordered` (and the
/// relaxation reads no numbers), else the label-propagation facts without orderings.
pub(crate) fn landmark_graph(relax: &Relaxation, ordered: bool, deadline: Option<Instant>) -> Graph {
    if ordered && !relax.is_numeric() {
        let mut reach = Reach::new(relax);
        let mut graph = rhw_landmarks(relax, &mut reach, deadline);
        orders::add_reasonable_orders(&mut graph, relax, &reach, deadline);
        return graph;
    }
    let mut graph = Graph::default();
    let goal = relax.goal_facts();
    for f in relax.landmark_facts() {
        let i = graph.add(Box::new([f]));
        if goal.contains(&f) {
            graph.set_goal(i);
        }
    }
    graph
}

impl Landmarks {
    /// The landmarks of the relaxation, if it has any, with their orderings if `ordered`
    /// (found by `deadline`).
    pub(crate) fn new(relax: &Relaxation, ordered: bool, deadline: Option<Instant>) -> Option<Landmarks> {
        Landmarks::of_graph(relax, &landmark_graph(relax, ordered, deadline))
    }

    /// The count of a landmark graph's landmarks; `None` if it has none.
    pub(crate) fn of_graph(relax: &Relaxation, graph: &Graph) -> Option<Landmarks> {
        let n = graph.slots();
        if n == 0 {
            return None;
        }
        let mut number = vec![u32::MAX; relax.size().0 + 1];
        let mut goal = vec![0u64; n.div_ceil(64)].into_boxed_slice();
        let (mut reasonable_children, mut gn_children) = (Vec::with_capacity(n), Vec::with_capacity(n));
        let mut after_reasonable = vec![0u64; n.div_ceil(64)].into_boxed_slice();
        for i in 0..n as u32 {
            graph.facts(i).iter().for_each(|&f| number[f as usize] = i);
            if graph.is_goal(i) {
                set_bit(&mut goal, i);
            }
            let children = |kind| graph.children(i).iter().filter(move |(_, &k)| k == kind).map(|(&c, _)| c);
            gn_children.push(children(Order::GreedyNecessary).collect());
            reasonable_children.push(children(Order::Reasonable).collect());
            if graph.parents(i).values().any(|&k| k == Order::Reasonable) {
                set_bit(&mut after_reasonable, i);
            }
        }
        Some(Landmarks { number, n, goal, reasonable_children, after_reasonable, gn_children, weight: None })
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

    /// The landmarks reached and those still needed at a state (`parent`: its parent's, `None`
    /// at the start; both sets, one after the other), and the estimate there: the number of
    /// landmarks still needed (or their weights).
    pub(crate) fn evaluate(&self, parent: Option<&[u64]>, facts: &FactCols) -> (Reached, f64) {
        let w = self.n.div_ceil(64);
        let now = self.holding(facts);
        let mut past = now.to_vec();
        let mut future = vec![0u64; w];
        match parent {
            Some(p) => {
                let (p_past, p_future) = p.split_at(w);
                past.iter_mut().zip(p_past).for_each(|(a, &b)| *a |= b);
                // Needed at the parent and not holding: still needed.
                future.iter_mut().zip(p_future).zip(now.iter()).for_each(|((f, &q), &h)| *f = q & !h);
            }
            // A landmark holding at the start that is reasonably ordered after another must be
            // reached again after it.
            None => {
                let first = self.after_reasonable.iter().zip(now.iter());
                future.iter_mut().zip(first).for_each(|(f, (&r, &h))| *f = r & h);
            }
        }
        for (i, f) in future.iter_mut().enumerate() {
            *f |= !past[i] | (self.goal[i] & !now[i]);
        }
        for l in 0..self.n as u32 {
            let gn_open = || self.gn_children[l as usize].iter().any(|&g| !has_bit(&past, g));
            if !has_bit(&now, l) && gn_open() {
                set_bit(&mut future, l);
            }
            if !has_bit(&past, l) {
                self.reasonable_children[l as usize].iter().for_each(|&c| set_bit(&mut future, c));
            }
        }
        if let (Some(last), rest @ 1..) = (future.last_mut(), self.n % 64) {
            *last &= (1u64 << rest) - 1;
        }
        let h = match &self.weight {
            None => future.iter().map(|w| f64::from(w.count_ones())).sum(),
            Some(weight) => ones(&future).map(|i| weight[i]).sum(),
        };
        past.extend_from_slice(&future);
        (past.into_boxed_slice(), h)
    }

    /// Whether a relaxed action adds a landmark not reached yet (LAMA's preferred operators of
    /// the landmark count).
    pub(crate) fn reaches_new(&self, relax: &Relaxation, action: u32, reached: &[u64]) -> bool {
        relax.adds(action as usize).iter().any(|&f| self.index(f).is_some_and(|i| !has_bit(reached, i)))
    }
}
