//! Breadth-first search on the ground form (states as bit sets of facts, see
//! `catplan_plan::ground`) checked against outside truth and against the search on C-sets:
//! every IPC instance has a ground form; its plans have Fast Downward's optimal cost and are
//! valid under VAL (when `CATPLAN_VALIDATE` is set) and under catplan's own replay; and with a
//! goal that never holds both searches visit the whole state space and count the same states
//! (on a frame without symmetries, isomorphic states are equal fact sets); the heuristic
//! searches on it estimate as on C-sets.

mod pddl_support;

use catplan_io::pddl::load;
use catplan_plan::{ground, plan, validate, Algorithm, Goal, HeuristicKind, Problem, SearchConfig, SearchResult};
use catplan_plan::{Limits, Status};
use pddl_support::*;

fn bfs(problem: &Problem, ground: bool, max_states: Option<u64>) -> SearchResult {
    search(problem, Algorithm::Bfs, HeuristicKind::Blind, ground, max_states)
}

fn search(problem: &Problem, a: Algorithm, h: HeuristicKind, ground: bool, max_states: Option<u64>) -> SearchResult {
    let limits = Limits { max_states, ..Limits::default() };
    let c = SearchConfig { ground, limits, ..SearchConfig::new(a, h) };
    plan(problem, &c).expect("the search runs")
}

#[test]
fn every_instance_plans_optimally_and_validly_on_its_ground_form() {
    let val = validate_tool();
    for (domain, problem, cost) in instances() {
        let (d, p) = texts(&domain, &problem);
        let task = load(&d, &p).unwrap_or_else(|e| panic!("{domain}/{problem}: {e}"));
        assert_eq!(ground::obstacle(&task.problem), None, "{domain}/{problem}");
        let r = bfs(&task.problem, true, None);
        assert!(r.stats.ground_actions.is_some_and(|n| n > 0), "{domain}/{problem}: {:?}", r.stats);
        assert_eq!(r.cost, Some(cost as f64), "{domain}/{problem}");
        validate(&task.problem, &r.steps).unwrap_or_else(|e| panic!("{domain}/{problem}: catplan's replay: {e}"));
        if let Some(val) = &val {
            let (dp, pp) = paths(&domain, &problem);
            val_check(val, &dp, &pp, &task.ipc_plan(&r.steps)).unwrap_or_else(|e| panic!("{domain}/{problem}: {e}"));
        }
    }
}

#[test]
fn ground_and_cset_searches_count_the_same_states() {
    let mut compared = 0;
    for (domain, problem, _) in instances() {
        let (d, p) = texts(&domain, &problem);
        let mut task = load(&d, &p).unwrap();
        task.problem.goal = Goal::never(task.problem.schema.clone());
        let ground = bfs(&task.problem, true, Some(3_000));
        if ground.status != Status::Unsolvable {
            continue; // too many states for the search on C-sets in a debug build
        }
        let csets = bfs(&task.problem, false, None);
        assert_eq!(csets.status, Status::Unsolvable, "{domain}/{problem}");
        assert!(ground.stats.ground_actions.is_some() && csets.stats.ground_actions.is_none());
        assert_eq!(ground.stats.stored, csets.stats.stored, "{domain}/{problem}: states");
        assert_eq!(ground.stats.generated, csets.stats.generated, "{domain}/{problem}: successors");
        assert_eq!(ground.stats.duplicates, csets.stats.duplicates, "{domain}/{problem}: duplicates");
        // Blocksworld with an arm has 22, 125 and 866 states for 3, 4 and 5 blocks.
        let known = [("p01-3blocks", 22), ("p02-4blocks", 125), ("p03-5blocks", 866)];
        if let Some((_, n)) = known.iter().find(|(p, _)| domain == "blocksworld" && *p == problem) {
            assert_eq!(ground.stats.stored, *n, "{domain}/{problem}");
        }
        compared += 1;
    }
    assert!(compared >= 8, "only {compared} instances compared");
}

#[test]
fn heuristic_searches_on_the_ground_form_agree_with_those_on_csets() {
    // The relaxed heuristics read a ground state's facts off its bits: the initial estimates
    // are those of the C-set's facts, the optimal searches find the optimal costs, every plan
    // replays. (Greedy searches may take other plans: successors come in another order.)
    let optimal = [(Algorithm::Astar, HeuristicKind::Blind), (Algorithm::Astar, HeuristicKind::HMax)];
    let greedy = [
        (Algorithm::LazyGbfs, HeuristicKind::HFF),
        (Algorithm::Gbfs, HeuristicKind::HFF),
        (Algorithm::Wastar, HeuristicKind::HAdd),
    ];
    for (domain, problem, cost) in instances() {
        let (d, p) = texts(&domain, &problem);
        let task = load(&d, &p).unwrap();
        for (a, h) in optimal.into_iter().chain(greedy) {
            let (g, c) = (search(&task.problem, a, h, true, None), search(&task.problem, a, h, false, None));
            let what = format!("{domain}/{problem} with {a:?}/{h:?}");
            assert!(g.stats.ground_actions.is_some() && c.stats.ground_actions.is_none(), "{what}");
            assert_eq!(g.stats.initial_h, c.stats.initial_h, "{what}: initial estimate");
            assert!(g.solved() && c.solved(), "{what}");
            if optimal.contains(&(a, h)) {
                assert_eq!((g.cost, c.cost), (Some(cost as f64), Some(cost as f64)), "{what}");
            }
            validate(&task.problem, &g.steps).unwrap_or_else(|e| panic!("{what}: {e}"));
        }
    }
}
