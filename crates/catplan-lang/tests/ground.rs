//! The ground form on `.cat` problems: which have one (rigid frames, rules that only add and
//! delete facts), and breadth-first search on it agreeing with the search on C-sets, on plans
//! and, with a goal that never holds, on the whole state space. Hanoi's negative conditions
//! name elements the match does not bind (`nothing lies on the disc`), and its things carry
//! names as attributes.

use catplan_lang::{load, render_all, to_plan_problem};
use catplan_plan::{ground, plan, validate, Algorithm, Goal, HeuristicKind, Limits, Problem, SearchConfig};
use catplan_plan::{SearchResult, Status};
use std::path::Path;

fn problem(file: &str, name: &str) -> Problem {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(file);
    let loaded = load(&path).expect("readable example");
    assert!(loaded.diagnostics.is_empty(), "{}", render_all(&loaded.sources, &loaded.diagnostics));
    to_plan_problem(&loaded.module, loaded.module.problem(name).expect("the problem")).expect("plannable")
}

fn bfs(problem: &Problem, ground: bool) -> SearchResult {
    let c =
        SearchConfig { ground, limits: Limits::default(), ..SearchConfig::new(Algorithm::Bfs, HeuristicKind::Blind) };
    plan(problem, &c).expect("the search runs")
}

#[test]
fn ground_and_cset_searches_agree_on_plans_and_state_spaces() {
    // (file, problem, optimal cost, reachable states)
    let cases =
        [("examples/hanoi/hanoi.cat", "solve", 7.0, 27), ("examples/blocksworld/blocksworld.cat", "sussman", 6.0, 22)];
    for (file, name, cost, states) in cases {
        let mut p = problem(file, name);
        assert_eq!(ground::obstacle(&p), None, "{file}");
        let (g, c) = (bfs(&p, true), bfs(&p, false));
        assert!(g.stats.ground_actions.is_some() && c.stats.ground_actions.is_none(), "{file}");
        assert_eq!((g.cost, c.cost), (Some(cost), Some(cost)), "{file}");
        validate(&p, &g.steps).unwrap_or_else(|e| panic!("{file}: {e}"));
        p.goal = Goal::never(p.schema.clone());
        let (g, c) = (bfs(&p, true), bfs(&p, false));
        assert_eq!((g.status, c.status), (Status::Unsolvable, Status::Unsolvable), "{file}");
        assert_eq!((g.stats.stored, c.stats.stored), (states, states), "{file}");
        assert_eq!(g.stats.generated, c.stats.generated, "{file}");
    }
}

#[test]
fn anonymous_elements_keep_the_search_on_csets() {
    // The kitchen has elements without names that a symmetry of its initial state exchanges;
    // fact sets would tell apart states that are one up to isomorphism.
    let p = problem("examples/kitchen/kitchen.cat", "serve");
    assert_eq!(ground::obstacle(&p), Some("the frame has interchangeable elements"));
    assert_eq!(bfs(&p, true).stats.ground_actions, None);
}
