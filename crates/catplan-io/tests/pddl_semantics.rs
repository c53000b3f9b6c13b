//! The PDDL translation: its structure (types, unique relations, rule sides), and that the
//! rules behave exactly as STRIPS says where DPO rewriting could differ (coinciding
//! parameters, adding a present fact, deleting and adding one fact, deleting a fact that is
//! not a precondition, deleting one fact twice), plus typing, `either`, constants, equality,
//! action costs, negative goals, and the errors for what is not supported.

mod pddl_support;

use catplan_io::pddl::{load, load_with, LoadOptions, PddlErrorKind, PddlFile, PddlTask};
use catplan_plan::{plan, validate, Algorithm, HeuristicKind, SearchConfig};
use pddl_support::applicable;

fn solve(task: &PddlTask) -> catplan_plan::SearchResult {
    plan(&task.problem, &SearchConfig::new(Algorithm::Astar, HeuristicKind::Blind)).expect("search runs")
}

/// The facts of a predicate in a state (number of parts of its relation object).
fn n_facts(task: &PddlTask, x: &catplan_core::CSet, pred: &str) -> u32 {
    x.n_parts(task.problem.schema.ob_by_name(pred).unwrap_or_else(|| panic!("no relation {pred}")))
}

/// The state after applying the first applicable step whose IPC line is `line`.
fn after(task: &PddlTask, line: &str) -> catplan_core::CSet {
    let steps = task.steps_from_ipc(line).unwrap_or_else(|e| panic!("{e}"));
    let (_, states) = catplan_plan::replay(&task.problem, &steps).unwrap();
    states.last().unwrap().clone()
}

const BLOCKS: &str = "(define (domain blocks) (:requirements :strips)
  (:predicates (on ?x ?y) (ontable ?x) (clear ?x) (handempty) (holding ?x))
  (:action pick-up :parameters (?x)
    :precondition (and (clear ?x) (ontable ?x) (handempty))
    :effect (and (not (ontable ?x)) (not (clear ?x)) (not (handempty)) (holding ?x))))";

#[test]
fn types_are_object_types_and_predicates_unique_relations() {
    let d = "(define (domain d) (:requirements :typing)
      (:types truck plane - vehicle vehicle place)
      (:predicates (at ?v - vehicle ?p - place) (unused ?p - place))
      (:action drive :parameters (?t - truck ?a ?b - place)
        :precondition (at ?t ?a) :effect (and (at ?t ?b) (not (at ?t ?a)))))";
    let p = "(define (problem q) (:domain d) (:objects t - truck x y - place) (:init (at t x)) (:goal (at t y)))";
    let task = load(d, p).unwrap();
    let s = &task.problem.schema;
    let names: Vec<&str> = s.obs().map(|o| s.ob_name(o)).collect();
    // Used types (truck for the parameter, vehicle and place for the legs); `plane`, `object`
    // and the unused predicate make no structure.
    assert_eq!(names, ["Truck", "Vehicle", "Place", "at"]);
    let isa = s.hom(s.hom_by_name("truck_is_vehicle").unwrap());
    assert_eq!((s.ob_name(isa.dom), s.ob_name(isa.codom)), ("Truck", "Vehicle"));
    let at = s.ob_by_name("at").unwrap();
    assert_eq!(s.uniques().len(), 1);
    assert_eq!(s.uniques()[0].ob, at);
    assert_eq!(s.uniques()[0].homs, vec![s.hom_by_name("at_1").unwrap(), s.hom_by_name("at_2").unwrap()]);
    // One element per object and kept type; facts are elements of the relation.
    let x = &task.problem.init;
    assert_eq!(x.n_parts(s.ob_by_name("Truck").unwrap()), 1);
    assert_eq!(x.n_parts(s.ob_by_name("Vehicle").unwrap()), 1);
    assert_eq!(x.n_parts(at), 1);
    // The rule: glue = parameters and kept facts; the deleted fact only in I, the added in O.
    let r = &task.problem.rules[0];
    assert_eq!((r.lhs().n_parts(at), r.glue().n_parts(at), r.rhs().n_parts(at)), (1, 0, 1));
    assert_eq!(r.glue().n_parts(s.ob_by_name("Place").unwrap()), 2);
    assert_eq!(solve(&task).cost, Some(1.0));
}

#[test]
fn parameters_may_coincide_unless_an_inequality_says_otherwise() {
    let d = |neq: &str| {
        format!(
            "(define (domain d) (:requirements :typing :equality)
              (:types room) (:predicates (at ?r - room))
              (:action move :parameters (?a ?b - room)
                :precondition (and (at ?a) {neq}) :effect (and (at ?b) (not (at ?a)))))"
        )
    };
    let p = "(define (problem q) (:domain d) (:objects r1 r2 - room) (:init (at r1)) (:goal (at r2)))";
    let loose = load(&d(""), p).unwrap();
    assert_eq!(applicable(&loose), ["(move r1 r1)", "(move r1 r2)"]);
    // Moving from a room to itself deletes and adds `(at r1)`: STRIPS keeps it.
    let x = after(&loose, "(move r1 r1)");
    assert_eq!(n_facts(&loose, &x, "at"), 1);
    let strict = load(&d("(not (= ?a ?b))"), p).unwrap();
    assert_eq!(applicable(&strict), ["(move r1 r2)"]);
}

#[test]
fn adding_a_present_fact_changes_nothing_and_delete_then_add_keeps_it() {
    let d = "(define (domain d) (:predicates (p ?x) (q ?x) (r ?x))
      (:action touch :parameters (?x) :precondition (p ?x) :effect (and (q ?x) (not (r ?x)) (r ?x))))";
    let p = "(define (problem q) (:domain d) (:objects a) (:init (p a) (q a) (r a)) (:goal (q a)))";
    let task = load(d, p).unwrap();
    // Delete-then-add of `(r ?x)` is no change at all, so `r` is left out of the rule.
    let rule = &task.problem.rules[0];
    let qob = task.problem.schema.ob_by_name("q").unwrap();
    assert_eq!(rule.rhs().n_parts(qob), 1);
    let x = after(&task, "(touch a)");
    assert_eq!((n_facts(&task, &x, "p"), n_facts(&task, &x, "q"), n_facts(&task, &x, "r")), (1, 1, 1));
}

#[test]
fn deleting_a_fact_that_is_not_a_precondition_works_whether_or_not_it_holds() {
    let d = "(define (domain d) (:predicates (p ?x) (flag ?x) (done ?x))
      (:action go :parameters (?x) :precondition (p ?x) :effect (and (done ?x) (not (flag ?x)))))";
    let p =
        "(define (problem q) (:domain d) (:objects a b) (:init (p a) (p b) (flag a)) (:goal (and (done a) (done b))))";
    let task = load(d, p).unwrap();
    assert_eq!(task.problem.rules.len(), 2, "one rule with `flag` present and deleted, one with it absent");
    assert_eq!(applicable(&task), ["(go a)", "(go b)"]);
    let x = after(&task, "(go a)");
    assert_eq!(n_facts(&task, &x, "flag"), 0);
    let r = solve(&task);
    assert_eq!(r.cost, Some(2.0));
    validate(&task.problem, &r.steps).unwrap();
}

#[test]
fn two_deleted_preconditions_that_coincide_delete_one_fact() {
    // `(swap ?x ?y)` with ?x = ?y matches both preconditions to the one fact `(p a)`: STRIPS
    // applies it and deletes `(p a)`; DPO needs the rule with ?x and ?y merged.
    let d = "(define (domain d) (:predicates (p ?x) (q ?x))
      (:action swap :parameters (?x ?y) :precondition (and (p ?x) (p ?y))
        :effect (and (not (p ?x)) (not (p ?y)) (q ?x) (q ?y))))";
    let p = "(define (problem q) (:domain d) (:objects a b) (:init (p a)) (:goal (q a)))";
    let task = load(d, p).unwrap();
    assert_eq!(applicable(&task), ["(swap a a)"]);
    let x = after(&task, "(swap a a)");
    assert_eq!((n_facts(&task, &x, "p"), n_facts(&task, &x, "q")), (0, 1));
    assert_eq!(solve(&task).cost, Some(1.0));
}

#[test]
fn negative_preconditions_are_negative_conditions() {
    let d = "(define (domain d) (:requirements :negative-preconditions) (:predicates (on ?x) (broken ?x))
      (:action switch-on :parameters (?x) :precondition (and (not (on ?x)) (not (broken ?x))) :effect (on ?x)))";
    let p = "(define (problem q) (:domain d) (:objects a b c) (:init (on a) (broken b)) (:goal (on c)))";
    let task = load(d, p).unwrap();
    assert_eq!(task.problem.rules[0].nacs().len(), 2);
    assert_eq!(applicable(&task), ["(switch-on c)"]);
}

#[test]
fn nullary_predicates_have_set_semantics() {
    let d = "(define (domain d) (:predicates (ready) (p ?x))
      (:action prime :parameters (?x) :precondition (p ?x) :effect (ready)))";
    let p = "(define (problem q) (:domain d) (:objects a) (:init (p a) (ready)) (:goal (ready)))";
    let task = load(d, p).unwrap();
    let x = after(&task, "(prime a)");
    assert_eq!(n_facts(&task, &x, "ready"), 1);
    x.validate().unwrap();
}

#[test]
fn either_types_constants_and_equality() {
    let d = "(define (domain d) (:requirements :typing :equality)
      (:types box ball - thing place)
      (:constants home - place)
      (:predicates (at ?t - thing ?p - place) (stored ?t - (either box ball)))
      (:action store :parameters (?t - (either box ball) ?p - place)
        :precondition (and (at ?t ?p) (= ?p home)) :effect (stored ?t)))";
    let p = "(define (problem q) (:domain d) (:objects b - box c - ball away - place)
      (:init (at b home) (at c away)) (:goal (stored b)))";
    let task = load(d, p).unwrap();
    // One rule per type of the `either` parameter; `?p` is the constant `home`.
    assert_eq!(task.problem.rules.len(), 2);
    assert_eq!(applicable(&task), ["(store b home)"]);
    let r = solve(&task);
    assert_eq!(task.ipc_plan(&r.steps), "(store b home)\n; cost = 1 (unit cost)\n");
}

#[test]
fn action_costs_become_rule_costs() {
    let d = "(define (domain d) (:requirements :action-costs) (:predicates (p) (q))
      (:functions (total-cost) - number)
      (:action cheap :parameters () :precondition (p) :effect (and (q) (increase (total-cost) 5)))
      (:action first :parameters () :effect (and (p) (increase (total-cost) 2))))";
    let p = "(define (problem q) (:domain d) (:init (= (total-cost) 0)) (:goal (q)) (:metric minimize (total-cost)))";
    let task = load(d, p).unwrap();
    assert!(task.has_action_costs());
    let r = solve(&task);
    assert_eq!(r.cost, Some(7.0));
    assert_eq!(task.ipc_plan(&r.steps), "(first)\n(cheap)\n; cost = 7 (general cost)\n");
}

#[test]
fn negative_goals_are_forbidden_extensions() {
    let p = "(define (problem q) (:domain blocks) (:objects a b)
      (:init (ontable a) (clear a) (ontable b) (clear b) (handempty)) (:goal (and (holding a) (not (ontable b)))))";
    let task = load(BLOCKS, p).unwrap();
    // Holding `a` alone is not enough; `b` cannot leave the table while the hand is full.
    let r = solve(&task);
    assert_eq!(r.status, catplan_plan::Status::Unsolvable);
    let p2 = p.replace("(not (ontable b))", "(not (ontable a))");
    assert_eq!(solve(&load(BLOCKS, &p2).unwrap()).cost, Some(1.0));
}

#[test]
fn states_are_identified_by_object_names_by_default() {
    let p = "(define (problem q) (:domain blocks) (:objects a b)
      (:init (ontable a) (clear a) (ontable b) (clear b) (handempty)) (:goal (holding a)))";
    let named = load(BLOCKS, p).unwrap();
    let symmetric = load_with(BLOCKS, p, &LoadOptions { identify_objects: false }).unwrap();
    assert!(named.problem.named_elements && !symmetric.problem.named_elements);
    assert_eq!(named.problem.identifying_labels().len(), 2);
    assert_eq!(symmetric.problem.identifying_labels().len(), 1);
    assert_eq!(solve(&named).cost, solve(&symmetric).cost);
}

fn err(d: &str, p: &str) -> catplan_io::pddl::PddlError {
    load(d, p).expect_err("should be refused")
}

const P0: &str = "(define (problem q) (:domain d) (:objects a) (:init) (:goal (and)))";

// Derived predicates, and universal conditions that nest negations (auxiliary derived
// predicates), import: see `pddl_derived.rs` and `pddl_exists.rs`; so do nested `when`s,
// `forall` inside `when` and quantified conditions of `when`: see `pddl_when.rs`.
#[test]
fn unsupported_constructs_are_refused_at_their_place() {
    let cases = [
        ("(:action a :parameters (?x) :precondition (not (and (p ?x) (= ?x ?x))) :effect (q ?x))", "equalities inside a negated `and` or `exists`", (3, 62)),
        ("(:action a :parameters (?x) :effect (increase (fuel) 1))", "numeric effects (numeric fluents)", (3, 39)),
        ("(:action a :parameters (?x) :precondition (> (fuel) 1) :effect (q ?x))", "numeric conditions (numeric fluents)", (3, 45)),
        ("(:durative-action a :parameters (?x) :duration (= ?duration 1) :condition (at start (p ?x)) :effect (at end (q ?x)))", "durative actions (`:durative-action`)", (3, 3)),
    ];
    for (action, what, (line, col)) in cases {
        let d = format!("(define (domain d)\n  (:predicates (p ?x) (q ?x)) (:functions (fuel))\n  {action})");
        let e = err(&d, P0);
        assert_eq!(e.kind, PddlErrorKind::Unsupported, "{e}");
        assert_eq!(e.file, PddlFile::Domain);
        assert!(e.message.starts_with(&format!("{what} are not supported")), "{e}");
        assert_eq!((e.line, e.column), (line, col), "{what}: {e}");
        let text = e.render("d.pddl", &d);
        assert!(text.starts_with(&format!("d.pddl:{line}:{col}: {what}")), "{text}");
        assert!(text.lines().nth(2).unwrap().trim_start().starts_with('^'), "{text}");
    }
}

#[test]
fn mistakes_are_reported_at_their_place() {
    let d = "(define (domain d) (:requirements :typing)\n  (:types t)\n  (:predicates (p ?x - t))\n  (:action a :parameters (?x) :precondition (p ?x) :effect (p ?x)))";
    let e = err(d, P0);
    assert_eq!((e.kind, e.line, e.column), (PddlErrorKind::Type, 4, 48), "{e}");
    assert!(e.message.contains("`?x` has type `object`, but argument 1 of `p` must be of type `t`"), "{e}");
    let d2 =
        "(define (domain d) (:predicates (p ?x))\n (:action a :parameters (?x) :precondition (r ?x) :effect (p ?x)))";
    let e = err(d2, P0);
    assert_eq!((e.kind, e.line, e.column), (PddlErrorKind::Undeclared, 2, 45), "{e}");
    let e = err(d2.replace("(r ?x)", "(p ?x ?x)").as_str(), P0);
    assert_eq!(e.kind, PddlErrorKind::Type);
    assert!(e.message.contains("takes 1 argument, given 2"), "{e}");
    let p = "(define (problem q) (:domain d)\n  (:objects a) (:init (p b)) (:goal (and)))";
    let e = err(&d2.replace("(r ?x)", "(p ?x)"), p);
    assert_eq!((e.file, e.line, e.column), (PddlFile::Problem, 2, 26), "{e}");
    let e = err("(define (domain d) (:predicates (p ?x)", P0);
    assert_eq!(e.kind, PddlErrorKind::Syntax);
    assert!(e.render("d.pddl", "(define (domain d) (:predicates (p ?x)").starts_with("d.pddl:1:"));
}

#[test]
fn taskography_makes_no_needless_structure_and_solves() {
    let base = concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/benchmarks/taskography/taskographyv2tiny1");
    let (Ok(d), Ok(p)) = (
        std::fs::read_to_string(format!("{base}/domain.pddl")),
        std::fs::read_to_string(format!("{base}/problem0.pddl")),
    ) else {
        eprintln!("*** NOTE: the Taskography benchmark is not at {base}: not checked ***");
        return;
    };
    let task = load(&d, &p).unwrap();
    let s = &task.problem.schema;
    // Six types (no `object`: nothing uses it) and the 16 predicates (12 binary, 4 unary);
    // no is-a morphisms.
    assert_eq!(s.n_obs(), 6 + 16);
    assert_eq!(s.homs().len(), 2 * 12 + 4);
    // Each object is one element; each fact one element.
    let n_objects: u32 = s.obs().take(6).map(|o| task.problem.init.n_parts(o)).sum();
    let n_facts: u32 = s.obs().skip(6).map(|o| task.problem.init.n_parts(o)).sum();
    assert_eq!(n_objects as usize + n_facts as usize, task.problem.init.size());
    // Ten actions; four delete an atom they do not require (`(inanyreceptacle ?i)`,
    // `(holdsany ?a)`), so each has a rule for the atom present and one for it absent.
    assert_eq!(task.problem.rules.len(), 14);
    let mut c = SearchConfig::new(Algorithm::LazyGbfs, HeuristicKind::HFF);
    c.limits.max_time = Some(std::time::Duration::from_secs(120));
    let r = plan(&task.problem, &c).unwrap();
    assert!(r.solved());
    validate(&task.problem, &r.steps).unwrap();
}

#[test]
fn validation_checks_negative_conditions_where_parameters_coincide() {
    // `(not (p ?x ?y))` with `(p a a)`: binding both parameters to `a` is not applicable, and
    // the validator must see that (its negative conditions match as freely as the planner's).
    let d = "(define (domain d) (:requirements :strips :negative-preconditions) (:predicates (p ?x ?y) (done))
      (:action act :parameters (?x ?y) :precondition (not (p ?x ?y)) :effect (done)))";
    let p = "(define (problem q) (:domain d) (:objects a) (:init (p a a)) (:goal (done)))";
    let task = load(d, p).unwrap();
    assert_eq!(solve(&task).status, catplan_plan::Status::Unsolvable);
    for rule in &task.problem.rules {
        let names: Vec<String> = rule
            .lhs()
            .schema()
            .obs()
            .flat_map(|o| rule.lhs().parts(o).filter_map(move |x| rule.lhs().label(o, x).map(String::from)))
            .collect();
        let args: Vec<String> = names.iter().map(|n| format!("{n}=a")).collect();
        let steps = catplan_plan::parse_plan(&format!("{}({})", rule.name, args.join(", "))).unwrap();
        assert!(catplan_plan::validate(&task.problem, &steps).is_err(), "rule {} accepted", rule.name);
    }
}
