//! The depth-first baseline of the authors' AlgebraicPlanning.jl: from each state try every
//! rule in order and every match in the core's order, recursing up to a depth bound, with no
//! repeated-state detection (a state on the current path can be visited again). It returns the
//! first plan found, which need not be short, and `limit: depth` when the bounded space holds
//! none.

use super::{fill_times, replay_hops, Hop, PlanError, Progress, SearchConfig, SearchResult, Status};
use crate::avoid::Avoid;
use crate::goal::GoalChecker;
use crate::limits::{Budget, LimitKind};
use crate::problem::Problem;
use crate::replay::keep_labels;
use crate::stats::Stats;
use crate::successor::Successors;
use catplan_core::{CSet, Part};

struct Frame {
    state: CSet,
    matches: Vec<(usize, Box<[Part]>)>,
    next: usize,
}

pub(crate) fn search(
    problem: &Problem,
    config: &SearchConfig,
    progress: &mut dyn FnMut(&Progress),
) -> Result<SearchResult, PlanError> {
    let mut budget = Budget::new(&config.limits);
    let succ = Successors::for_problem(problem);
    let goal = GoalChecker::new(&problem.goal);
    let pinned = problem.identifying_labels();
    let init = keep_labels(&problem.init, &pinned);
    let avoid = Avoid::new(problem);
    let mut stats = Stats::default();
    let mut stack: Vec<Frame> = Vec::new();
    let mut outcome: Option<Result<(), LimitKind>> = None;
    if avoid.contains(&init) {
        stats.dead_ends += 1;
    } else if goal.holds(&init) {
        outcome = Some(Ok(()));
    } else {
        let matches = succ.all_matches(&init);
        stats.expanded += 1;
        stats.matches += matches.len() as u64;
        stack.push(Frame { state: init, matches, next: 0 });
    }
    let mut cut = false;
    while outcome.is_none() {
        let Some(top) = stack.last_mut() else { break };
        if top.next >= top.matches.len() {
            stack.pop();
            continue;
        }
        let (rule, images) = top.matches[top.next].clone();
        top.next += 1;
        if let Some(k) = budget.check(stats.generated, || 0) {
            outcome = Some(Err(k));
            break;
        }
        let m = succ.unflatten(rule, &images, &top.state);
        stats.generated += 1;
        // A match whose rewrite fails is not applicable.
        let Ok(child) = succ.apply(&top.state, rule, &m).map(|rw| rw.state) else { continue };
        let depth = stack.len() as u32;
        stats.max_depth = stats.max_depth.max(depth);
        if avoid.contains(&child) {
            stats.dead_ends += 1;
            continue;
        }
        if goal.holds(&child) {
            stack.push(Frame { state: child, matches: Vec::new(), next: 0 });
            outcome = Some(Ok(()));
            break;
        }
        if depth >= config.depth_bound {
            cut = true;
            continue;
        }
        let matches = succ.all_matches(&child);
        stats.expanded += 1;
        stats.matches += matches.len() as u64;
        if config.progress_every > 0 && stats.expanded % config.progress_every == 0 {
            progress(&Progress {
                expanded: stats.expanded,
                generated: stats.generated,
                stored: 0,
                open: stack.len(),
                g: depth as f64,
                h: 0.0,
                elapsed_secs: budget.elapsed().as_secs_f64(),
            });
        }
        stack.push(Frame { state: child, matches, next: 0 });
    }
    budget.sample_memory(|| 0);
    let (status, limit, plan) = match outcome {
        Some(Ok(())) => {
            // The path: each frame after the first was reached by the match its parent last took.
            let mut hops = Vec::new();
            for w in stack.windows(2) {
                let (rule, images) = w[0].matches[w[0].next - 1].clone();
                hops.push(Hop { rule, images, from: &w[0].state, to: None });
            }
            (Status::Solved, None, Some(replay_hops(problem, &succ, &pinned, &hops)?))
        }
        Some(Err(k)) => (Status::Limit, Some(k), None),
        None if cut => (Status::Limit, Some(LimitKind::Depth), None),
        None => (Status::Unsolvable, None, None),
    };
    fill_times(&mut stats, &budget);
    Ok(SearchResult::new(status, limit, plan, stats))
}
