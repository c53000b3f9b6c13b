//! ADL tasks with derived relations and `forall` effects together (miconic-fulladl's shape):
//! they have a ground form, plan their hand-worked optimal costs on both forms (which Fast
//! Downward's optimal search finds too, when `CATPLAN_FAST_DOWNWARD` is set), VAL accepts
//! every plan (when `CATPLAN_VALIDATE` is set), and the relaxation sees a universal goal
//! (a negated derived fact) as Fast Downward's does.

mod pddl_support;

use catplan_io::pddl::{load, PddlTask};
use catplan_plan::{Algorithm, HeuristicKind};
use pddl_support::*;
use std::path::{Path, PathBuf};

fn fulladl_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/benchmarks/ipc/miconic-fulladl")
}

/// A problem of the miconic-fulladl domain on three floors, `extra` added to its initial state.
fn three_floors(name: &str, extra: &str) -> String {
    format!(
        "(define (problem {name}) (:domain miconic)
  (:objects p0 p1 - passenger f0 f1 f2 - floor)
  (:init (above f0 f1) (above f0 f2) (above f1 f2)
    (origin p0 f1) (destin p0 f2) (origin p1 f2) (destin p1 f0) (lift-at f0) {extra})
  (:goal (forall (?p - passenger) (served ?p))))"
    )
}

/// Hand-made problems and their hand-worked optimal costs.
fn hand_made() -> Vec<(String, String, f64)> {
    vec![
        // up f0 f1; stop f1 (p0 boards); up f1 f2; stop f2 (p0 alights, p1 boards in the
        // same step: both conditions are read before it); down f2 f0; stop f0.
        ("two".into(), three_floors("two", ""), 6.0),
        // p1 is a VIP: the lift stops only at its floors until it is served, so p1 first:
        // up f0 f2; stop f2; down f2 f0; stop f0; then p0: up f0 f1; stop f1; up f1 f2; stop f2.
        ("vip".into(), three_floors("vip", "(vip p1)"), 8.0),
        // p1 may not be left alone: the lift stops at its floor f1 only with an attendant
        // there, here p0 riding on to f2 (boarded by a conditional effect, not a starting
        // fact): stop f0 (p0 boards); up f0 f1; stop f1 (p1 boards); up f1 f2; stop f2.
        ("attended".into(), ATTENDED.into(), 5.0),
    ]
}

/// Two passengers to f2: the attendant p0 from f0, p1 (never alone) from f1.
const ATTENDED: &str = "(define (problem attended) (:domain miconic)
  (:objects p0 p1 - passenger f0 f1 f2 - floor)
  (:init (above f0 f1) (above f0 f2) (above f1 f2) (attendant p0) (never_alone p1)
    (origin p0 f0) (destin p0 f2) (origin p1 f1) (destin p1 f2) (lift-at f0))
  (:goal (forall (?p - passenger) (served ?p))))";

fn files(name: &str, p: &str) -> (PathBuf, PathBuf) {
    let pp = scratch(&format!("{name}.pddl"));
    std::fs::write(&pp, p).expect("write");
    (fulladl_dir().join("domain.pddl"), pp)
}

fn task(dp: &Path, pp: &Path) -> PddlTask {
    let (d, p) = (std::fs::read_to_string(dp).unwrap(), std::fs::read_to_string(pp).unwrap());
    load(&d, &p).unwrap_or_else(|e| panic!("{}", e.render("domain.pddl", &d)))
}

#[test]
fn fulladl_problems_have_a_ground_form_and_plan_their_optimal_costs() {
    let (val, fd) = (validate_tool(), fast_downward_tool());
    for (name, p, optimal) in hand_made() {
        let (dp, pp) = files(&name, &p);
        let task = task(&dp, &pp);
        assert_eq!(
            catplan_plan::ground::obstacle(&task.problem),
            None,
            "{name}: derived relations and forall blocks ground"
        );
        let configs = [(Algorithm::Astar, HeuristicKind::HMax), (Algorithm::Bfs, HeuristicKind::Blind)];
        for ((a, h), ground) in configs.into_iter().flat_map(|c| [(c, true), (c, false)]) {
            let what = format!("{name} {a:?}/{h:?} ground={ground}");
            let r = run_on(&task, a, h, ground, 60);
            assert_eq!(r.cost, Some(optimal), "{what}: {:?}", r.status);
            check_plan(&task, &r, (&dp, &pp), val.as_deref(), &what);
        }
        for ground in [true, false] {
            let what = format!("{name} lazy-gbfs/hff ground={ground}");
            let r = run_on(&task, Algorithm::LazyGbfs, HeuristicKind::HFF, ground, 60);
            assert!(r.solved(), "{what}: {:?}", r.status);
            check_plan(&task, &r, (&dp, &pp), val.as_deref(), &what);
        }
        if let Some(fd) = &fd {
            let fd_cost = fd_search(fd, &dp, &pp).map(|plan| plan_cost(&plan) as f64);
            assert_eq!(fd_cost, Some(optimal), "{name}: Fast Downward's optimal cost");
        }
    }
}

#[test]
fn a_universal_goal_is_estimated_not_ignored() {
    // f1-0: one passenger from f1 to f0, the lift at f0. The goal `forall p. served p` is the
    // absence of a derived fact; a relaxed plan needs up f0 f1, stop f1 (boards) and stop f0
    // (serves), and the axiom that derives the goal's absent fact: hFF 4 under the greedy
    // search's unit costs, which count an axiom as a step (Fast Downward counts it 0 and says
    // 3), not the 1 of an ignored goal.
    let (dp, pp) = (fulladl_dir().join("domain.pddl"), fulladl_dir().join("f1-0.pddl"));
    let task = task(&dp, &pp);
    for ground in [true, false] {
        let r = run_on(&task, Algorithm::LazyGbfs, HeuristicKind::HFF, ground, 60);
        assert_eq!(r.stats.initial_h, Some(4.0), "ground={ground}: {:?}", r.stats);
        assert_eq!(r.cost, Some(4.0), "ground={ground}");
        // hmax: each of the three steps is needed after the one before.
        let r = run_on(&task, Algorithm::Astar, HeuristicKind::HMax, ground, 60);
        assert_eq!(r.stats.initial_h, Some(3.0), "ground={ground} hmax: {:?}", r.stats);
    }
}

/// A lamp is lit only by a conditional effect: `flip` lights every lamp in the room, and its
/// base (being in the room) adds nothing; `walk` leads through doors that do not matter.
const LAMPS: &str = "(define (domain lamps)
  (:requirements :adl :typing)
  (:types room lamp)
  (:predicates (at ?r - room) (door ?a ?b - room) (in ?l - lamp ?r - room) (lit ?l - lamp))
  (:action walk :parameters (?a ?b - room)
    :precondition (and (at ?a) (door ?a ?b)) :effect (and (not (at ?a)) (at ?b)))
  (:action flip :parameters (?r - room)
    :precondition (at ?r) :effect (forall (?l - lamp) (when (in ?l ?r) (lit ?l)))))";

/// Three lamps in r0, where the robot is; doors from r0 to five other rooms and back.
const LAMPS_PROBLEM: &str = "(define (problem three) (:domain lamps)
  (:objects r0 r1 r2 r3 r4 r5 - room l1 l2 l3 - lamp)
  (:init (at r0) (in l1 r0) (in l2 r0) (in l3 r0)
    (door r0 r1) (door r0 r2) (door r0 r3) (door r0 r4) (door r0 r5)
    (door r1 r0) (door r2 r0) (door r3 r0) (door r4 r0) (door r5 r0))
  (:goal (and (lit l1) (lit l2) (lit l3))))";

#[test]
fn a_step_whose_conditional_effects_reach_the_goal_is_counted_once() {
    let val = validate_tool();
    let (dp, pp) = (scratch("lamps-domain.pddl"), scratch("lamps-problem.pddl"));
    std::fs::write(&dp, LAMPS).unwrap();
    std::fs::write(&pp, LAMPS_PROBLEM).unwrap();
    let task = task(&dp, &pp);
    for ground in [true, false] {
        let what = format!("ground={ground}");
        let r = run_on(&task, Algorithm::LazyGbfs, HeuristicKind::HFF, ground, 60);
        // One step, `flip r0`, whose three conditional effects reach the goal: Fast Downward's
        // relaxed plan holds the operator once (hFF 1), not once per effect (3). The three
        // block actions name the step (its base has no relaxed action: it adds nothing), the
        // name preferred operators use too.
        assert_eq!(r.stats.initial_h, Some(1.0), "{what}: {:?}", r.stats);
        assert_eq!(r.cost, Some(1.0), "{what}");
        check_plan(&task, &r, (&dp, &pp), val.as_deref(), &what);
    }
}

/// `strip` forgets every colour of a part by a conditional deletion; `finish` needs the part
/// not red. Only the deletion of a block reaches the condition, so the relaxation must keep
/// that block's action (it creates nothing, but its deletion is read).
const PAINT: &str = "(define (domain paint)
  (:requirements :adl :typing)
  (:types part colour)
  (:constants red - colour)
  (:predicates (painted ?x - part ?c - colour) (done ?x - part) (polished ?x - part))
  (:action strip :parameters (?x - part) :precondition (not (polished ?x))
    :effect (and (polished ?x) (forall (?c - colour) (when (painted ?x ?c) (not (painted ?x ?c))))))
  (:action finish :parameters (?x - part)
    :precondition (not (painted ?x red)) :effect (done ?x)))";

const PAINT_PROBLEM: &str = "(define (problem red) (:domain paint)
  (:objects a - part blue - colour)
  (:init (painted a red) (painted a blue))
  (:goal (done a)))";

#[test]
fn a_block_that_only_deletes_still_reaches_a_negative_condition() {
    let (val, fd) = (validate_tool(), fast_downward_tool());
    let (dp, pp) = (scratch("paint-domain.pddl"), scratch("paint-problem.pddl"));
    std::fs::write(&dp, PAINT).unwrap();
    std::fs::write(&pp, PAINT_PROBLEM).unwrap();
    let task = task(&dp, &pp);
    for ground in [true, false] {
        // strip a; finish a: hmax sees both (the block's deletion gives "a is not red").
        let r = run_on(&task, Algorithm::Astar, HeuristicKind::HMax, ground, 60);
        assert_eq!((r.cost, r.stats.initial_h), (Some(2.0), Some(2.0)), "ground={ground}: {:?}", r.stats);
        check_plan(&task, &r, (&dp, &pp), val.as_deref(), &format!("paint ground={ground}"));
        let r = run_on(&task, Algorithm::LazyGbfs, HeuristicKind::HFF, ground, 60);
        assert_eq!((r.cost, r.stats.initial_h), (Some(2.0), Some(2.0)), "ground={ground} hff: {:?}", r.stats);
    }
    if let Some(fd) = &fd {
        assert_eq!(fd_search(fd, &dp, &pp).map(|plan| plan_cost(&plan)), Some(2), "Fast Downward's optimal cost");
    }
}
