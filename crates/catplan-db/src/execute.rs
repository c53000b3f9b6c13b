//! Executing a plan against a world: each step its own transaction on the world as it is
//! then, stopping at the first step that no longer applies (the execute-and-monitor loop).

use crate::error::DbError;
use crate::step::{Applied, RuleSet, StepRequest};
use crate::world::World;
use catplan_plan::PlanStep;

/// How an execution went.
#[derive(Debug)]
pub struct Executed {
    /// The steps committed, in order.
    pub applied: Vec<Applied>,
    /// The step (1-based) that stopped the run and why, if one did.
    pub stopped: Option<(usize, DbError)>,
}

impl World {
    /// Applies `steps` one transaction each; stops at the first that fails.
    pub fn execute(&mut self, rules: &RuleSet, steps: &[PlanStep]) -> Executed {
        let mut applied = Vec::new();
        for (i, st) in steps.iter().enumerate() {
            match self.apply(rules, &StepRequest::Bindings(st.clone())) {
                Ok(a) => applied.push(a),
                Err(e) => return Executed { applied, stopped: Some((i + 1, e)) },
            }
        }
        Executed { applied, stopped: None }
    }
}
