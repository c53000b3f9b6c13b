//! Replaying a plan step by step, keeping for each step its match and what the rewrite
//! deleted and added.

use catplan_core::{CSet, Match, Rewritten};
use catplan_plan::{PlanStep, Problem, Replayer};

/// One replayed step.
#[derive(Clone, Debug)]
pub struct Traced {
    /// The step, with complete bindings.
    pub step: PlanStep,
    /// The rule's index in the problem.
    pub rule: usize,
    /// The state before (labelled as plans name elements).
    pub before: CSet,
    /// The state after.
    pub after: CSet,
    /// The match of the rule's precondition in `before`.
    pub matched: Match,
    /// What the rewrite deleted, added and renumbered (ids of `before` and `after`).
    pub rewritten: Rewritten,
}

/// Replays `steps` from the initial state. Returns the steps replayed and, when one could not
/// be, why (the steps after it are left out).
pub fn trace(problem: &Problem, steps: &[PlanStep]) -> (Vec<Traced>, Option<String>) {
    let mut replayer = Replayer::new(problem);
    let mut out = Vec::with_capacity(steps.len());
    for (i, st) in steps.iter().enumerate() {
        let Some(rule) = problem.rule_index(&st.rule) else {
            return (out, Some(format!("step {}: no rule is named `{}`", i + 1, st.rule)));
        };
        let before = replayer.state().clone();
        let r = &problem.rules[rule];
        let found = r.compile().matches(&before, usize::MAX).into_iter().find(|m| {
            let full = replayer.step_for(rule, m);
            st.bindings.0.iter().all(|(g, e)| full.bindings.get(g) == Some(e.as_str()))
        });
        let Some(m) = found else {
            return (out, Some(format!("step {} ({st}): no match of `{}` has these bindings", i + 1, st.rule)));
        };
        let rewritten = match r.rewrite(&before, &m) {
            Ok(rw) => rw,
            Err(e) => return (out, Some(format!("step {} ({st}): {e}", i + 1))),
        };
        let step = match replayer.apply(rule, &m) {
            Ok(step) => step,
            Err(e) => return (out, Some(e.to_string())),
        };
        out.push(Traced { step, rule, before, after: replayer.state().clone(), matched: m, rewritten });
    }
    (out, None)
}
