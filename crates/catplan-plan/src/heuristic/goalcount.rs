//! The goal-count heuristic: the number of goal atoms (a top part of the goal pattern with
//! everything it points to) that do not embed in the state on their own, times the cheapest
//! rule cost.
//!
//! Not admissible in general: one rule application can make several atoms embeddable at once
//! (a rule that adds a loaf adds its `Thing` too, and an atom's pins are all a step needs).
//! It is admissible when no application can newly satisfy two atoms, as in blocksworld with
//! `On` goals and in the Tower of Hanoi, where every move adds one `On`.

use crate::goal::GoalChecker;
use catplan_core::CSet;

/// The goal-count estimate of `x`.
pub(crate) fn goal_count(goal: &GoalChecker, x: &CSet, min_cost: f64) -> f64 {
    goal.unsatisfied_atoms(x) as f64 * min_cost
}
