//! A goal's forbidden facts in the relaxation: a goal `forbid` block that forbids one fact
//! beside the goal (PDDL's universal goal `forall p. served p`, which the import turns into
//! the absence of an auxiliary derived fact) becomes a precondition `¬f` of each relaxed goal
//! match, as Fast Downward's translator makes a negated goal atom.
//!
//! Such a block adds exactly one part to the goal pattern, of a type without attributes and
//! pointed at by nothing, whose legs point at goal parts or at parts pinned to labelled
//! initial elements (with what those parts imply); it adds no attribute condition to the goal.
//! At a goal match the legs fix one fact `f`: where the state holds `f` the block's extension
//! exists unless monicity keeps it from `f` (a pinned part on the match's own element, or `f`
//! one of the match's own facts), and there the condition is left out. So a real goal state
//! is a relaxed goal state, and hmax stays admissible.

use crate::problem::{Forbid, Goal};
use catplan_core::{CSet, HomId, ObId, Part, UNDEF};
use std::sync::Arc;

/// Where a leg of the forbidden fact points.
#[derive(Clone, Debug)]
enum Leg {
    /// At a goal part.
    Goal(ObId, Part),
    /// At the initial element with this label.
    Pinned(ObId, Arc<str>),
}

/// A goal `forbid` block that forbids one fact: its type and where each of its legs points.
#[derive(Clone, Debug)]
pub(super) struct GoalAbsence {
    ob: ObId,
    legs: Vec<(HomId, Leg)>,
}

/// The goal's `forbid` blocks that forbid one derived fact each (see the module). Only derived
/// facts: a negated goal fact that rules delete (termes' `(not (has-block))`) steered the greedy
/// search worse (termes p01: 34 k -> 93 k expansions, cost 170 -> 260).
pub(super) fn goal_absences(goal: &Goal, derived: &[bool]) -> Vec<GoalAbsence> {
    let absences = goal.forbid.iter().filter_map(|f| absence(&goal.pattern, f));
    absences.filter(|a| derived[a.ob.idx()]).collect()
}

/// The one fact `f` forbids beside goal pattern `g`, if that is all it forbids.
fn absence(g: &CSet, f: &Forbid) -> Option<GoalAbsence> {
    let (s, p) = (g.schema(), &f.pattern);
    if !f.map.is_monic()
        || s.attrs().any(|a| g.parts(s.attr(a).dom).any(|x| p.attr(f.map.at(s.attr(a).dom, x), a) != g.attr(x, a)))
    {
        return None;
    }
    let preimage = |o: ObId, y: Part| g.parts(o).find(|&x| f.map.at(o, x) == y);
    let pin = |o: ObId, y: Part| f.pins.iter().find(|q| q.ob == o && q.part == y).map(|q| Arc::from(q.label.as_str()));
    // Parts a pin fixes: the pinned ones and what they point at.
    let mut fixed: Vec<(ObId, Part)> = f.pins.iter().map(|q| (q.ob, q.part)).collect();
    let mut i = 0;
    while i < fixed.len() {
        let (o, y) = fixed[i];
        i += 1;
        for &h in s.homs_out(o) {
            let next = (s.hom(h).codom, p.subpart(y, h));
            if !fixed.contains(&next) {
                fixed.push(next);
            }
        }
    }
    let mut extra = s
        .obs()
        .flat_map(|o| p.parts(o).map(move |y| (o, y)))
        .filter(|&(o, y)| preimage(o, y).is_none() && !fixed.contains(&(o, y)));
    let ((ob, y), None) = (extra.next()?, extra.next()) else { return None };
    let bare = |o: ObId| s.attrs_of(o).is_empty();
    if !bare(ob) || !s.homs_in(ob).is_empty() || !fixed.iter().all(|&(o, _)| bare(o)) {
        return None;
    }
    let legs = s.homs_out(ob).iter().map(|&h| {
        let (c, t) = (s.hom(h).codom, p.subpart(y, h));
        let leg = match preimage(c, t) {
            Some(x) => Leg::Goal(c, x),
            None => Leg::Pinned(c, pin(c, t)?),
        };
        Some((h, leg))
    });
    Some(GoalAbsence { ob, legs: legs.collect::<Option<_>>()? })
}

/// The universe element with `label` of type `o`, if exactly one has it.
fn labelled(u: &CSet, o: ObId, label: &str) -> Option<Part> {
    let mut hits = u.parts(o).filter(|&e| u.label(o, e) == Some(label));
    match (hits.next(), hits.next()) {
        (Some(e), None) => Some(e),
        _ => None,
    }
}

impl GoalAbsence {
    /// The universe fact this block forbids at a goal match (`at` its images), if the universe
    /// has it and the block could extend the match there (see the module).
    pub(super) fn fact_at(&self, u: &CSet, goal: &CSet, at: &dyn Fn(ObId, Part) -> Part) -> Option<Part> {
        let mut targets = Vec::with_capacity(self.legs.len());
        for (h, leg) in &self.legs {
            let e = match leg {
                Leg::Goal(o, x) => at(*o, *x),
                Leg::Pinned(o, label) => {
                    let e = labelled(u, *o, label)?;
                    // Monic: the pinned part may not land on one of the match's elements.
                    if goal.parts(*o).any(|x| at(*o, x) == e) {
                        return None;
                    }
                    e
                }
            };
            targets.push((*h, e));
        }
        let ((h0, e0), rest) = targets.split_first()?;
        let y = u.incident(*e0, *h0).iter().copied().find(|&y| rest.iter().all(|&(h, e)| u.subpart(y, h) == e))?;
        // A fact of the match itself cannot be a second, forbidden one.
        (!goal.parts(self.ob).any(|x| at(self.ob, x) == y)).then_some(y)
    }

    /// The fact's type.
    pub(super) fn ob(&self) -> ObId {
        self.ob
    }

    /// Whether the fact's legs point only at elements of types `created` does not mark: the
    /// universe may fold elements that rules create into one, so a fact on them could stand
    /// for another real fact than the match's (see [`super::negation::keep_exact`]).
    pub(super) fn is_exact(&self, created: &[bool]) -> bool {
        self.legs.iter().all(|(_, leg)| match leg {
            Leg::Goal(o, _) | Leg::Pinned(o, _) => !created[o.idx()],
        })
    }

    /// The universe elements its legs must point at where known: the pinned elements, and the
    /// goal parts' elements that `det` determines (`UNDEF` where it does not).
    pub(super) fn known_legs(&self, u: &CSet, det: &[Vec<Part>]) -> Vec<(HomId, Part)> {
        let known = |leg: &Leg| match leg {
            Leg::Goal(o, x) => Some(det[o.idx()][*x as usize]).filter(|&e| e != UNDEF),
            Leg::Pinned(o, label) => labelled(u, *o, label),
        };
        self.legs.iter().filter_map(|(h, leg)| Some((*h, known(leg)?))).collect()
    }
}
