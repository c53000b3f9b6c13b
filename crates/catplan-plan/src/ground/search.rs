//! Breadth-first search on the ground form: states are bit sets, a successor is a copy with
//! the action's deletions cleared and additions set, and states get ids in the order they are
//! found, so the queue is the id order itself.

use super::table::StateTable;
use super::{find_fact, has_bit, set_bit, GroundTask};
use crate::goal::GoalChecker;
use crate::limits::{Budget, LimitKind};
use crate::plan::Plan;
use crate::problem::Problem;
use crate::replay::{apply_labelled, step_of};
use crate::search::{fill_times, PlanError, Progress, SearchConfig, SearchResult, Status};
use crate::stats::Stats;
use crate::successor::Successors;
use catplan_core::Part;

impl GroundTask {
    /// Whether every fluent of `facts` holds in `state`.
    fn all_hold(state: &[u64], facts: &[u32]) -> bool {
        facts.iter().all(|&f| has_bit(state, f))
    }

    /// Whether action `a` applies in `state`: its preconditions hold and no forbidden fact
    /// set of its negative conditions holds entirely.
    fn applicable(&self, state: &[u64], a: usize) -> bool {
        Self::all_hold(state, self.pre.row(a)) && !self.forbids(state, self.nacs.row(a))
    }

    /// Whether one of these forbidden fact sets holds entirely in `state`.
    fn forbids(&self, state: &[u64], sets: &[u32]) -> bool {
        sets.iter().any(|&i| Self::all_hold(state, self.forbidden.row(i as usize)))
    }

    /// Calls `f` with each action applicable in `state`: those filed under a fluent it holds,
    /// and those without fluent preconditions.
    fn for_each_applicable(&self, state: &[u64], f: &mut dyn FnMut(usize) -> bool) -> bool {
        for (w, &word) in state.iter().enumerate() {
            let mut bits = word;
            while bits != 0 {
                let fluent = w * 64 + bits.trailing_zeros() as usize;
                bits &= bits - 1;
                for &a in self.by_pivot.row(fluent) {
                    if self.applicable(state, a as usize) && f(a as usize) {
                        return true;
                    }
                }
            }
        }
        self.free.iter().any(|&a| self.applicable(state, a as usize) && f(a as usize))
    }

    /// The successor of `state` by action `a`, written into `out`.
    fn apply(&self, state: &[u64], a: usize, out: &mut [u64]) {
        out.copy_from_slice(state);
        for &f in self.del.row(a) {
            out[(f / 64) as usize] &= !(1 << (f % 64));
        }
        for &f in self.add.row(a) {
            set_bit(out, f);
        }
    }

    /// Whether the goal holds in `state`: some instance's fluents hold and none of its
    /// forbidden fact sets does.
    fn is_goal(&self, state: &[u64]) -> bool {
        (0..self.goal_need.len())
            .any(|i| Self::all_hold(state, self.goal_need.row(i)) && !self.forbids(state, self.goal_forbid.row(i)))
    }
}

/// Breadth-first search on the ground form, then the plan replayed on C-sets. `budget` was
/// started before grounding, so limits count the grounding too.
pub(crate) fn bfs(
    problem: &Problem,
    config: &SearchConfig,
    task: &GroundTask,
    mut budget: Budget,
    progress: &mut dyn FnMut(&Progress),
) -> Result<SearchResult, PlanError> {
    let words = task.init.len();
    let mut states = StateTable::new(words);
    states.insert(&task.init);
    let mut parent: Vec<(u32, u32)> = vec![(u32::MAX, u32::MAX)];
    let mut depth: Vec<u32> = vec![0];
    let mut stats = Stats { ground_actions: Some(task.n_actions() as u64), ..Stats::default() };
    let (mut state, mut child) = (vec![0u64; words], vec![0u64; words]);
    let mut outcome = task.is_goal(&task.init).then_some(Ok(0u32));
    let mut id = 0u32;
    while outcome.is_none() {
        if id as usize == states.len() {
            outcome = Some(Err(None));
            break;
        }
        if let Some(k) = budget.check(states.len() as u64, || states.bytes() as u64) {
            outcome = Some(Err(Some(k)));
            break;
        }
        stats.expanded += 1;
        let every = config.progress_every;
        if every > 0 && stats.expanded % every == 0 {
            let g = f64::from(depth[id as usize]);
            let elapsed_secs = budget.elapsed().as_secs_f64();
            let (stored, open) = (states.len() as u64, states.len() - id as usize);
            let (expanded, generated, h) = (stats.expanded, stats.generated, 0.0);
            progress(&Progress { expanded, generated, stored, open, g, h, elapsed_secs });
        }
        state.copy_from_slice(states.get(id));
        task.for_each_applicable(&state, &mut |a| {
            task.apply(&state, a, &mut child);
            stats.generated += 1;
            let (c, new) = states.insert(&child);
            if !new {
                stats.duplicates += 1;
                return false;
            }
            parent.push((id, a as u32));
            depth.push(depth[id as usize] + 1);
            stats.max_depth = stats.max_depth.max(depth[id as usize] + 1);
            if task.is_goal(&child) {
                outcome = Some(Ok(c));
                return true;
            }
            false
        });
        id += 1;
    }
    stats.matches = stats.generated;
    stats.stored = states.len() as u64;
    let (status, limit, plan) = match outcome.expect("the loop ends with an outcome") {
        Ok(goal) => {
            let mut actions = Vec::new();
            let mut at = goal;
            while parent[at as usize].0 != u32::MAX {
                actions.push(parent[at as usize].1);
                at = parent[at as usize].0;
            }
            actions.reverse();
            (Status::Solved, None, Some(replay(problem, task, &actions)?))
        }
        Err(None) => (Status::Unsolvable, None, None),
        Err(Some(k)) => (Status::Limit, Some::<LimitKind>(k), None),
    };
    budget.sample_memory(|| states.bytes() as u64);
    fill_times(&mut stats, &budget);
    Ok(SearchResult {
        status,
        limit,
        cost: plan.as_ref().map(|p| p.cost),
        steps: plan.map(|p| p.steps).unwrap_or_default(),
        stats,
    })
}

/// Replays ground actions from the labelled initial state: each action's match, its facts
/// found again in the replayed state by their legs (frame parts keep their ids).
fn replay(problem: &Problem, task: &GroundTask, actions: &[u32]) -> Result<Plan, PlanError> {
    let succ = Successors::new(&problem.rules);
    let mut full = problem.init.clone();
    let (mut steps, mut cost) = (Vec::new(), 0.0);
    for (i, &a) in actions.iter().enumerate() {
        let rule = task.rule_of[a as usize] as usize;
        let r = &problem.rules[rule];
        let universe_images = &task.images[a as usize];
        let s = r.lhs.schema();
        let mut images: Vec<Part> = Vec::with_capacity(universe_images.len());
        for o in s.obs() {
            for x in r.lhs.parts(o) {
                let img = match &task.legs[o.idx()] {
                    None => succ.image(rule, universe_images, o, x),
                    Some(legs) => {
                        let targets: Vec<Part> = legs
                            .iter()
                            .map(|&h| succ.image(rule, universe_images, s.hom(h).codom, r.lhs.subpart(x, h)))
                            .collect();
                        find_fact(&full, legs, &targets).ok_or_else(|| {
                            PlanError::Internal(format!("step {}: a fact of its match does not hold", i + 1))
                        })?
                    }
                };
                images.push(img);
            }
        }
        let m = succ.unflatten(rule, &images, &full);
        steps.push(step_of(problem, rule, &m, &full));
        let rw = apply_labelled(r, &full, &m, i + 1)
            .map_err(|e| PlanError::Internal(format!("step {} does not replay: {e}", i + 1)))?;
        full = rw.state;
        cost += r.cost;
    }
    if !GoalChecker::new(&problem.goal).holds(&full) {
        return Err(PlanError::Internal("the ground plan does not reach the goal".into()));
    }
    Ok(Plan { cost, steps })
}
