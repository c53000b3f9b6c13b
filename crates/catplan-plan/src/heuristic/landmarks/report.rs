//! A problem's landmark graph written out for people and tests: each landmark's facts as
//! `type(target, …)` (the labels of the elements its morphisms point at, `_` where unlabelled).

use super::graph::{Graph, Order};
use super::landmark_graph;
use crate::heuristic::relaxed::Relaxation;
use crate::problem::Problem;
use crate::replay::keep_labels;
use catplan_core::{CSet, ObId, Part};

/// The landmarks LAMA's search counts for a problem, and their orderings.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LandmarkReport {
    /// Per landmark: its facts (several for a disjunctive landmark: one of them must hold).
    pub landmarks: Vec<Vec<String>>,
    /// Per landmark: whether the goal needs it (so it is needed again where it stops holding).
    pub goal: Vec<bool>,
    /// The orderings, as (landmark before, landmark after, kind).
    pub orderings: Vec<(usize, usize, Order)>,
}

impl LandmarkReport {
    /// How many landmarks are disjunctions of several facts.
    pub fn disjunctive(&self) -> usize {
        self.landmarks.iter().filter(|l| l.len() > 1).count()
    }

    /// How many orderings are of kind `kind`.
    pub fn orderings_of(&self, kind: Order) -> usize {
        self.orderings.iter().filter(|o| o.2 == kind).count()
    }
}

/// The landmark graph of LAMA's search for `problem` (RHW landmarks with reasonable
/// orderings when `ordered`, else the label-propagation facts); `None` where the problem has
/// no relaxation.
pub fn landmark_report(problem: &Problem, ordered: bool) -> Option<LandmarkReport> {
    let init = keep_labels(&problem.init, &problem.identifying_labels());
    let relax = Relaxation::build(problem, &init, None).ok()?;
    let graph = landmark_graph(&relax, ordered, None);
    Some(report(&relax, &graph, &problem.init))
}

/// Writes out `graph`, naming targets by their labels in `labelled` (the initial state).
fn report(relax: &Relaxation, graph: &Graph, labelled: &CSet) -> LandmarkReport {
    let n = graph.slots() as u32;
    let types = relax.fact_types();
    let name = |f: u32| describe(relax, types[f as usize].map(|o| (o, relax.fact_part(f))), f, labelled);
    let landmarks = (0..n).map(|i| graph.facts(i).iter().map(|&f| name(f)).collect()).collect();
    let goal = (0..n).map(|i| graph.is_goal(i)).collect();
    let mut orderings: Vec<_> = graph.orderings().map(|(a, b, k)| (a as usize, b as usize, k)).collect();
    orderings.sort_unstable();
    LandmarkReport { landmarks, goal, orderings }
}

/// Fact `f`, the universe element `element`, as `type(target, …)`.
fn describe(relax: &Relaxation, element: Option<(ObId, Part)>, f: u32, labelled: &CSet) -> String {
    let Some((o, x)) = element else { return format!("fact {f}") };
    let u = relax.universe();
    let s = u.schema();
    let targets: Vec<String> = s
        .homs_out(o)
        .iter()
        .map(|&h| {
            let (c, y) = (s.hom(h).codom, u.subpart(x, h));
            let label = (y < labelled.n_parts(c)).then(|| labelled.label(c, y)).flatten();
            label.unwrap_or("_").to_string()
        })
        .collect();
    format!("{}({})", s.ob_name(o), targets.join(", "))
}
