//! Conditions of conditional effects in every form Fast Downward's translator accepts: `or`,
//! `imply`, `exists`, `forall`, negated `exists`, equality and inequality, a `when` inside a
//! `when` and a `forall` inside a `when` (PDDL.md, "Conditions of conditional effects").
//! Hand-made tasks plan their hand-worked optimal costs by breadth-first search and A* (on the
//! ground form where there is one, and on C-sets), which Fast Downward's optimal search finds
//! too (when `CATPLAN_FAST_DOWNWARD` is set); VAL accepts every plan (when `CATPLAN_VALIDATE`
//! is set); the `.cat` file `catplan import` writes checks and plans the same costs; the IPC
//! sample's assembly problems import and plan VAL-valid plans.

mod pddl_support;

use catplan_io::pddl::load;
use catplan_plan::{plan, Algorithm, HeuristicKind, SearchConfig};
use pddl_support::*;
use std::path::{Path, PathBuf};

/// One action per form of condition. `tick` marks an item done if it is red or blue (`or`);
/// `check` makes it ok if it is red or not big (`imply`); `light` makes `ready` if some item is
/// done (`exists`, a `forall` block) and `all-done` if every item is (`forall`, a derived
/// predicate); `ring` makes `calm` if no red item is not done (a negated `exists` with a
/// negative literal inside); `pair` says whether its two items are one (`=`, `(not (= ...))`);
/// `stamp` has a `forall` as a `when`'s effect; `wash` unpaints an item if another item is
/// blue (an `exists` with an inequality, deleting); `copy` makes an item blue if its red
/// source is blue (an `exists` with an equality); `mark` has (in)equalities of its
/// parameters inside a `forall` block's condition.
const FORMS: &str = "(define (domain forms)
  (:requirements :adl)
  (:types item)
  (:predicates (red ?x - item) (blue ?x - item) (big ?x - item) (seen ?x - item) (done ?x - item)
    (checked ?x - item) (ok ?x - item) (lit) (ready) (all-done) (calm) (rang)
    (self ?x - item) (linked ?x ?y - item) (huge ?x - item) (near ?x ?y - item) (stamped ?x - item)
    (tagged ?x ?y - item) (twin ?x - item))
  (:action paint :parameters (?x - item) :precondition (not (red ?x)) :effect (red ?x))
  (:action tick :parameters (?x - item) :precondition (not (seen ?x))
    :effect (and (seen ?x) (when (or (red ?x) (blue ?x)) (done ?x))))
  (:action check :parameters (?x - item) :precondition (not (checked ?x))
    :effect (and (checked ?x) (when (imply (big ?x) (red ?x)) (ok ?x))))
  (:action light :parameters () :precondition (not (lit))
    :effect (and (lit)
      (when (exists (?y - item) (done ?y)) (ready))
      (when (forall (?y - item) (done ?y)) (all-done))))
  (:action ring :parameters () :precondition (not (rang))
    :effect (and (rang) (when (not (exists (?y - item) (and (red ?y) (not (done ?y))))) (calm))))
  (:action pair :parameters (?x ?y - item) :precondition (and)
    :effect (and (when (= ?x ?y) (self ?x)) (when (not (= ?x ?y)) (linked ?x ?y))))
  (:action stamp :parameters (?x - item) :precondition (not (stamped ?x))
    :effect (and (stamped ?x)
      (when (and (red ?x) (big ?x)) (huge ?x))
      (when (red ?x) (forall (?y - item) (when (blue ?y) (near ?x ?y))))))
  (:action wash :parameters (?x - item) :precondition (red ?x)
    :effect (when (exists (?y - item) (and (blue ?y) (not (= ?y ?x)))) (not (red ?x))))
  (:action copy :parameters (?x ?z - item) :precondition (and (not (red ?x)) (red ?z))
    :effect (when (exists (?y - item) (and (= ?y ?z) (blue ?y))) (blue ?x)))
  (:action mark :parameters (?x ?z - item) :precondition (and)
    :effect (forall (?y - item) (and (when (and (blue ?y) (not (= ?x ?z))) (tagged ?x ?y))
                                      (when (and (blue ?y) (= ?x ?z)) (twin ?y))))))";

fn problem(name: &str, objects: &str, init: &str, goal: &str) -> String {
    format!("(define (problem t-{name}) (:domain forms) (:objects {objects} - item) (:init {init}) (:goal {goal}))")
}

/// Hand-made tasks and their hand-worked optimal costs (`None`: unsolvable).
fn hand_made() -> Vec<(&'static str, String, Option<f64>)> {
    vec![
        // `or`: tick b (blue), paint a and tick a.
        ("or", problem("or", "a b", "(blue b)", "(and (done a) (done b))"), Some(3.0)),
        // `imply`: check b (not big); a is big: paint it, check it.
        ("imply", problem("imply", "a b", "(big a)", "(and (ok a) (ok b))"), Some(3.0)),
        // `exists`: tick a (red, so done), then light.
        ("exists", problem("exists", "a b", "(red a)", "(ready)"), Some(2.0)),
        // `forall`: both items done before the one light: tick a, paint b, tick b, light.
        ("forall", problem("forall", "a b", "(red a)", "(all-done)"), Some(4.0)),
        // Lit too early: light once, with a not done, never makes `all-done`.
        ("forall-late", problem("forall-late", "a", "(red a) (lit)", "(all-done)"), None),
        // Negated `exists`: both red items done before ringing.
        ("not-exists", problem("not-exists", "a b", "(red a) (red b)", "(calm)"), Some(3.0)),
        // ... and with no red item, ringing is enough.
        ("not-exists-0", problem("not-exists-0", "a", "", "(and (calm) (rang))"), Some(1.0)),
        // `=` and `(not (= ...))`: pair a a, pair a b.
        ("equality", problem("equality", "a b", "", "(and (self a) (linked a b) (not (linked a a)))"), Some(2.0)),
        // A `forall` as a `when`'s effect: stamp a; paint b, stamp b.
        (
            "nested",
            problem("nested", "a b", "(red a) (big a) (blue b)", "(and (huge a) (near a b) (near b b))"),
            Some(3.0),
        ),
        // An `exists` with an inequality that deletes: another item is blue.
        ("wash", problem("wash", "a b", "(red a) (blue b)", "(not (red a))"), Some(1.0)),
        // ... and only a itself is blue: a stays red.
        ("wash-self", problem("wash-self", "a", "(red a) (blue a)", "(not (red a))"), None),
        // An `exists` with an equality: the source must be the blue one: paint b, copy a b.
        ("copy", problem("copy", "a b c", "(blue b) (red c)", "(blue a)"), Some(2.0)),
        // Inequality of parameters in a block: mark a b.
        ("mark-apart", problem("mark-apart", "a b", "(blue b)", "(tagged a b)"), Some(1.0)),
        // ... which needs a second item.
        ("mark-alone", problem("mark-alone", "a", "(blue a)", "(tagged a a)"), None),
        // Equality of parameters in a block: mark a a.
        ("mark-same", problem("mark-same", "a b", "(blue b)", "(twin b)"), Some(1.0)),
    ]
}

/// A `when` inside a `when` (Fast Downward reads it; VAL does not): a lamp lights where the
/// power is on and the lamp is plugged in.
const NESTED: &str = "(define (domain nested)
  (:requirements :adl)
  (:predicates (power) (plugged ?l) (lit ?l) (flipped ?l))
  (:action power-on :parameters () :precondition (not (power)) :effect (power))
  (:action plug :parameters (?l) :precondition (not (plugged ?l)) :effect (plugged ?l))
  (:action flip :parameters (?l) :precondition (not (flipped ?l))
    :effect (and (flipped ?l) (when (power) (when (plugged ?l) (lit ?l))))))";

#[test]
fn a_when_inside_a_when_conjoins_the_conditions() {
    let fd = fast_downward_tool();
    let p = |goal: &str, init: &str| {
        format!("(define (problem n) (:domain nested) (:objects a b) (:init {init}) (:goal {goal}))")
    };
    // power on, plug a, flip a; with b plugged but no power, flipping b lights nothing.
    for (prob, optimal) in [(p("(lit a)", ""), Some(3.0)), (p("(lit b)", "(plugged b) (flipped b)"), None)] {
        let task = load(NESTED, &prob).unwrap_or_else(|e| panic!("{}", e.render("nested.pddl", NESTED)));
        for ground in [true, false] {
            let r = run_on(&task, Algorithm::Bfs, HeuristicKind::Blind, ground, 60);
            assert_eq!(r.cost, optimal, "{prob} ground={ground}: {:?}", r.status);
            let (dp, pp) = files(NESTED, &prob);
            if optimal.is_some() {
                check_plan(&task, &r, (&dp, &pp), None, &prob);
            }
            if let Some(fd) = &fd {
                assert_eq!(fd_search(fd, &dp, &pp).map(|plan| plan_cost(&plan) as f64), optimal, "{prob}");
            }
        }
    }
}

#[test]
fn hand_made_optimal_costs_agree_with_fast_downward_and_val() {
    hand_made_costs_agree("forms.pddl", FORMS, hand_made());
}

#[test]
fn exists_in_a_condition_is_a_forall_block_and_forall_a_derived_predicate() {
    let task = load(FORMS, &problem("p", "a b", "(blue b)", "(ready)")).unwrap();
    let rules = |action: &str| -> Vec<&catplan_core::Rule> {
        task.problem.rules.iter().filter(|r| task.action_of_rule(&r.name) == Some(action)).collect()
    };
    // `light`: the `exists` condition is a block over `?y`; the `forall` one is the negated
    // auxiliary fact `light-forall-N` (two cases: it holds or it fails), not a block.
    let light = rules("light");
    assert_eq!(light.len(), 2, "{light:?}");
    assert!(light.iter().all(|r| r.blocks().len() == 1), "{light:?}");
    let schema = &task.problem.schema;
    let derived: Vec<&str> = task.problem.derived.derivations().iter().map(|d| schema.ob_name(d.ob())).collect();
    assert!(derived.iter().any(|n| n.starts_with("light_forall")), "{derived:?}");
    // `tick`: the `or` is two conditional effects with one literal each: 2 x 2 cases.
    assert_eq!(rules("tick").len(), 4);
    // `stamp`: the nested `when` conjoins its condition, the `forall` is a block.
    assert!(rules("stamp").iter().any(|r| r.blocks().len() == 1));
}

fn assembly() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/benchmarks/ipc/assembly")
}

#[test]
fn assembly_problems_import_and_plan_val_valid_plans() {
    let val = validate_tool();
    let dir = assembly();
    for n in ["01", "02", "03"] {
        let (dp, pp) = (dir.join("domain.pddl"), dir.join(format!("prob{n}.pddl")));
        let (d, p) = (std::fs::read_to_string(&dp).unwrap(), std::fs::read_to_string(&pp).unwrap());
        let task = load(&d, &p).unwrap_or_else(|e| panic!("assembly prob{n}: {}", e.render("domain.pddl", &d)));
        let r = run_on(&task, Algorithm::LazyGbfs, HeuristicKind::HFF, true, 120);
        assert!(r.solved(), "assembly prob{n}: {:?}", r.status);
        check_plan(&task, &r, (&dp, &pp), val.as_deref(), &format!("assembly prob{n}"));
    }
}

#[test]
fn the_cat_file_plans_the_same_optimal_costs() {
    // The `.cat` language keeps a block's generators apart from the rule's on a table the rule
    // is monic on, as `mark_2` is for `?x` and `?z` (PDDL.md, "`.cat` files"): its file lets
    // `?y` be neither, and says so in a comment.
    let approximate = ["mark-apart", "mark-alone"];
    for (name, p, optimal) in hand_made() {
        if approximate.contains(&name) {
            let text = catplan_io::pddl::to_cat(&load(FORMS, &p).unwrap());
            assert!(text.contains("# note: this block's generators are distinct from the rule's"), "{name}:\n{text}");
            continue;
        }
        let task = load(FORMS, &p).unwrap();
        let text = catplan_io::pddl::to_cat(&task);
        let loaded = catplan_lang::load_source("imported.cat", text.as_str());
        let shown = catplan_lang::render_all(&loaded.sources, &loaded.diagnostics);
        assert!(!catplan_lang::has_errors(&loaded.diagnostics), "{name}: {shown}\n{text}");
        let back = catplan_lang::to_plan_problem(&loaded.module, &loaded.module.problems[0]).unwrap();
        let r = plan(&back, &SearchConfig::new(Algorithm::Astar, HeuristicKind::HMax)).unwrap();
        assert_eq!(r.cost, optimal, "{name}:\n{text}");
    }
}

#[test]
fn an_equality_the_rule_cases_do_not_decide_is_refused_at_its_place() {
    // `?y` is `?x` and `?z`: whether `?x` and `?z` are one object is no case of the rule.
    let d = "(define (domain d) (:requirements :adl) (:predicates (p ?x))
  (:action a :parameters (?x ?z) :precondition (and)
    :effect (forall (?y) (when (and (= ?y ?x) (= ?y ?z)) (p ?y)))))";
    let e = load(d, "(define (problem q) (:domain d) (:objects o) (:init) (:goal (p o)))").expect_err("refused");
    assert!(e.message.contains("which the action's cases do not decide"), "{e}");
    assert_eq!(e.line, 2, "{e}");
}

#[test]
fn a_condition_with_too_many_disjuncts_is_refused() {
    let ors: String = (0..7).map(|_| "(or (p ?x) (q ?x))").collect::<Vec<_>>().join(" ");
    let d = format!(
        "(define (domain d) (:predicates (p ?x) (q ?x) (r ?x))\n  (:action a :parameters (?x) :precondition (and) :effect (when (and {ors}) (r ?x))))"
    );
    let p = "(define (problem q) (:domain d) (:objects a) (:init (p a)) (:goal (r a)))";
    let e = load(&d, p).expect_err("2^7 disjuncts");
    assert!(e.message.contains("a condition of a conditional effect of `a` has more than 64 disjuncts"), "{e}");
    assert_eq!(e.line, 2, "{e}");
}

/// Equality with a constant in a `when` condition: going home makes one safe, going anywhere
/// else unsafe.
const HOME: &str = "(define (domain home) (:requirements :adl)
  (:constants home)
  (:predicates (at ?x) (safe) (visited ?x))
  (:action go :parameters (?x ?y) :precondition (at ?x)
    :effect (and (not (at ?x)) (at ?y) (visited ?y)
      (when (= ?y home) (safe)) (when (not (= ?y home)) (not (safe))))))";

#[test]
fn equality_with_a_constant_splits_the_rule_cases() {
    let (val, fd) = (validate_tool(), fast_downward_tool());
    let p = |init: &str, goal: &str| {
        format!("(define (problem h) (:domain home) (:objects a b) (:init (at a) {init}) (:goal {goal}))")
    };
    // go a b, go b home; and from safety, any step away loses it: go a b.
    for (prob, optimal) in [(p("", "(and (visited b) (safe))"), 2.0), (p("(safe)", "(not (safe))"), 1.0)] {
        let task = load(HOME, &prob).unwrap_or_else(|e| panic!("{}", e.render("home.pddl", HOME)));
        let (dp, pp) = files(HOME, &prob);
        for ground in [true, false] {
            let r = run_on(&task, Algorithm::Bfs, HeuristicKind::Blind, ground, 60);
            assert_eq!(r.cost, Some(optimal), "{prob} ground={ground}: {:?}", r.status);
            check_plan(&task, &r, (&dp, &pp), val.as_deref(), &prob);
        }
        if let Some(fd) = &fd {
            assert_eq!(fd_search(fd, &dp, &pp).map(|plan| plan_cost(&plan) as f64), Some(optimal), "{prob}");
        }
    }
}
