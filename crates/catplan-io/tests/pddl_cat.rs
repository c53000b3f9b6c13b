//! `to_cat`: the `.cat` file written for an imported PDDL task reads back with
//! `catplan_lang::load_source` without diagnostics and plans the same optimal cost.

mod pddl_support;

use catplan_io::pddl::{load, to_cat};
use catplan_lang::{load_source, render_all, to_plan_problem};
use catplan_plan::{plan, Algorithm, HeuristicKind, Problem, SearchConfig};
use pddl_support::*;

fn read_back(text: &str) -> Problem {
    let loaded = load_source("imported.cat", text);
    assert!(loaded.diagnostics.is_empty(), "{}\n{text}", render_all(&loaded.sources, &loaded.diagnostics));
    assert_eq!(loaded.module.problems.len(), 1);
    to_plan_problem(&loaded.module, &loaded.module.problems[0]).unwrap()
}

#[test]
fn imported_files_read_back_and_plan_the_same_cost() {
    for (domain, problem, cost) in instances() {
        let (d, p) = texts(&domain, &problem);
        let task = load(&d, &p).unwrap();
        let text = to_cat(&task);
        let back = read_back(&text);
        assert_eq!(back.rules.len(), task.problem.rules.len());
        assert_eq!(back.init.size(), task.problem.init.size(), "{domain}/{problem}");
        let r = plan(&back, &SearchConfig::new(Algorithm::Astar, HeuristicKind::HMax)).unwrap();
        assert_eq!(r.cost, Some(cost as f64), "{domain}/{problem}:\n{text}");
        // The `.cat` plan names the same ground actions as the import's.
        let steps: Vec<String> = r.steps.iter().map(|s| s.rule.clone()).collect();
        assert!(steps.iter().all(|s| task.problem.rule_index(s).is_some()));
    }
}

#[test]
fn imported_file_shows_the_translation() {
    let (d, p) = texts("blocksworld", "p01-3blocks");
    let text = to_cat(&load(&d, &p).unwrap());
    for line in [
        "schema blocks {",
        "  unique on(on_1, on_2)",
        "  unique handempty(handempty_unit)",
        "instance initial : blocks {",
        "  b1, b2, b3 : Object",
        "rule pick_up : blocks {",
        "  delete {",
        "    f : ontable { ontable_1 = x }",
        "  nonmonic Object, holding, on, handempty, ontable, clear, Unit",
        "    g : on { on_1 = @b1, on_2 = @b2 }",
    ] {
        assert!(text.lines().any(|l| l == line), "missing `{line}` in\n{text}");
    }
}

#[test]
fn typed_files_with_constants_and_inequalities_read_back() {
    let d = "(define (domain d) (:requirements :typing :equality :negative-preconditions)
      (:types truck - vehicle vehicle place)
      (:constants depot - place)
      (:predicates (at ?v - vehicle ?p - place) (road ?a ?b - place) (closed ?p - place))
      (:action drive :parameters (?t - truck ?a ?b - place)
        :precondition (and (at ?t ?a) (road ?a ?b) (not (= ?a ?b)) (not (closed ?b)))
        :effect (and (at ?t ?b) (not (at ?t ?a))))
      (:action home :parameters (?t - truck ?a - place)
        :precondition (and (at ?t ?a) (road ?a depot)) :effect (and (at ?t depot) (not (at ?t ?a)))))";
    let p = "(define (problem q) (:domain d) (:objects t - truck x y z - place)
      (:init (at t x) (road x y) (road y z) (road z x) (road x x) (road y depot) (closed z))
      (:goal (and (at t depot))))";
    let task = load(d, p).unwrap();
    let text = to_cat(&task);
    let back = read_back(&text);
    let cfg = SearchConfig::new(Algorithm::Astar, HeuristicKind::HMax);
    let (a, b) = (plan(&task.problem, &cfg).unwrap(), plan(&back, &cfg).unwrap());
    assert_eq!(a.cost, Some(2.0));
    assert_eq!(a.cost, b.cost, "{text}");
}
