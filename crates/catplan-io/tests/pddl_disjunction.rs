//! `or`, `imply` and `forall` in preconditions and goals: an action with a disjunctive
//! precondition is one rule per disjunct, its plan steps named by the action; a `forall` is a
//! negative condition. Hand-made tasks plan their hand-worked optimal costs, which Fast
//! Downward's optimal search finds too (when `CATPLAN_FAST_DOWNWARD` is set); VAL accepts every
//! plan (when `CATPLAN_VALIDATE` is set); the IPC sample's pathways problems import and their
//! plans are VAL-valid; what stays out is refused with its place.

mod pddl_support;

use catplan_io::pddl::load;
use catplan_plan::{plan, Algorithm, HeuristicKind, SearchConfig};
use pddl_support::*;
use std::path::{Path, PathBuf};

/// Doors: a locked door opens with a key one holds (`or` with an `exists`); a room with an
/// alarm may be entered once disarmed (`imply`); nobody walks carrying a heavy key (`forall`).
const DOORS: &str = "(define (domain doors)
  (:requirements :typing :adl)
  (:types room key)
  (:predicates (at ?r - room) (link ?a ?b - room) (locked ?r - room) (opens ?k - key ?r - room)
    (key-in ?k - key ?r - room) (has ?k - key) (heavy ?k - key) (alarm ?r - room) (disarmed ?r - room))
  (:action move
    :parameters (?a ?b - room)
    :precondition (and (at ?a) (link ?a ?b)
      (or (not (locked ?b)) (exists (?k - key) (and (has ?k) (opens ?k ?b))))
      (imply (alarm ?b) (disarmed ?b))
      (forall (?k - key) (imply (heavy ?k) (not (has ?k)))))
    :effect (and (not (at ?a)) (at ?b)))
  (:action pick
    :parameters (?k - key ?r - room)
    :precondition (and (at ?r) (key-in ?k ?r))
    :effect (and (has ?k) (not (key-in ?k ?r))))
  (:action drop
    :parameters (?k - key ?r - room)
    :precondition (and (at ?r) (has ?k))
    :effect (and (key-in ?k ?r) (not (has ?k))))
  (:action disarm
    :parameters (?a ?r - room)
    :precondition (and (at ?a) (link ?a ?r) (alarm ?r))
    :effect (disarmed ?r)))";

/// Rooms a–b–c, `c` locked; key `k` (light, opens `c`) and `h` (heavy, opens `c`) lie in `a`;
/// `b` has an alarm.
fn doors(name: &str, heavy_k: bool, goal: &str) -> String {
    let heavy = if heavy_k { "(heavy k)" } else { "" };
    format!(
        "(define (problem {name}) (:domain doors)
  (:objects a b c - room k h - key)
  (:init (at a) (link a b) (link b a) (link b c) (link c b) (locked c) (opens k c) (opens h c)
    (key-in k a) (key-in h a) (heavy h) {heavy} (alarm b))
  (:goal {goal}))"
    )
}

/// Hand-made tasks and their hand-worked optimal costs (`None`: unsolvable).
fn hand_made() -> Vec<(String, String, Option<f64>)> {
    vec![
        // pick k, disarm b (from a), a→b, b→c.
        ("doors".into(), doors("doors", false, "(at c)"), Some(4.0)),
        // ... and drop k in c: no key held at the end (a universal goal).
        ("drop".into(), doors("drop", false, "(and (at c) (forall (?k - key) (not (has ?k))))"), Some(5.0)),
        // Only heavy keys: nobody can carry one through a door.
        ("heavy".into(), doors("heavy", true, "(at c)"), None),
        // The goal is already true but for a key: picking it up is the whole plan.
        ("pick".into(), doors("pick", false, "(exists (?k - key) (has ?k))"), Some(1.0)),
    ]
}

#[test]
fn hand_made_optimal_costs_agree_with_fast_downward_and_val() {
    hand_made_costs_agree("doors.pddl", DOORS, hand_made());
}

#[test]
fn a_disjunctive_precondition_is_one_rule_per_disjunct() {
    let task = load(DOORS, &doors("doors", false, "(at c)")).unwrap();
    // `or` (2 ways) times `imply` (2 ways): four rules, all named `move` in plans.
    let moves: Vec<&str> =
        task.problem.rules.iter().map(|r| r.name.as_str()).filter(|n| task.action_of_rule(n) == Some("move")).collect();
    assert_eq!(moves.len(), 4, "{moves:?}");
    // Each carries the `forall` as a negative condition.
    for m in &moves {
        let r = &task.problem.rules[task.problem.rule_index(m).unwrap()];
        assert!(!r.nacs().is_empty(), "{m}");
    }
}

fn ipc_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/benchmarks/ipc")
}

#[test]
fn every_pathways_problem_imports_and_its_plans_are_val_valid() {
    let val = validate_tool();
    let dir = ipc_dir().join("pathways");
    let mut solved = 0;
    for n in (1..=29).step_by(2) {
        let (dp, pp) = (dir.join(format!("domain_p{n:02}.pddl")), dir.join(format!("p{n:02}.pddl")));
        let (d, p) = (std::fs::read_to_string(&dp).unwrap(), std::fs::read_to_string(&pp).unwrap());
        let task = load(&d, &p).unwrap_or_else(|e| panic!("pathways p{n:02}: {}", e.render("domain.pddl", &d)));
        let r = run_on(&task, Algorithm::LazyGbfs, HeuristicKind::HFF, true, if n <= 5 { 60 } else { 3 });
        if r.solved() {
            check_plan(&task, &r, (&dp, &pp), val.as_deref(), &format!("pathways p{n:02}"));
            solved += 1;
        }
    }
    assert!(solved >= 3, "{solved} pathways problems solved");
}

#[test]
fn a_forall_that_needs_a_negative_literal_inside_becomes_a_derived_predicate() {
    // miconic-fulladl's `stop`: "every conflicting passenger is served or not here" negated is
    // "some conflicting passenger is not served and here", a negative condition inside one: it
    // becomes an auxiliary derived predicate (as Fast Downward's translator makes it), and so do
    // the goal's universal conditions.
    let val = validate_tool();
    let dir = ipc_dir().join("miconic-fulladl");
    let (dp, pp) = (dir.join("domain.pddl"), dir.join("f1-0.pddl"));
    let d = std::fs::read_to_string(&dp).unwrap();
    let p = std::fs::read_to_string(&pp).unwrap();
    let task = load(&d, &p).unwrap_or_else(|e| panic!("{}", e.render("domain.pddl", &d)));
    assert!(!task.problem.derived.is_empty());
    let r = run_on(&task, Algorithm::LazyGbfs, HeuristicKind::HFF, false, 60);
    assert!(r.solved(), "{:?}", r.status);
    check_plan(&task, &r, (&dp, &pp), val.as_deref(), "miconic-fulladl f1-0");
}

#[test]
fn too_many_disjuncts_are_refused() {
    let ors: String = (0..7).map(|_| "(or (p ?x) (q ?x))").collect::<Vec<_>>().join(" ");
    let d = format!(
        "(define (domain d) (:predicates (p ?x) (q ?x) (r ?x))\n  (:action a :parameters (?x) :precondition (and {ors}) :effect (r ?x)))"
    );
    let p = "(define (problem q) (:domain d) (:objects a) (:init (p a)) (:goal (r a)))";
    let e = load(&d, p).expect_err("2^7 disjuncts");
    assert!(e.message.contains("more than 64 disjuncts"), "{e}");
}

#[test]
fn the_cat_file_of_a_disjunctive_task_plans_the_same_optimal_cost() {
    for (name, p, optimal) in hand_made() {
        let task = load(DOORS, &p).unwrap();
        let text = catplan_io::pddl::to_cat(&task);
        let loaded = catplan_lang::load_source("imported.cat", text.as_str());
        let shown = catplan_lang::render_all(&loaded.sources, &loaded.diagnostics);
        assert!(!catplan_lang::has_errors(&loaded.diagnostics), "{name}: {shown}\n{text}");
        let back = catplan_lang::to_plan_problem(&loaded.module, &loaded.module.problems[0]).unwrap();
        let r = plan(&back, &SearchConfig::new(Algorithm::Astar, HeuristicKind::HMax)).unwrap();
        assert_eq!(r.cost, optimal, "{name}:\n{text}");
    }
}
