//! Negative conditions in the relaxed heuristics where rules create elements
//! (`tests/examples/tokens.cat`). The relaxation folds every token `spawn` creates into one,
//! so "this token is not marked" cannot be a negated fact there: once one token is marked the
//! fact would say every token is, h^max would call every state on the way to the goal a dead
//! end, and A* would search the unbounded space of tokens forever. The relaxation leaves such
//! conditions out; A* with h^max finds the optimal plan that breadth-first search finds. And
//! where negated facts would ground every move of a scaled kitchen, they are left out.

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

/// The kitchen with `loaves` loaves on counters (two slices each), a goal of three named loaves
/// on the stool, and `move` with or without "nothing on the loaf" (as `bench/kitchen_scale.py`).
fn big_kitchen(loaves: usize, forbid: bool) -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/kitchen/kitchen.cat");
    let text = std::fs::read_to_string(root).expect("the kitchen example");
    let schema = text.split("instance start").next().expect("the schema comes first");
    let mut out = vec![schema.to_string(), "instance big : Kitchen {\n  stool : Stool".into()];
    out.push("  stool.stool_is.name = \"stool\"".into());
    let counters = (loaves / 5).max(2);
    for c in 0..counters {
        out.push(format!("  c{c} : Countertop\n  c{c}.counter_is.name = \"counter {c}\""));
    }
    for l in 0..loaves {
        out.push(format!("  loaf{l} : BreadLoaf\n  loaf{l}.loaf_is.name = \"loaf {l}\""));
        out.push(format!("  on{l} : InOn {{ above = loaf{l}, below = c{} }}", l % counters));
        out.push(format!("  s{l}_0, s{l}_1 : BreadSlice {{ slice_of = loaf{l} }}"));
    }
    let nac = if forbid { "  forbid { x : InOn { below = loaf } }\n" } else { "" };
    out.push(format!(
        "}}\nrule move {{\n  keep {{ loaf : BreadLoaf; from, to : Thing }}\n  delete {{ r : InOn {{ above = loaf, below = from }} }}\n  add {{ r2 : InOn {{ above = loaf, below = to }} }}\n{nac}  cost 1\n}}"
    ));
    let goal: Vec<String> = (0..3).map(|g| format!("    r{g} : InOn {{ above = @loaf{g}, below = @stool }}")).collect();
    out.push(format!(
        "problem serve : Kitchen {{\n  init big\n  rules move\n  goal {{\n{}\n  }}\n}}\n",
        goal.join("\n")
    ));
    out.join("\n")
}

#[test]
fn negated_facts_that_would_ground_every_move_are_left_out() {
    // "Nothing on the loaf" as negated facts would make clearing any loaf relevant, and with it
    // every move of every loaf; the relaxation then keeps the goal-relevant moves only, exactly
    // those of the same kitchen without the condition.
    let size = |forbid: bool| {
        let loaded = catplan_lang::load_source("big.cat", big_kitchen(30, forbid));
        assert!(loaded.diagnostics.is_empty(), "{}", render_all(&loaded.sources, &loaded.diagnostics));
        let p = to_plan_problem(&loaded.module, loaded.module.problem("serve").expect("serve")).expect("plannable");
        let r = plan(&p, &SearchConfig::new(Algorithm::LazyGbfs, HeuristicKind::HFF)).expect("the search runs");
        assert_eq!(r.cost, Some(3.0));
        r.stats.relaxed_size.expect("a relaxed heuristic")
    };
    assert_eq!(size(true), size(false));
}
