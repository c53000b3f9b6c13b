//! Big and deep PDDL on a small stack: a visitall grid (the IPC domain; its 50x50 instances
//! overflowed the stack in the goal's hom search) and a deeply nested precondition. Each runs
//! on a thread with a 256 KiB stack, so a recursion whose depth grows with the input fails.

use catplan_io::pddl::load;
use catplan_plan::{plan, Algorithm, HeuristicKind, SearchConfig, Status};

const VISITALL: &str = "(define (domain grid-visit-all) (:requirements :typing) (:types place - object)
  (:predicates (connected ?x ?y - place) (at-robot ?x - place) (visited ?x - place))
  (:action move :parameters (?curpos ?nextpos - place)
    :precondition (and (at-robot ?curpos) (connected ?curpos ?nextpos))
    :effect (and (at-robot ?nextpos) (not (at-robot ?curpos)) (visited ?nextpos))))";

/// A visitall problem on an `n` x `n` grid: start in a corner, visit every cell.
fn visitall_problem(n: usize) -> String {
    let cell = |x: usize, y: usize| format!("c{x}-{y}");
    let mut s = String::from("(define (problem grid) (:domain grid-visit-all) (:objects");
    for x in 0..n {
        for y in 0..n {
            s += &format!(" {}", cell(x, y));
        }
    }
    s += " - place) (:init (at-robot c0-0) (visited c0-0)";
    for x in 0..n {
        for y in 0..n {
            for (dx, dy) in [(1, 0), (0, 1)] {
                if x + dx < n && y + dy < n {
                    s += &format!(" (connected {a} {b}) (connected {b} {a})", a = cell(x, y), b = cell(x + dx, y + dy));
                }
            }
        }
    }
    s += ") (:goal (and";
    for x in 0..n {
        for y in 0..n {
            s += &format!(" (visited {})", cell(x, y));
        }
    }
    s + ")))"
}

/// Runs `f` on a thread with a 256 KiB stack and returns its result.
fn on_small_stack<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
    on_stack(256 * 1024, f)
}

/// Runs `f` on a thread with a stack of `bytes` and returns its result.
fn on_stack<T: Send + 'static>(bytes: usize, f: impl FnOnce() -> T + Send + 'static) -> T {
    std::thread::Builder::new().stack_size(bytes).spawn(f).expect("spawn").join().expect("no overflow")
}

#[test]
fn a_visitall_grid_with_a_goal_of_two_thousand_parts_plans_within_a_limit() {
    let status = on_small_stack(|| {
        let task = load(VISITALL, &visitall_problem(32)).expect("loads");
        let mut config = SearchConfig::new(Algorithm::Bfs, HeuristicKind::Blind);
        config.limits.max_states = Some(500);
        let on_ground = plan(&task.problem, &config).expect("searches").status;
        config.ground = false;
        let on_csets = plan(&task.problem, &config).expect("searches").status;
        (on_ground, on_csets)
    });
    // 1,024 cells: no plan within 500 states, but no overflow either.
    assert_eq!(status, (Status::Limit, Status::Limit));
}

#[test]
fn a_small_visitall_grid_is_solved() {
    let solved = on_small_stack(|| {
        let task = load(VISITALL, &visitall_problem(3)).expect("loads");
        plan(&task.problem, &SearchConfig::new(Algorithm::Bfs, HeuristicKind::Blind)).expect("searches").plan()
    });
    // A snake through 3x3 cells: 8 moves.
    assert_eq!(solved.map(|p| p.len()), Some(8));
}

#[test]
fn a_precondition_nested_past_the_limit_is_an_error_not_a_crash() {
    let err = on_small_stack(|| {
        let depth = 100_000;
        let nested = format!("{}(at-robot ?curpos){}", "(and ".repeat(depth), ")".repeat(depth));
        let domain = VISITALL.replace("(and (at-robot ?curpos) (connected ?curpos ?nextpos))", &nested);
        load(&domain, &visitall_problem(2)).err().map(|e| e.render("domain.pddl", &domain))
    });
    let err = err.expect("refused");
    assert!(err.contains("nest more than"), "{err}");
    assert!(err.contains("domain.pddl:"), "{err}");
}

/// Nesting up to the limit (64 lists) is parsed and translated recursively, within 1 MiB of
/// stack even in a debug build (a spawned thread gets 2 MiB, the main thread 8 MiB).
#[test]
fn a_precondition_nested_just_under_the_limit_plans() {
    let solved = on_stack(1024 * 1024, || {
        let depth = 60;
        let nested =
            format!("{}(at-robot ?curpos) (connected ?curpos ?nextpos){}", "(and ".repeat(depth), ")".repeat(depth));
        let domain = VISITALL.replace("(and (at-robot ?curpos) (connected ?curpos ?nextpos))", &nested);
        let task = load(&domain, &visitall_problem(2)).expect("loads");
        plan(&task.problem, &SearchConfig::new(Algorithm::Bfs, HeuristicKind::Blind)).expect("searches").plan()
    });
    assert_eq!(solved.map(|p| p.len()), Some(3));
}
