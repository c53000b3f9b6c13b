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
    ]
}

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
fn a_universal_goal_is_estimated_as_fast_downward_does() {
    // f1-0: one passenger from f1 to f0, the lift at f0. The goal `forall p. served p` is the
    // absence of a derived fact; a relaxed plan needs up f0 f1, stop f1 (boards) and stop f0
    // (serves): hFF 3, Fast Downward's initial hFF on it (3 too), not the 1 of an ignored goal.
    let (dp, pp) = (fulladl_dir().join("domain.pddl"), fulladl_dir().join("f1-0.pddl"));
    let task = task(&dp, &pp);
    for ground in [true, false] {
        let r = run_on(&task, Algorithm::LazyGbfs, HeuristicKind::HFF, ground, 60);
        assert_eq!(r.stats.initial_h, Some(3.0), "ground={ground}: {:?}", r.stats);
        assert_eq!(r.cost, Some(4.0), "ground={ground}");
        // hmax: each of the three steps is needed after the one before.
        let r = run_on(&task, Algorithm::Astar, HeuristicKind::HMax, ground, 60);
        assert_eq!(r.stats.initial_h, Some(3.0), "ground={ground} hmax: {:?}", r.stats);
    }
}
