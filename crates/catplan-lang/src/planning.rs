//! From an elaborated `.cat` problem to the planner's [`catplan_plan::Problem`].

use crate::elaborate::{Module, ProblemDecl};
use catplan_plan::{Forbid, Goal, Pin, Problem, ProblemError};
use thiserror::Error;

/// Why a `.cat` problem cannot be handed to the planner.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum PlanProblemError {
    /// The problem names a schema the module does not have.
    #[error("unknown schema `{0}`")]
    UnknownSchema(String),
    /// The problem's `init` names an instance the module does not have.
    #[error("unknown instance `{0}`")]
    UnknownInstance(String),
    /// The problem's `rules` name a rule the module does not have.
    #[error("unknown rule `{0}`")]
    UnknownRule(String),
    /// The planner rejects the assembled problem.
    #[error(transparent)]
    Problem(#[from] ProblemError),
}

/// Assembles the planner's problem from an elaborated `.cat` problem (as `catplan plan` does).
///
/// A problem that says `named` gets [`Problem::with_named_elements`].
pub fn to_plan_problem(module: &Module, decl: &ProblemDecl) -> Result<Problem, PlanProblemError> {
    let schema =
        module.schema(&decl.schema).ok_or_else(|| PlanProblemError::UnknownSchema(decl.schema.clone()))?.schema.clone();
    let init =
        module.instance(&decl.init).ok_or_else(|| PlanProblemError::UnknownInstance(decl.init.clone()))?.cset.clone();
    let defs = decl
        .rules
        .iter()
        .map(|r| module.rule(r).ok_or_else(|| PlanProblemError::UnknownRule(r.clone())))
        .collect::<Result<Vec<_>, _>>()?;
    let pins = |ps: &[crate::Pin]| {
        ps.iter().map(|(ob, part, label)| Pin { ob: *ob, part: *part, label: label.clone() }).collect()
    };
    let goal = Goal {
        pattern: decl.goal.cset.clone(),
        pins: pins(&decl.goal.pins),
        forbid: decl
            .forbid
            .iter()
            .map(|f| Forbid { pattern: f.pattern.cset.clone(), map: f.map.clone(), pins: pins(&f.pattern.pins) })
            .collect(),
        guards: decl.guards.clone(),
    };
    let avoid = decl.avoid.iter().map(|a| Goal {
        pattern: a.cset.clone(),
        pins: pins(&a.pins),
        forbid: Vec::new(),
        guards: Vec::new(),
    });
    let derived = module.schema(&decl.schema).map(|s| (*s.derived).clone());
    let mut problem =
        Problem::new(schema, init, defs.iter().map(|d| d.rule.clone()).collect(), goal)?.with_avoid(avoid.collect())?;
    if let Some(d) = derived.filter(|d| !d.is_empty()) {
        problem = problem.with_derived(d)?;
    }
    if decl.named {
        problem = problem.with_named_elements();
    }
    for (i, d) in defs.iter().enumerate() {
        problem = problem.with_generator_order(i, d.generator_order())?;
    }
    Ok(problem)
}
