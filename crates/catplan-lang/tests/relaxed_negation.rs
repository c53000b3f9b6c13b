//! Negative conditions in the relaxed heuristics where rules create elements
//! (`tests/examples/tokens.cat`). The relaxation folds every token `spawn` creates into one,
//! so "this token is not marked" cannot be a negated fact there: once one token is marked the
//! fact would say every token is, h^max would call every state on the way to the goal a dead
//! end, and A* would search the unbounded space of tokens forever. The relaxation leaves such
//! conditions out; A* with h^max finds the optimal plan that breadth-first search finds.

use catplan_lang::{load, render_all, to_plan_problem};
use catplan_plan::{plan, Algorithm, HeuristicKind, SearchConfig};
use std::path::Path;

#[test]
fn a_negative_condition_on_created_elements_stays_out_of_the_relaxation() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/examples/tokens.cat");
    let loaded = load(&path).expect("readable example");
    assert!(loaded.diagnostics.is_empty(), "{}", render_all(&loaded.sources, &loaded.diagnostics));
    let decl = loaded.module.problem("finished").expect("the problem");
    let p = to_plan_problem(&loaded.module, decl).expect("a plannable problem");
    let mut costs = Vec::new();
    for (a, h) in [(Algorithm::Bfs, HeuristicKind::Blind), (Algorithm::Astar, HeuristicKind::HMax)] {
        let mut c = SearchConfig::new(a, h);
        c.limits.max_states = Some(10_000);
        let r = plan(&p, &c).expect("the search runs");
        assert_eq!(r.stats.dead_ends, 0, "{a:?}/{h:?}: no state on the way is a dead end");
        costs.push(r.cost);
    }
    // spawn, mark it, spawn another, finish with the unmarked one.
    assert_eq!(costs, [Some(4.0), Some(4.0)]);
}
