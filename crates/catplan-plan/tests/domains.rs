//! The planner on the kitchen, blocksworld (two modellings) and the Tower of Hanoi: optimal
//! searches return optimal plans, every search returns a plan that validates.
mod common;
use catplan_plan::{Algorithm, HeuristicKind, Status};
use common::*;

/// (search, heuristic) pairs that must return optimal plans on these domains: BFS (unit
/// costs), UCS, A* with blind and hmax (admissible), and A* with goal-count, which is
/// admissible here because every action adds at most one goal atom.
fn optimal_configs() -> Vec<(Algorithm, HeuristicKind)> {
    use Algorithm::*;
    use HeuristicKind::*;
    vec![(Bfs, Blind), (Ucs, Blind), (Astar, Blind), (Astar, HMax), (Astar, GoalCount)]
}

#[test]
fn kitchen_is_one_move_and_prints_as_in_the_design() {
    let p = kitchen(1, 1, 1, 3);
    for (a, h) in optimal_configs() {
        let r = solve(&p, &cfg(a, h));
        assert_eq!(r.status, Status::Solved, "{a:?}/{h:?}");
        assert_eq!(r.cost, Some(1.0), "{a:?}/{h:?}");
        let plan = r.plan().unwrap();
        assert_eq!(plan.to_string(), "move(loaf=bread, from=counter, to=stool)\n", "{a:?}/{h:?}");
        // The complete bindings also name the deleted InOn (the initial one, labelled r).
        assert_eq!(plan.steps[0].bindings.get("r"), Some("r"));
    }
}

#[test]
fn kitchen_every_search_finds_a_valid_plan() {
    let p = kitchen(2, 2, 2, 2);
    for (a, h) in all_configs() {
        let r = solve(&p, &cfg(a, h));
        assert_eq!(r.status, Status::Solved, "{a:?}/{h:?}");
        if a.optimal() && h.admissible() {
            assert_eq!(r.cost, Some(1.0));
        }
    }
}

#[test]
fn sussman_anomaly_takes_six_steps() {
    for nac in [false, true] {
        let p = sussman(nac);
        for (a, h) in optimal_configs() {
            let r = solve(&p, &cfg(a, h));
            assert_eq!(r.status, Status::Solved, "nac={nac} {a:?}/{h:?}");
            assert_eq!(r.cost, Some(6.0), "nac={nac} {a:?}/{h:?}\n{}", r.plan().unwrap());
        }
    }
}

#[test]
fn reversing_a_tower_of_four_takes_eight_steps() {
    for nac in [false, true] {
        let p = reverse_tower(4, nac);
        for (a, h) in [(Algorithm::Bfs, HeuristicKind::Blind), (Algorithm::Astar, HeuristicKind::HMax)] {
            let r = solve(&p, &cfg(a, h));
            assert_eq!(r.cost, Some(8.0), "nac={nac} {a:?}/{h:?}");
        }
    }
}

#[test]
fn hanoi_with_three_discs_takes_seven_moves() {
    let p = hanoi(3);
    for (a, h) in optimal_configs() {
        let r = solve(&p, &cfg(a, h));
        assert_eq!(r.cost, Some(7.0), "{a:?}/{h:?}");
    }
}

#[test]
fn every_search_solves_blocksworld_and_hanoi() {
    for p in [sussman(false), sussman(true), hanoi(3)] {
        for (a, h) in all_configs() {
            let mut c = cfg(a, h);
            c.depth_bound = 8;
            let r = solve(&p, &c);
            assert_eq!(r.status, Status::Solved, "{a:?}/{h:?}");
        }
    }
}

#[test]
fn astar_with_hmax_expands_fewer_states_than_blind() {
    let p = reverse_tower(4, false);
    let blind = solve(&p, &cfg(Algorithm::Astar, HeuristicKind::Blind));
    let hmax = solve(&p, &cfg(Algorithm::Astar, HeuristicKind::HMax));
    assert!(hmax.stats.expanded < blind.stats.expanded, "{} vs {}", hmax.stats.expanded, blind.stats.expanded);
    assert!(hmax.stats.initial_h.unwrap() > 0.0);
    let (facts, actions) = hmax.stats.relaxed_size.unwrap();
    assert!(facts > 0 && actions > 0);
}

#[test]
fn greedy_hff_expands_few_states() {
    let p = hanoi(4);
    let bfs = solve(&p, &cfg(Algorithm::Bfs, HeuristicKind::Blind));
    for a in [Algorithm::Gbfs, Algorithm::LazyGbfs] {
        let r = solve(&p, &cfg(a, HeuristicKind::HFF));
        eprintln!("{a:?}: {} expanded, cost {:?}; bfs {}", r.stats.expanded, r.cost, bfs.stats.expanded);
        assert!(r.stats.expanded < bfs.stats.expanded, "{a:?}: {} vs {}", r.stats.expanded, bfs.stats.expanded);
    }
}
