//! Landmark counting, LAMA's second estimate: the landmarks every plan must reach, and per
//! state the landmarks reached (accepted) on the path that led to it. The estimate counts
//! the landmarks not reached yet, and those reached but needed again where they no longer
//! hold: the goal's, and those ordered greedy-necessarily before a landmark not reached yet.
//! Plans move items out of the way and back, so a landmark that stops holding (the robot held
//! the vase) still counts as reached: counting only what holds now would punish progress.
//!
//! Without orderings the landmarks are the facts of Zhu and Givan's label propagation
//! ([`Relaxation::landmark_facts`]). LAMA's search counts Richter, Helmert and Westphal's
//! landmarks ([`rhw`]), disjunctive ones included (reached where any of their facts holds),
//! with their greedy-necessary and reasonable orderings ([`orders`]): as in LAMA, a landmark
//! is accepted where it holds and every landmark ordered before it was accepted at the parent,
//! so one reached too early (before a landmark reasonably ordered before it) is counted again.

mod graph;
mod orders;
mod reach;
mod report;
mod rhw;

use super::relaxed::{FactCols, Relaxation, UNKNOWN_FACT};
use crate::bits::{clear_bit, has_bit, ones, set_bit};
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
    /// Per landmark: the landmarks ordered before it (empty without orderings).
    parents: Vec<Box<[u32]>>,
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
        let (mut parents, mut gn_children) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for i in 0..n as u32 {
            graph.facts(i).iter().for_each(|&f| number[f as usize] = i);
            if graph.is_goal(i) {
                set_bit(&mut goal, i);
            }
            parents.push(graph.parents(i).keys().copied().collect());
            let gn = graph.children(i).iter().filter(|(_, &k)| k == Order::GreedyNecessary);
            gn_children.push(gn.map(|(&c, _)| c).collect());
        }
        Some(Landmarks { number, n, goal, parents, gn_children, weight: None })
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

    /// The landmarks reached at a state (`parent`: its parent's, `None` at the start) and the
    /// estimate there. A landmark is reached where it holds and every landmark ordered before
    /// it was reached at the parent (at the start, where it holds).
    pub(crate) fn evaluate(&self, parent: Option<&[u64]>, facts: &FactCols) -> (Reached, f64) {
        let now = self.holding(facts);
        let mut reached = now.clone();
        if let Some(p) = parent {
            for i in ones(&now) {
                if !self.parents[i].iter().all(|&q| has_bit(p, q)) {
                    clear_bit(&mut reached, i as u32);
                }
            }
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

    /// The landmarks needed where they do not hold: the goal's, and those ordered
    /// greedy-necessarily before a landmark not reached yet.
    fn wanted(&self, reached: &[u64]) -> Reached {
        let mut wanted = self.goal.clone();
        for f in 0..self.n as u32 {
            if self.gn_children[f as usize].iter().any(|&g| !has_bit(reached, g)) {
                set_bit(&mut wanted, f);
            }
        }
        wanted
    }

    /// Whether a relaxed action adds a landmark not reached yet (LAMA's preferred operators of
    /// the landmark count).
    pub(crate) fn reaches_new(&self, relax: &Relaxation, action: u32, reached: &[u64]) -> bool {
        relax.adds(action as usize).iter().any(|&f| self.index(f).is_some_and(|i| !has_bit(reached, i)))
    }
}
