//! Plans of the ground form replayed on C-sets, so that their steps and bindings are those
//! of the search on C-sets.

use super::GroundTask;
use crate::goal::GoalChecker;
use crate::outcome::PlanError;
use crate::plan::Plan;
use crate::problem::Problem;
use crate::replay::step_of;
use crate::successor::Successors;
use catplan_core::{CSet, Part};

/// Replays ground actions from the labelled initial state: each action's match, its facts
/// found again in the replayed state by their legs (frame parts keep their ids).
pub(crate) fn replay(problem: &Problem, task: &GroundTask, actions: &[u32]) -> Result<Plan, PlanError> {
    let succ = Successors::for_problem(problem);
    let mut full = problem.init.clone();
    let (mut steps, mut cost) = (Vec::new(), 0.0);
    for (i, &a) in actions.iter().enumerate() {
        let rule = task.rule_of[a as usize] as usize;
        let r = &problem.rules[rule];
        let universe_images = &task.images[a as usize];
        let s = r.lhs().schema();
        let mut images: Vec<Part> = Vec::with_capacity(universe_images.len());
        for o in s.obs() {
            for x in r.lhs().parts(o) {
                let img = match &task.legs[o.idx()] {
                    None => succ.image(rule, universe_images, o, x),
                    Some(legs) => {
                        let targets: Vec<Part> = legs
                            .iter()
                            .map(|&h| succ.image(rule, universe_images, s.hom(h).codom, r.lhs().subpart(x, h)))
                            .collect();
                        full.part_with_legs(o, legs, &targets).ok_or_else(|| {
                            PlanError::Internal(format!("step {}: a fact of its match does not hold", i + 1))
                        })?
                    }
                };
                images.push(img);
            }
        }
        let m = succ.unflatten(rule, &images, &full);
        steps.push(step_of(problem, rule, &m, &full));
        let rw =
            r.rewrite(&full, &m).map_err(|e| PlanError::Internal(format!("step {} does not replay: {e}", i + 1)))?;
        cost += rw.cost;
        full = rw.state;
        succ.close(&mut full);
    }
    if !GoalChecker::new(&problem.goal).holds(&full) {
        return Err(PlanError::Internal("the ground plan does not reach the goal".into()));
    }
    check_values(task, actions, &full)?;
    Ok(Plan { cost, steps })
}

/// Checks that the ground plan leaves each slot with the value the replay on C-sets left
/// its attribute with.
fn check_values(task: &GroundTask, actions: &[u32], full: &CSet) -> Result<(), PlanError> {
    let values = &task.values;
    if values.is_empty() {
        return Ok(());
    }
    let mut pool = values.pool.clone();
    let (mut state, mut next) = (task.init.clone(), task.init.clone());
    for (i, &a) in actions.iter().enumerate() {
        if !task.apply(&state, a as usize, &mut next, &mut pool) {
            return Err(PlanError::Internal(format!("step {}: a new value fails to compute", i + 1)));
        }
        std::mem::swap(&mut state, &mut next);
    }
    for (k, &(a, p)) in values.slots.of.iter().enumerate() {
        if full.attr(p, a) != pool.get(values.id(&state, k as u32)) {
            return Err(PlanError::Internal(format!(
                "the ground plan leaves {} of element {} unlike the replay",
                full.schema().attr(a).name,
                p + 1
            )));
        }
    }
    Ok(())
}
