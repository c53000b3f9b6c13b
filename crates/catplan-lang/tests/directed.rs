//! Directed successors of the lazy search (search/directed.rs): a bread kitchen whose start
//! state has tens of thousands of moves plans by following its relaxed plans' actions, found
//! by binding, without enumerating every move of every state; the plan is valid and costs
//! what the same goal costs in a small kitchen.

use catplan_lang::{has_errors, load_source, render_all, to_plan_problem};
use catplan_plan::{plan, validate, Algorithm, HeuristicKind, Problem, SearchConfig, Status};

const RULES: &str = "
schema Kitchen {
  ob Thing, BreadLoaf, BreadSlice, Countertop, Stool, Board, InOn, Whole
  hom loaf_is : BreadLoaf -> Thing
  hom slice_of : BreadSlice -> BreadLoaf
  hom counter_is : Countertop -> Thing
  hom stool_is : Stool -> Thing
  hom board_is : Board -> Thing
  hom above, below : InOn -> Thing
  hom whole : Whole -> BreadLoaf
  unique InOn(above, below)
  unique Whole(whole)
}
rule move {
  keep   { loaf : BreadLoaf; from, to : Thing }
  delete { r : InOn { above = loaf, below = from } }
  add    { r2 : InOn { above = loaf, below = to } }
  forbid { x : InOn { below = loaf } }
}
rule slice {
  keep   { loaf : BreadLoaf; b : Board; on : InOn { above = loaf, below = b } }
  delete { w : Whole { whole = loaf } }
  add    { s1, s2 : BreadSlice { slice_of = loaf } }
}
";

/// `loaves` loaves on `counters` counters (odd ones already sliced); goal: loaves 0, 1 and 2
/// sliced and on the stool.
fn kitchen(loaves: usize, counters: usize) -> Problem {
    let mut src = format!("{RULES}instance big : Kitchen {{\n  stool : Stool\n  board : Board\n");
    for c in 0..counters {
        src += &format!("  c{c} : Countertop\n");
    }
    for l in 0..loaves {
        src += &format!(
            "  loaf{l} : BreadLoaf\n  on{l} : InOn {{ above = loaf{l}.loaf_is, below = c{}.counter_is }}\n",
            l % counters
        );
        src += &if l % 2 == 1 {
            format!("  s{l}_0, s{l}_1 : BreadSlice {{ slice_of = loaf{l} }}\n")
        } else {
            format!("  w{l} : Whole {{ whole = loaf{l} }}\n")
        };
    }
    src += "}\nproblem serve : Kitchen {\n  init big\n  named\n  rules move, slice\n  goal {\n";
    for g in 0..3 {
        src += &format!("    g{g} : InOn {{ above = @loaf{g}.loaf_is, below = @stool.stool_is }}\n");
        src += &format!("    sl{g} : BreadSlice {{ slice_of = @loaf{g} }}\n");
    }
    src += "  }\n}\n";
    let loaded = load_source("kitchen.cat", src.clone());
    assert!(!has_errors(&loaded.diagnostics), "{}", render_all(&loaded.sources, &loaded.diagnostics));
    to_plan_problem(&loaded.module, loaded.module.problem("serve").expect("the problem")).expect("a problem")
}

#[test]
fn a_kitchen_with_thousands_of_moves_plans_by_its_preferred_actions() {
    // The optimum, by A* with hmax on a small kitchen: slice loaves 0 and 2 on the board
    // (move there, slice, move to the stool: 3 each), move the sliced loaf 1 (1).
    let small = plan(&kitchen(3, 3), &SearchConfig::optimal()).expect("a search");
    assert_eq!((small.status, small.cost), (Status::Solved, Some(7.0)), "{:?}", small.stats);
    // 160 loaves and 40 counters: 160 x 201 moves from the start state.
    let big = kitchen(160, 40);
    let r = plan(&big, &SearchConfig::satisficing()).expect("a search");
    assert_eq!(r.status, Status::Solved, "{:?}", r.stats);
    validate(&big, &r.steps).expect("the plan replays to the goal");
    let cost = r.cost.expect("a cost");
    assert!((7.0..=10.5).contains(&cost), "cost {cost}");
    // Enumerating every state's moves would count more than 30,000 matches per expansion.
    assert!(r.stats.expanded >= 4, "{:?}", r.stats);
    assert!(r.stats.matches < 2_000, "{} matches in {} expansions", r.stats.matches, r.stats.expanded);
    // Without preferred operators nothing is directed: every expansion enumerates.
    let mut blind_to_preferred = SearchConfig::satisficing();
    blind_to_preferred.preferred_operators = false;
    blind_to_preferred.algorithm = Algorithm::LazyGbfs;
    blind_to_preferred.heuristic = HeuristicKind::HFF;
    blind_to_preferred.limits.max_states = Some(6);
    let full = plan(&big, &blind_to_preferred).expect("a search");
    assert!(full.stats.matches > 30_000, "{:?}", full.stats);
}
