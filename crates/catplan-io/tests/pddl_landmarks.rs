//! Landmark counting in the lazy greedy search (`SearchConfig::landmarks_after`): on a
//! corridor every room between the start and the goal is a landmark (Zhu and Givan's labels
//! find exactly those), the count starts at the rooms still to reach, and the search with it
//! from the first expansion finds the shortest plan there and valid plans on the IPC instances.

mod pddl_support;

use catplan_io::pddl::load;
use catplan_plan::{plan, validate, Algorithm, HeuristicKind, SearchConfig, SearchResult};
use pddl_support::*;

const CORRIDOR: &str = "(define (domain corridor) (:requirements :strips :typing)
  (:types room)
  (:predicates (at ?r - room) (link ?a ?b - room))
  (:action go :parameters (?a ?b - room) :precondition (and (at ?a) (link ?a ?b)) :effect (and (at ?b) (not (at ?a)))))";

/// Rooms `r1 … r5` in a row, a side room `s` off `r2`; start in `r1`, goal `r5`.
const WALK: &str = "(define (problem walk) (:domain corridor) (:objects r1 r2 r3 r4 r5 s - room)
  (:init (at r1) (link r1 r2) (link r2 r1) (link r2 r3) (link r3 r2) (link r3 r4) (link r4 r3)
         (link r4 r5) (link r5 r4) (link r2 s) (link s r2))
  (:goal (at r5)))";

fn lazy(task: &catplan_io::pddl::PddlTask, landmarks_after: Option<u64>) -> SearchResult {
    let config = SearchConfig { landmarks_after, ..SearchConfig::new(Algorithm::LazyGbfs, HeuristicKind::HFF) };
    plan(&task.problem, &config).expect("the search runs")
}

#[test]
fn the_rooms_of_a_corridor_are_its_landmarks() {
    let task = load(CORRIDOR, WALK).unwrap();
    let r = lazy(&task, Some(0));
    // `at r1` (reached at the start) to `at r5`; not the side room, not the links (they
    // always hold).
    assert_eq!(r.stats.landmarks, Some(5), "{:?}", r.stats);
    assert_eq!(r.cost, Some(4.0));
    validate(&task.problem, &r.steps).unwrap();
    // Without landmarks, or before the search has run long, none are counted.
    assert_eq!(lazy(&task, None).stats.landmarks, None);
    assert_eq!(lazy(&task, Some(10_000)).stats.landmarks, None);
}

#[test]
fn counting_landmarks_from_the_start_gives_valid_plans() {
    let val = validate_tool();
    for (domain, problem, _) in instances() {
        let (d, p) = texts(&domain, &problem);
        let task = load(&d, &p).unwrap();
        let r = lazy(&task, Some(0));
        assert!(r.solved(), "{domain}/{problem}: {:?}", r.status);
        validate(&task.problem, &r.steps).unwrap_or_else(|e| panic!("{domain}/{problem}: {e}"));
        if let Some(val) = &val {
            let (dp, pp) = paths(&domain, &problem);
            val_check(val, &dp, &pp, &task.ipc_plan(&r.steps)).unwrap_or_else(|e| panic!("{domain}/{problem}: {e}"));
        }
    }
}
