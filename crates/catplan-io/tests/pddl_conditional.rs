//! Conditional effects `(when c e)`: an action becomes one rule per way its effects'
//! conditions hold or fail (PDDL.md). Checked on two small domains written for it: optimal
//! costs by breadth-first search and A* (on the ground form and on C-sets) against the
//! costs worked out by hand and, when `CATPLAN_FAST_DOWNWARD` is set, Fast Downward's; every
//! plan valid under VAL (when `CATPLAN_VALIDATE` is set) and catplan's replay.

mod pddl_support;

use catplan_io::pddl::load;
use catplan_plan::{plan, validate, Algorithm, HeuristicKind, SearchConfig};
use pddl_support::*;

/// Lamps that one action toggles: off where on, on where off. (VAL needs the empty
/// precondition written out.)
const LAMPS: &str = "(define (domain lamps) (:requirements :strips :negative-preconditions :conditional-effects)
  (:predicates (on ?l))
  (:action toggle :parameters (?l) :precondition (and)
    :effect (and (when (on ?l) (not (on ?l))) (when (not (on ?l)) (on ?l)))))";

const LAMPS_P: &str = "(define (problem p) (:domain lamps) (:objects a b c)
  (:init (on a))
  (:goal (and (not (on a)) (on b) (on c))))";

/// A robot that carries the box when it holds it: moving moves the box too.
const CARRY: &str = "(define (domain carry) (:requirements :strips :typing :conditional-effects)
  (:types room)
  (:constants box - object)
  (:predicates (robot-at ?r - room) (box-at ?r - room) (holding ?o - object) (free) (link ?a ?b - room))
  (:action move :parameters (?from ?to - room)
    :precondition (and (robot-at ?from) (link ?from ?to))
    :effect (and (robot-at ?to) (not (robot-at ?from))
                 (when (holding box) (and (box-at ?to) (not (box-at ?from))))))
  (:action pick :parameters (?r - room)
    :precondition (and (robot-at ?r) (box-at ?r) (free))
    :effect (and (holding box) (not (free))))
  (:action drop :parameters (?r - room)
    :precondition (and (robot-at ?r) (holding box))
    :effect (and (free) (not (holding box)))))";

const CARRY_P: &str = "(define (problem p) (:domain carry) (:objects r1 r2 r3 - room)
  (:init (robot-at r1) (box-at r1) (free) (link r1 r2) (link r2 r1) (link r2 r3) (link r3 r2))
  (:goal (and (box-at r3) (robot-at r1))))";

#[test]
fn conditional_effects_plan_optimally_and_validly() {
    let (fd, val) = (fast_downward_tool(), validate_tool());
    // Lamps: toggle a (off), b and c (on). Carry: pick, two moves with the box, drop, two
    // moves back.
    for (name, d, p, cost) in [("lamps", LAMPS, LAMPS_P, 3), ("carry", CARRY, CARRY_P, 6)] {
        let task = load(d, p).unwrap_or_else(|e| panic!("{name}: {}", e.render("domain", d)));
        let (dp, pp) = (scratch(&format!("{name}-domain.pddl")), scratch(&format!("{name}-problem.pddl")));
        std::fs::write(&dp, d).unwrap();
        std::fs::write(&pp, p).unwrap();
        if let Some(fd) = &fd {
            assert_eq!(fd_optimal_cost(fd, &dp, &pp), cost, "{name}: Fast Downward's optimal cost");
        }
        for ground in [true, false] {
            for (a, h) in [
                (Algorithm::Bfs, HeuristicKind::Blind),
                (Algorithm::Astar, HeuristicKind::HMax),
                (Algorithm::LazyGbfs, HeuristicKind::HFF),
            ] {
                let config = SearchConfig { ground, ..SearchConfig::new(a, h) };
                let r = plan(&task.problem, &config).expect("the search runs");
                let what = format!("{name} with {a:?}/{h:?}, ground form {ground}");
                assert_eq!(r.stats.ground_actions.is_some(), ground, "{what}");
                if a != Algorithm::LazyGbfs {
                    assert_eq!(r.cost, Some(cost as f64), "{what}");
                }
                validate(&task.problem, &r.steps).unwrap_or_else(|e| panic!("{what}: {e}"));
                if let Some(val) = &val {
                    val_check(val, &dp, &pp, &task.ipc_plan(&r.steps)).unwrap_or_else(|e| panic!("{what}: {e}"));
                }
            }
        }
    }
}

#[test]
fn a_conditional_effect_applies_only_where_its_condition_holds() {
    // Toggling the lit lamp `a` alone reaches "all off"; an effect that applied regardless of
    // its condition would leave `a` on (or make the goal unreachable).
    let p =
        "(define (problem p) (:domain lamps) (:objects a b) (:init (on a)) (:goal (and (not (on a)) (not (on b)))))";
    let task = load(LAMPS, p).unwrap();
    let r = plan(&task.problem, &SearchConfig::new(Algorithm::Bfs, HeuristicKind::Blind)).unwrap();
    assert_eq!(task.ipc_plan(&r.steps), "(toggle a)\n; cost = 1 (unit cost)\n");
    // The box stays where it is when the robot moves without it.
    let p = "(define (problem p) (:domain carry) (:objects r1 r2 - room)
      (:init (robot-at r1) (box-at r1) (free) (link r1 r2) (link r2 r1)) (:goal (and (robot-at r2) (box-at r1))))";
    let task = load(CARRY, p).unwrap();
    let r = plan(&task.problem, &SearchConfig::new(Algorithm::Bfs, HeuristicKind::Blind)).unwrap();
    assert_eq!(task.ipc_plan(&r.steps), "(move r1 r2)\n; cost = 1 (unit cost)\n");
}
