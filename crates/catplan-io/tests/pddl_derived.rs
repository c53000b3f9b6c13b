//! Derived predicates (`:derived`): each rule of one is a derivation of a derived relation,
//! recomputed after every step (a stratified least fixpoint, Fast Downward's axiom semantics).
//! Hand-made tasks plan their hand-worked optimal costs, which Fast Downward's optimal search
//! finds too (when `CATPLAN_FAST_DOWNWARD` is set); VAL accepts every plan (when
//! `CATPLAN_VALIDATE` is set); the IPC sample's philosophers problems import and plan.

mod pddl_support;

use catplan_io::pddl::{load, PddlTask};
use catplan_plan::{plan, Algorithm, HeuristicKind, SearchConfig};
use pddl_support::*;
use std::path::{Path, PathBuf};

/// Power flows from sources along uncut wires (recursion, a negative base literal); a node
/// is dark where no power reaches it (negation of a lower stratum); `done` holds when every
/// bulb is lit (a `forall` whose negated body needs a negative literal: an auxiliary derived
/// predicate). Actions cut and mend wires, switch on powered bulbs and shade dark nodes.
const LIGHTS: &str = "(define (domain lights)
  (:requirements :typing :adl :derived-predicates)
  (:types node)
  (:predicates (wire ?a ?b - node) (cut ?a ?b - node) (source ?n - node) (bulb ?n - node)
    (lit ?n - node) (shaded ?n - node) (powered ?n - node) (dark ?n - node) (done))
  (:derived (powered ?n - node) (source ?n))
  (:derived (powered ?n - node)
    (exists (?m - node) (and (powered ?m) (wire ?m ?n) (not (cut ?m ?n)))))
  (:derived (dark ?n - node) (not (powered ?n)))
  (:derived (done) (forall (?n - node) (imply (bulb ?n) (lit ?n))))
  (:action mend :parameters (?a ?b - node) :precondition (cut ?a ?b) :effect (not (cut ?a ?b)))
  (:action snip :parameters (?a ?b - node)
    :precondition (and (wire ?a ?b) (not (cut ?a ?b))) :effect (cut ?a ?b))
  (:action switch-on :parameters (?n - node) :precondition (powered ?n) :effect (lit ?n))
  (:action shade :parameters (?n - node) :precondition (dark ?n) :effect (shaded ?n)))";

/// Wires s→a→b→c, the one from `a` to `b` cut; `x` has no wire; bulbs `b` and `c`.
fn lights(name: &str, goal: &str) -> String {
    format!(
        "(define (problem {name}) (:domain lights)
  (:objects s a b c x - node)
  (:init (source s) (wire s a) (wire a b) (wire b c) (cut a b) (bulb b) (bulb c))
  (:goal {goal}))"
    )
}

/// Hand-made tasks and their hand-worked optimal costs (`None`: unsolvable).
fn hand_made() -> Vec<(String, String, Option<f64>)> {
    vec![
        // mend a b; switch-on c; shade x (dark from the start).
        ("far".into(), lights("far", "(and (lit c) (shaded x))"), Some(3.0)),
        // mend a b; switch-on c; snip s a; shade a: `a` must go dark after `c` is lit.
        ("order".into(), lights("order", "(and (lit c) (shaded a))"), Some(4.0)),
        // mend a b; switch-on b; switch-on c.
        ("done".into(), lights("done", "(done)"), Some(3.0)),
        // A source is always powered, so never dark.
        ("source".into(), lights("source", "(shaded s)"), None),
    ]
}

fn run(task: &PddlTask, a: Algorithm, h: HeuristicKind, secs: u64) -> catplan_plan::SearchResult {
    run_on(task, a, h, true, secs)
}

#[test]
fn hand_made_optimal_costs_agree_with_fast_downward_and_val() {
    let (val, fd) = (validate_tool(), fast_downward_tool());
    for (name, p, optimal) in hand_made() {
        let task = load(LIGHTS, &p).unwrap_or_else(|e| panic!("{name}: {}", e.render("lights.pddl", LIGHTS)));
        let (dp, pp) = files(LIGHTS, &p);
        let configs = [
            (Algorithm::Astar, HeuristicKind::HMax),
            (Algorithm::Bfs, HeuristicKind::Blind),
            (Algorithm::Astar, HeuristicKind::Blind),
        ];
        assert_eq!(catplan_plan::ground::obstacle(&task.problem), None, "{name}: derived relations ground");
        optimal_on_both_forms(&task, &configs, optimal, (&dp, &pp), val.as_deref(), &name);
        // The satisficing default finds a plan where there is one.
        let r = run(&task, Algorithm::LazyGbfs, HeuristicKind::HFF, 60);
        assert_eq!(r.solved(), optimal.is_some(), "{name} lazy-gbfs/hff: {:?}", r.status);
        if r.solved() {
            check_plan(&task, &r, (&dp, &pp), val.as_deref(), &format!("{name} lazy-gbfs/hff"));
        }
        if let Some(fd) = &fd {
            let fd_cost = fd_search(fd, &dp, &pp).map(|plan| plan_cost(&plan) as f64);
            assert_eq!(fd_cost, optimal, "{name}: Fast Downward's optimal cost");
        }
    }
}

#[test]
fn derived_predicates_are_derived_relations_not_rules() {
    let task = load(LIGHTS, &lights("far", "(lit c)")).unwrap();
    let p = &task.problem;
    // Four actions are rules; the five derived rules (and the auxiliary one for `done`'s
    // `forall`) are derivations, in three strata at least: powered, dark / the auxiliary, done.
    let names: Vec<&str> = p.rules.iter().map(|r| task.action_of_rule(&r.name).unwrap()).collect();
    assert_eq!(names, ["mend", "snip", "switch-on", "shade"]);
    assert_eq!(p.derived.derivations().len(), 5);
    assert!(p.derived.strata().len() >= 2, "{:?}", p.derived.strata());
    // The initial state holds the fixpoint: s and a are powered; b, c, x are dark.
    let count = |name: &str| p.init.n_parts(p.schema.ob_by_name(name).unwrap());
    assert_eq!((count("powered"), count("dark")), (2, 3));
}

#[test]
fn an_action_may_not_change_a_derived_predicate() {
    let d = LIGHTS.replace("(:effect (lit ?n))", "(:effect (and (lit ?n) (dark ?n)))").replace(
        ":precondition (powered ?n) :effect (lit ?n)",
        ":precondition (powered ?n) :effect (and (lit ?n) (dark ?n))",
    );
    let e = load(&d, &lights("p", "(lit c)")).expect_err("refused");
    assert!(e.message.contains("action `switch-on` changes derived predicate `dark`"), "{e}");
    let d = LIGHTS.replace("(:derived (done)", "(:derived (undeclared)");
    let e = load(&d, &lights("p", "(lit c)")).expect_err("refused");
    assert!(e.message.contains("derived predicate `undeclared` is not declared"), "{e}");
}

#[test]
fn negation_through_recursion_is_refused() {
    let d =
        LIGHTS.replace("(:derived (dark ?n - node) (not (powered ?n)))", "(:derived (dark ?n - node) (not (dark ?n)))");
    let e = load(&d, &lights("p", "(lit c)")).expect_err("refused");
    assert!(e.message.contains("negation must be stratified"), "{e}");
}

fn ipc_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/benchmarks/ipc")
}

#[test]
fn philosophers_import_and_their_plans_are_val_valid() {
    // p01 only: the larger problems want a release build (coverage measured at 30 s each).
    let val = validate_tool();
    let dir = ipc_dir().join("philosophers");
    let (dp, pp) = (dir.join("domain.pddl"), dir.join("p01-phil2.pddl"));
    let (d, p) = (std::fs::read_to_string(&dp).unwrap(), std::fs::read_to_string(&pp).unwrap());
    let task = load(&d, &p).unwrap_or_else(|e| panic!("{}", e.render("domain.pddl", &d)));
    assert_eq!(catplan_plan::ground::obstacle(&task.problem), None);
    for ground in [true, false] {
        let r = run_on(&task, Algorithm::LazyGbfs, HeuristicKind::HFF, ground, 60);
        assert!(r.solved(), "ground={ground}: {:?}", r.status);
        check_plan(&task, &r, (&dp, &pp), val.as_deref(), &format!("p01 ground={ground}"));
    }
}

#[test]
fn the_cat_file_of_a_derived_task_plans_the_same_optimal_cost() {
    for (name, p, optimal) in hand_made() {
        let task = load(LIGHTS, &p).unwrap();
        let text = catplan_io::pddl::to_cat(&task);
        assert!(text.contains("  derived powered {"), "{name}:\n{text}");
        let loaded = catplan_lang::load_source("imported.cat", text.as_str());
        let shown = catplan_lang::render_all(&loaded.sources, &loaded.diagnostics);
        assert!(!catplan_lang::has_errors(&loaded.diagnostics), "{name}: {shown}\n{text}");
        let back = catplan_lang::to_plan_problem(&loaded.module, &loaded.module.problems[0]).unwrap();
        assert_eq!(back.derived.derivations().len(), task.problem.derived.derivations().len(), "{name}");
        let r = plan(&back, &SearchConfig::new(Algorithm::Astar, HeuristicKind::HMax)).unwrap();
        assert_eq!(r.cost, optimal, "{name}:\n{text}");
    }
}

#[test]
fn the_relaxation_counts_what_makes_a_derived_fact_go_away() {
    // `a` is dark only once the wire s→a is cut: hmax sees the cut through the negated
    // derivations of `powered a` (ignoring the condition would estimate 1).
    let task = load(LIGHTS, &lights("dark", "(shaded a)")).unwrap();
    let r = run(&task, Algorithm::Astar, HeuristicKind::HMax, 60);
    assert_eq!(r.cost, Some(2.0));
    assert_eq!(r.stats.initial_h, Some(2.0), "{:?}", r.stats);
}
