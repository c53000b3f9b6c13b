//! Rule costs that read the match (`cost ?d`): hand-worked optimal costs on both state spaces
//! (the ground form and C-sets) under every optimal search, plan costs that validation agrees
//! with, a negative cost that makes a match not applicable, a cost over a value that rules
//! change (no ground form; the relaxation uses the lower bound), and the diagnostics.

use catplan_lang::{has_errors, load_source, render_all, to_plan_problem};
use catplan_plan::{ground, plan, validate, Algorithm, HeuristicKind, Problem, SearchConfig, Status};

const SCHEMA: &str = "schema Roads {
  ob Robot, City, Road, At
  hom from, to : Road -> City
  hom who : At -> Robot
  hom place : At -> City
  attrtype Len = Int
  attr length : Road -> Len
  attr battery : Robot -> Len
  unique At(who, place)
}
";

/// Roads `from to length`: a→b→c→d→e costs 1+1+1+2 = 5; a→d→e 12; a→e 20.
const ROADS: &[(&str, &str, i64)] =
    &[("a", "d", 10), ("a", "b", 1), ("b", "c", 1), ("c", "d", 1), ("d", "e", 2), ("a", "e", 20)];

/// A robot in `a` with `battery` charge, the roads, and `rule` driving it to `e`.
fn source(roads: &[(&str, &str, i64)], battery: i64, rule: &str) -> String {
    let mut s = String::from(SCHEMA);
    s += &format!("instance start : Roads {{\n  bot : Robot {{ battery = {battery} }}\n  a, b, c, d, e : City\n");
    for (k, (x, y, l)) in roads.iter().enumerate() {
        s += &format!("  r{k} : Road {{ from = {x}, to = {y}, length = {l} }}\n");
    }
    s += "  at : At { who = bot, place = a }\n}\n";
    s += rule;
    s += "problem go : Roads {\n  init start\n  rules drive\n  goal { q : At { who = @bot, place = @e } }\n}\n";
    s
}

const DRIVE: &str = "rule drive : Roads {
  keep   { r : Robot; x, y : City; road : Road { from = x, to = y, length = ?d } }
  delete { p : At { who = r, place = x } }
  add    { q : At { who = r, place = y } }
  cost ?d
}
";

fn problem_of(src: &str) -> Problem {
    let loaded = load_source("roads.cat", src.to_string());
    assert!(!has_errors(&loaded.diagnostics), "{src}\n{}", render_all(&loaded.sources, &loaded.diagnostics));
    let decl = loaded.module.problem("go").expect("the problem");
    to_plan_problem(&loaded.module, decl).unwrap_or_else(|e| panic!("{src}\n{e}"))
}

/// Runs a search; the plan validates and validation reports the same cost.
fn solve(p: &Problem, a: Algorithm, h: HeuristicKind, ground: bool) -> f64 {
    let c = SearchConfig { ground, ..SearchConfig::new(a, h) };
    let r = plan(p, &c).expect("the search runs");
    assert_eq!(r.status, Status::Solved, "{a:?} {h:?} ground={ground}");
    assert_eq!(r.stats.ground_actions.is_some(), ground, "{a:?} {h:?}: the state space asked for");
    let cost = r.cost.expect("a plan has a cost");
    let v = validate(p, &r.steps).unwrap_or_else(|e| panic!("{a:?} {h:?}: {e}"));
    assert_eq!(v.plan.cost, cost, "{a:?} {h:?} ground={ground}: validation's cost");
    cost
}

const OPTIMAL: &[(Algorithm, HeuristicKind)] = &[
    (Algorithm::Ucs, HeuristicKind::Blind),
    (Algorithm::Astar, HeuristicKind::Blind),
    (Algorithm::Astar, HeuristicKind::HMax),
];

#[test]
fn the_cheapest_route_by_road_length_on_both_state_spaces() {
    let p = problem_of(&source(ROADS, 0, DRIVE));
    assert_eq!(ground::obstacle(&p), None, "the lengths never change: a ground form");
    for &(a, h) in OPTIMAL {
        for g in [true, false] {
            assert_eq!(solve(&p, a, h, g), 5.0, "{a:?} {h:?} ground={g}");
        }
    }
    // The relaxation costs each road by its length: on a chain of roads hmax is the route's cost.
    for g in [true, false] {
        let c = SearchConfig { ground: g, ..SearchConfig::new(Algorithm::Astar, HeuristicKind::HMax) };
        assert_eq!(plan(&p, &c).unwrap().stats.initial_h, Some(5.0), "ground={g}");
    }
    // Satisficing searches: whatever route they take, its cost is the sum of its lengths.
    for (a, h) in [(Algorithm::LazyGbfs, HeuristicKind::HFF), (Algorithm::Gbfs, HeuristicKind::HAdd)] {
        for g in [true, false] {
            let c = solve(&p, a, h, g);
            assert!([5.0, 12.0, 20.0, 13.0].contains(&c), "{a:?}: {c}");
        }
    }
}

#[test]
fn a_constant_cost_would_take_the_direct_road() {
    // The same problem with `cost 1`: one step (a→e) is cheapest, so the test above tells
    // the two apart.
    let p = problem_of(&source(ROADS, 0, &DRIVE.replace("cost ?d", "cost 1")));
    assert_eq!(solve(&p, Algorithm::Astar, HeuristicKind::HMax, true), 1.0);
}

#[test]
fn a_negative_cost_makes_the_match_not_applicable() {
    // A road of length -1 straight to `e`: taking it would cost -1. It is never taken.
    let mut roads = ROADS.to_vec();
    roads.push(("a", "e", -1));
    let p = problem_of(&source(&roads, 0, DRIVE));
    for &(a, h) in OPTIMAL {
        for g in [true, false] {
            assert_eq!(solve(&p, a, h, g), 5.0, "{a:?} {h:?} ground={g}");
        }
    }
    let rule = &p.rules[0];
    let rej = rule.compile().rejections(&p.init);
    assert_eq!(rej.cost, 1, "{rej:?}");
    let why = rej.examples.iter().find(|v| matches!(v, catplan_core::Violation::Cost { .. })).expect("an example");
    assert!(why.describe_in(rule, &p.init).contains("the cost is -1"), "{}", why.describe_in(rule, &p.init));
}

/// Each drive uses a unit of charge, and costs the road's length plus the charge it starts
/// with: from battery 3, a→b→c→d costs (1+3)+(1+2)+(1+1) = 9, a→d costs 5+3 = 8.
const DRAIN: &str = "rule drive : Roads {
  keep   { r : Robot { battery = ?b }; x, y : City; road : Road { from = x, to = y, length = ?d } }
  delete { p : At { who = r, place = x } }
  add    { q : At { who = r, place = y } }
  where ?b >= 1
  set r.battery = ?b - 1
  cost ?d + ?b
}
";

#[test]
fn a_cost_over_a_changing_value() {
    let roads = [("a", "b", 1), ("b", "c", 1), ("c", "d", 1), ("a", "d", 5), ("d", "e", 0)];
    let p = problem_of(&source(&roads, 4, DRAIN));
    // (via b, c: 5+4+3+1 = 13 to d, plus 0+1; direct: 9 to d, plus 0+3 = 12.)
    assert!(ground::obstacle(&p).is_some_and(|why| why.contains("cost")), "{:?}", ground::obstacle(&p));
    for &(a, h) in OPTIMAL {
        assert_eq!(solve(&p, a, h, false), 12.0, "{a:?} {h:?}");
    }
}

fn codes_of(src: &str) -> Vec<String> {
    let loaded = load_source("roads.cat", src.to_string());
    loaded.diagnostics.iter().filter(|d| d.is_error()).map(|d| d.code.to_string()).collect()
}

#[test]
fn cost_diagnostics() {
    let with = |cost: &str| source(ROADS, 0, &DRIVE.replace("cost ?d", cost));
    assert!(codes_of(&with("cost ?d")).is_empty());
    assert_eq!(codes_of(&with("cost ?e")), ["E0209"], "unbound");
    assert_eq!(codes_of(&with("cost \"far\"")), ["E0221"], "not a number");
    assert_eq!(codes_of(&with("cost 1 - 2")), ["E0235"], "negative");
    assert_eq!(codes_of(&with("cost 2 * 3")), Vec::<String>::new(), "a constant");
    let p = problem_of(&with("cost 2 * 3"));
    assert!(p.rules[0].has_fixed_cost() && p.rules[0].cost == 6.0);
}
