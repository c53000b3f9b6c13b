//! Heuristics: estimates of the cost from a state to the goal.
//!
//! | name | estimate | admissible |
//! |---|---|---|
//! | `blind` | 0 | yes |
//! | `goalcount` | goal atoms not embeddable × cheapest rule cost | no (see [`goalcount`](self)) |
//! | `hmax` | relaxed cost of the costliest precondition chain | yes |
//! | `hadd` | relaxed costs summed over preconditions | no |
//! | `hff` | cost of a relaxed plan | no |
//!
//! A* returns optimal plans with the admissible ones ([`HeuristicKind::admissible`]).
//!
//! Every heuristic accepts every problem: the relaxed ones read it through a relaxation that
//! only adds possibilities (`relaxed/view.rs`), and where there is none (rules that merge
//! kept elements, a relaxation past its caps) they fall back to `Fallback`. An infinite
//! estimate is always a proof that no plan exists.

mod blind;
mod goalcount;
pub mod landmarks;
pub(crate) mod relaxed;

use crate::goal::GoalChecker;
use crate::problem::Problem;
use catplan_core::{CSet, ObId, Part};
use relaxed::{FactCols, Reading, Relaxation, RelaxedKind};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Which heuristic a search uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HeuristicKind {
    /// 0 everywhere.
    #[default]
    Blind,
    /// Goal atoms that do not embed.
    #[serde(rename = "goalcount")]
    GoalCount,
    /// The relaxed max heuristic.
    HMax,
    /// The relaxed additive heuristic.
    HAdd,
    /// The FF heuristic: the cost of a relaxed plan.
    #[serde(rename = "hff")]
    HFF,
}

impl HeuristicKind {
    /// Whether the estimate never exceeds the true cost (so A* with it is optimal).
    pub fn admissible(self) -> bool {
        matches!(self, HeuristicKind::Blind | HeuristicKind::HMax)
    }
    /// Whether the heuristic can name preferred operators.
    pub fn has_preferred(self) -> bool {
        matches!(self, HeuristicKind::HAdd | HeuristicKind::HFF)
    }
    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            HeuristicKind::Blind => "blind",
            HeuristicKind::GoalCount => "goalcount",
            HeuristicKind::HMax => "hmax",
            HeuristicKind::HAdd => "hadd",
            HeuristicKind::HFF => "hff",
        }
    }
}

impl std::str::FromStr for HeuristicKind {
    type Err = String;
    fn from_str(s: &str) -> Result<HeuristicKind, String> {
        Ok(match s {
            "blind" => HeuristicKind::Blind,
            "goalcount" | "goal-count" => HeuristicKind::GoalCount,
            "hmax" => HeuristicKind::HMax,
            "hadd" => HeuristicKind::HAdd,
            "hff" | "ff" => HeuristicKind::HFF,
            _ => return Err(format!("unknown heuristic `{s}` (blind, goalcount, hmax, hadd, hff)")),
        })
    }
}

/// A heuristic's value at a state, with the ground actions it prefers.
#[derive(Clone, Debug, Default)]
pub(crate) struct Evaluation {
    pub(crate) h: f64,
    pub(crate) preferred: Vec<u32>,
}

/// What a relaxed heuristic estimates where the problem has no relaxation: hmax the cost of
/// one step wherever the goal does not hold (admissible: some step is needed), hadd and hFF
/// the goal count. Neither is ever infinite, so no state is called a dead end.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Fallback {
    /// 0 where the goal holds, else the cheapest rule's cost.
    OneStep,
    /// The goal count ([`goalcount`]).
    GoalCount,
}

/// A heuristic ready to evaluate states.
pub(crate) enum Heuristic {
    Blind,
    GoalCount { min_cost: f64 },
    Relaxed { relax: Box<Relaxation>, kind: RelaxedKind },
    Fallback { min_cost: f64, kind: Fallback },
}

/// A preferred ground action's rule, the `L` parts that key it and their facts.
pub(crate) type Binding<'a> = (usize, Vec<(ObId, Part)>, &'a [u32]);

impl Heuristic {
    /// The heuristic `kind` for `problem` from its (pin-labelled) initial state `init`.
    /// A relaxation not built by `deadline` gives way to the fallback estimate (the search
    /// then stops at its time limit).
    pub(crate) fn new(kind: HeuristicKind, problem: &Problem, init: &CSet, deadline: Option<Instant>) -> Heuristic {
        let min_cost = problem.min_cost();
        let relaxed = |k, fallback| match Relaxation::build(problem, init, deadline) {
            Ok(relax) => Heuristic::Relaxed { relax: Box::new(relax), kind: k },
            Err(_) => Heuristic::Fallback { min_cost, kind: fallback },
        };
        match kind {
            HeuristicKind::Blind => Heuristic::Blind,
            HeuristicKind::GoalCount => Heuristic::GoalCount { min_cost },
            HeuristicKind::HMax => relaxed(RelaxedKind::Max, Fallback::OneStep),
            HeuristicKind::HAdd => relaxed(RelaxedKind::Add, Fallback::GoalCount),
            HeuristicKind::HFF => relaxed(RelaxedKind::Ff, Fallback::GoalCount),
        }
    }

    /// Whether the estimate reads the state's C-set (so the search cannot run on the ground
    /// form, whose states are bit sets).
    pub(crate) fn reads_states(&self) -> bool {
        matches!(self, Heuristic::GoalCount { .. } | Heuristic::Fallback { .. })
    }

    /// The relaxation, when the heuristic tracks facts.
    pub(crate) fn relaxation(&self) -> Option<&Relaxation> {
        match self {
            Heuristic::Relaxed { relax, .. } => Some(relax),
            _ => None,
        }
    }

    /// Greedy searches estimate with unit action costs where the rules' costs differ, as
    /// LAMA's first iteration does ([`Relaxation::use_unit_costs`]); hmax keeps the costs.
    pub(crate) fn use_unit_costs(&mut self) {
        if let Heuristic::Relaxed { relax, kind } = self {
            if *kind != RelaxedKind::Max && relax.has_varied_costs() {
                relax.use_unit_costs();
            }
        }
    }

    /// The anytime iterations estimate with plus-one costs where the rules' costs differ, as
    /// LAMA's do ([`Relaxation::use_plus_one_costs`]); hmax keeps the costs.
    pub(crate) fn use_plus_one_costs(&mut self) {
        if let Heuristic::Relaxed { relax, kind } = self {
            if *kind != RelaxedKind::Max && relax.has_varied_costs() {
                relax.use_plus_one_costs();
            }
        }
    }

    /// Whether [`Heuristic::evaluate`] can also estimate without negative conditions, and
    /// the estimate differs for some state.
    pub(crate) fn has_plain(&self) -> bool {
        self.relaxation().is_some_and(Relaxation::has_negation)
    }

    /// The estimate at a state: with `negation` false, relaxed heuristics ignore negative
    /// conditions (as they did before [`relaxed`] learned them; the greedy lazy search takes
    /// turns between both). `readings` are the state's tracked numbers where `x` does not
    /// hold them (the ground form's states).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn evaluate(
        &mut self,
        goal: &GoalChecker,
        x: &CSet,
        facts: Option<&FactCols>,
        readings: Option<&[Reading]>,
        want_preferred: bool,
        negation: bool,
    ) -> Evaluation {
        match self {
            Heuristic::Blind => Evaluation { h: blind::blind(), preferred: Vec::new() },
            Heuristic::GoalCount { min_cost } => {
                Evaluation { h: goalcount::goal_count(goal, x, *min_cost), preferred: Vec::new() }
            }
            Heuristic::Relaxed { relax, kind } => {
                let facts = facts.expect("relaxed heuristics track facts");
                relax.read_values(x, facts, readings);
                let (h, preferred) = relax.evaluate(facts, *kind, want_preferred, negation);
                Evaluation { h, preferred }
            }
            Heuristic::Fallback { min_cost, kind: Fallback::OneStep } => {
                Evaluation { h: if goal.holds(x) { 0.0 } else { *min_cost }, preferred: Vec::new() }
            }
            Heuristic::Fallback { min_cost, kind: Fallback::GoalCount } => {
                Evaluation { h: goalcount::goal_count(goal, x, *min_cost), preferred: Vec::new() }
            }
        }
    }

    /// The ground action of a successor (for preferred operators).
    /// The rule of a preferred ground action and the `L` parts and facts that key it (see
    /// [`Relaxation::binding_of`]).
    pub(crate) fn binding_of(&self, a: u32) -> Option<Binding<'_>> {
        let relax = self.relaxation()?;
        let (rule, key, facts) = relax.binding_of(a)?;
        Some((rule, key.iter().map(|&i| relax.flat_part(rule, i)).collect(), facts))
    }

    pub(crate) fn action_of(
        &self,
        rule: usize,
        images: &[Part],
        facts: Option<&FactCols>,
        problem: &Problem,
    ) -> Option<u32> {
        match (self, facts) {
            (Heuristic::Relaxed { relax, .. }, Some(f)) => relax.action_of(rule, images, f, &problem.rules[rule]),
            _ => None,
        }
    }
}
