//! The anytime search (`SearchConfig::anytime`, LAMA's restarted weighted A*) and LAMA's
//! search (`Algorithm::Lama`): each plan the anytime search reports is cheaper than the one
//! before and replays; where it runs out of states it ends at the optimal cost (the recorded
//! Fast Downward optimum of the IPC test instances, a hand-worked one on a costed task, and
//! Fast Downward's when `CATPLAN_FAST_DOWNWARD` is set); VAL accepts every plan when
//! `CATPLAN_VALIDATE` is set (under `CI=true` a missing tool fails).

mod pddl_support;

use catplan_io::pddl::{load, PddlTask};
use catplan_plan::{
    plan, plan_anytime, validate, Algorithm, HeuristicKind, LimitKind, Plan, SearchConfig, SearchResult, Status,
};
use pddl_support::*;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// Flights with prices: a direct flight home costs 30, three short hops 3 + 4 + 5 = 12, and
/// a detour through `m` 10 + 10 = 20. Greedy search with unit costs takes the direct flight.
const FLIGHTS: &str = "(define (domain flights)
  (:requirements :typing :action-costs)
  (:types city)
  (:predicates (at ?c - city) (flight ?a ?b - city))
  (:functions (total-cost) - number (price ?a ?b - city) - number)
  (:action fly
    :parameters (?a ?b - city)
    :precondition (and (at ?a) (flight ?a ?b))
    :effect (and (not (at ?a)) (at ?b) (increase (total-cost) (price ?a ?b)))))";

const TRIP: &str = "(define (problem trip) (:domain flights)
  (:objects s x y m home - city)
  (:init (= (total-cost) 0) (at s)
    (flight s home) (= (price s home) 30)
    (flight s x) (= (price s x) 3) (flight x y) (= (price x y) 4) (flight y home) (= (price y home) 5)
    (flight s m) (= (price s m) 10) (flight m home) (= (price m home) 10))
  (:goal (at home))
  (:metric minimize (total-cost)))";

/// The hand-worked optimal cost of [`TRIP`].
const TRIP_OPTIMUM: f64 = 12.0;

fn config(algorithm: Algorithm, anytime: bool, secs: u64) -> SearchConfig {
    let mut c = SearchConfig { anytime, ..SearchConfig::new(algorithm, HeuristicKind::HFF) };
    c.limits.max_time = Some(Duration::from_secs(secs));
    c
}

/// Runs the search, returning its result and every plan it reported.
fn run(task: &PddlTask, config: &SearchConfig) -> (SearchResult, Vec<Plan>) {
    let mut found = Vec::new();
    let r = plan_anytime(&task.problem, config, &mut |_| {}, &mut |p, _| found.push(p.clone())).expect("it runs");
    (r, found)
}

/// Each reported plan is cheaper than the one before, replays to the goal at its cost, and
/// VAL (when set) accepts it; the last is the result's.
fn check_plans(task: &PddlTask, r: &SearchResult, found: &[Plan], files: (&Path, &Path), what: &str) {
    assert_eq!(r.status, Status::Solved, "{what}");
    assert!(!found.is_empty(), "{what}: the first plan is reported");
    for w in found.windows(2) {
        assert!(w[1].cost < w[0].cost, "{what}: costs {} then {}", w[0].cost, w[1].cost);
    }
    let val = validate_tool();
    for p in found {
        let v = validate(&task.problem, &p.steps).unwrap_or_else(|e| panic!("{what}: {e}"));
        assert_eq!(v.plan.cost, p.cost, "{what}: the replayed cost");
        if let Some(val) = &val {
            val_check(val, files.0, files.1, &task.ipc_plan(&p.steps)).unwrap_or_else(|e| panic!("{what}: {e}"));
        }
    }
    assert_eq!(r.cost, found.last().map(|p| p.cost), "{what}: the result holds the cheapest plan");
}

fn trip_files() -> (PathBuf, PathBuf) {
    let (d, p) = (scratch("flights.pddl"), scratch("trip.pddl"));
    std::fs::write(&d, FLIGHTS).expect("write");
    std::fs::write(&p, TRIP).expect("write");
    (d, p)
}

#[test]
fn anytime_improves_the_greedy_plan_to_the_hand_worked_optimum() {
    let task = load(FLIGHTS, TRIP).expect("loads");
    let (d, p) = trip_files();
    let greedy = plan(&task.problem, &config(Algorithm::LazyGbfs, false, 30)).expect("runs");
    assert!(greedy.cost.expect("a plan") > TRIP_OPTIMUM, "the greedy plan is the direct flight: {greedy:?}");
    assert!(!greedy.optimal);
    for (algorithm, ground) in [(Algorithm::LazyGbfs, true), (Algorithm::Lama, true), (Algorithm::Lama, false)] {
        let (r, found) = run(&task, &SearchConfig { ground, ..config(algorithm, true, 30) });
        let what = format!("{algorithm:?}, ground form {ground}");
        check_plans(&task, &r, &found, (&d, &p), &what);
        assert!(found.len() >= 2, "{what}: the first plan is improved: {found:?}");
        assert_eq!(r.cost, Some(TRIP_OPTIMUM), "{what}");
        assert!(r.optimal, "{what}: weight 1 ran out of states, so the plan is proven optimal");
    }
    if let Some(fd) = fast_downward_tool() {
        assert_eq!(fd_optimal_cost(&fd, &d, &p) as f64, TRIP_OPTIMUM, "Fast Downward's optimum");
    }
}

#[test]
fn anytime_ends_at_the_optimal_cost_of_the_small_ipc_instances() {
    let fd = fast_downward_tool();
    for (domain, problem, optimum) in instances() {
        let (dt, pt) = texts(&domain, &problem);
        let task = load(&dt, &pt).expect("loads");
        let (d, p) = paths(&domain, &problem);
        let what = format!("{domain}/{problem}");
        let (r, found) = run(&task, &config(Algorithm::Lama, true, 60));
        check_plans(&task, &r, &found, (&d, &p), &what);
        assert!(r.optimal, "{what}: the anytime search runs out of states within the limit");
        assert_eq!(r.cost, Some(optimum as f64), "{what}: the recorded optimum");
        if let Some(fd) = &fd {
            assert_eq!(fd_optimal_cost(fd, &d, &p), optimum, "{what}: Fast Downward's optimum");
        }
    }
}

/// An IPC elevators task (action costs), its files.
fn elevators() -> (PddlTask, PathBuf, PathBuf) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/benchmarks/ipc/elevators-sat11-strips");
    let (d, p) = (dir.join("domain.pddl"), dir.join("p01.pddl"));
    let task = load(&std::fs::read_to_string(&d).expect("domain"), &std::fs::read_to_string(&p).expect("problem"))
        .expect("loads");
    (task, d, p)
}

#[test]
fn a_limit_stops_the_anytime_search_with_its_best_plan_not_proven() {
    let (task, d, p) = elevators();
    let mut c = config(Algorithm::Lama, true, 300);
    // (The first plan takes 732 states; each iteration stops at 3,000.)
    c.limits.max_states = Some(3_000);
    let (r, found) = run(&task, &c);
    check_plans(&task, &r, &found, (&d, &p), "elevators p01");
    assert!(found.len() >= 2, "the first plan is improved: {:?}", found.iter().map(|p| p.cost).collect::<Vec<_>>());
    assert!(!r.optimal, "3,000 states do not prove this plan optimal");
    assert_eq!(r.limit, Some(LimitKind::States), "the limit that ended the improving");
}

#[test]
fn the_anytime_search_honours_its_time_limit() {
    let (task, ..) = elevators();
    let started = std::time::Instant::now();
    let (r, _) = run(&task, &config(Algorithm::Lama, true, 2));
    assert!(started.elapsed() < Duration::from_millis(3500), "2 s took {:?}", started.elapsed());
    assert!(!r.optimal);
    assert!(r.limit == Some(LimitKind::Time), "{:?}", r.limit);
}

#[test]
fn lama_solves_the_ipc_instances_with_valid_plans() {
    let val = validate_tool();
    for (domain, problem, optimum) in instances() {
        let (dt, pt) = texts(&domain, &problem);
        let task = load(&dt, &pt).expect("loads");
        let what = format!("{domain}/{problem}");
        let r = plan(&task.problem, &config(Algorithm::Lama, false, 60)).expect("runs");
        assert_eq!(r.status, Status::Solved, "{what}");
        assert!(r.stats.landmarks.is_some_and(|n| n > 0), "{what}: landmarks are counted from the start");
        let cost = r.cost.expect("a plan");
        assert!(cost >= optimum as f64, "{what}: {cost} below the optimum {optimum}");
        validate(&task.problem, &r.steps).unwrap_or_else(|e| panic!("{what}: {e}"));
        if let Some(val) = &val {
            let (d, p) = paths(&domain, &problem);
            val_check(val, &d, &p, &task.ipc_plan(&r.steps)).unwrap_or_else(|e| panic!("{what}: {e}"));
        }
    }
}
