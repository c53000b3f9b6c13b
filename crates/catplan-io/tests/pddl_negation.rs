//! Negative preconditions in the relaxed heuristics: a precondition `(not (busy))` is a
//! negated fact that the actions deleting `(busy)` achieve. Checked by hand on a one-handed
//! robot, and over every state of a small domain against the true distances (breadth-first
//! search): h^max stays admissible, its dead ends are real, and it sees the step that clears
//! the way; the searches on the ground form and on C-sets agree on every state.

use catplan_io::pddl::load;
use catplan_plan::{plan, Algorithm, HeuristicKind, SearchConfig, SearchResult, Status};

/// A robot with one hand: picking needs the hand free.
const HAND: &str = "(define (domain hand) (:requirements :strips :negative-preconditions)
  (:predicates (holding ?x) (busy) (on-table ?x))
  (:action pick :parameters (?x)
    :precondition (and (on-table ?x) (not (busy)))
    :effect (and (holding ?x) (busy) (not (on-table ?x))))
  (:action drop :parameters (?x)
    :precondition (holding ?x)
    :effect (and (on-table ?x) (not (holding ?x)) (not (busy)))))";

fn problem(init: &str, goal: &str) -> String {
    format!("(define (problem p) (:domain hand) (:objects a b c) (:init {init}) (:goal {goal}))")
}

fn run(init: &str, goal: &str, algorithm: Algorithm, h: HeuristicKind) -> SearchResult {
    run_on(init, goal, algorithm, h, true)
}

/// [`run`], on the ground form (`ground`) or on C-sets.
fn run_on(init: &str, goal: &str, algorithm: Algorithm, h: HeuristicKind, ground: bool) -> SearchResult {
    let task = load(HAND, &problem(init, goal)).unwrap_or_else(|e| panic!("{init} / {goal}: {e}"));
    let config = SearchConfig { ground, ..SearchConfig::new(algorithm, h) };
    plan(&task.problem, &config).expect("the search runs")
}

#[test]
fn a_negative_precondition_counts_the_step_that_clears_it() {
    // Holding `a`, the goal is to hold `b`: drop `a`, then pick `b`. Without the negated fact
    // every relaxed estimate would be 1 (pick `b` alone); and `drop a` is relevant only through
    // `(not (busy))`, so without that relevance h^max would call the state a dead end.
    let (init, goal) = ("(holding a) (busy) (on-table b)", "(holding b)");
    for h in [HeuristicKind::HMax, HeuristicKind::HAdd, HeuristicKind::HFF] {
        let r = run(init, goal, Algorithm::Astar, h);
        assert_eq!(r.stats.initial_h, Some(2.0), "{h:?}");
        assert_eq!(r.cost, Some(2.0), "{h:?}");
    }
    let r = run(init, goal, Algorithm::LazyGbfs, HeuristicKind::HFF);
    assert_eq!(r.cost, Some(2.0));
}

/// Every state of the hand domain over `a`, `b`, `c`: each object on the table, held or
/// nowhere, the hand busy or not.
fn every_state() -> Vec<String> {
    let mut out = Vec::new();
    for code in 0..27u32 {
        for busy in [false, true] {
            let mut init = String::new();
            for (i, x) in ["a", "b", "c"].iter().enumerate() {
                match code / 3u32.pow(i as u32) % 3 {
                    0 => init.push_str(&format!(" (on-table {x})")),
                    1 => init.push_str(&format!(" (holding {x})")),
                    _ => {}
                }
            }
            if busy {
                init.push_str(" (busy)");
            }
            out.push(init);
        }
    }
    out
}

#[test]
fn hmax_with_negated_facts_is_admissible_and_its_dead_ends_are_real_in_every_state() {
    let goals = ["(holding b)", "(and (holding a) (on-table b))", "(and (on-table a) (on-table b) (on-table c))"];
    let (mut exact, mut dead, mut states) = (0, 0, 0);
    for goal in goals {
        for init in every_state() {
            let truth = run(&init, goal, Algorithm::Bfs, HeuristicKind::Blind);
            let hmax = run(&init, goal, Algorithm::Astar, HeuristicKind::HMax);
            let hff = run(&init, goal, Algorithm::LazyGbfs, HeuristicKind::HFF);
            let h = hmax.stats.initial_h.expect("A* evaluates the initial state");
            // (The lazy search tests the goal before it evaluates anything.)
            let hf = hff.stats.initial_h.unwrap_or(0.0);
            states += 1;
            // The searches ran on the ground form; on C-sets they find the same.
            assert!(truth.stats.ground_actions.is_some() && hmax.stats.ground_actions.is_some());
            let csets = run_on(&init, goal, Algorithm::Astar, HeuristicKind::HMax, false);
            assert_eq!((csets.cost, csets.stats.initial_h), (truth.cost, hmax.stats.initial_h), "{init} / {goal}");
            let csets = run_on(&init, goal, Algorithm::LazyGbfs, HeuristicKind::HFF, false);
            assert_eq!(csets.stats.initial_h, hff.stats.initial_h, "{init} / {goal}: hFF on C-sets");
            assert_eq!(hmax.cost, truth.cost, "{init} / {goal}: A* with h^max is optimal");
            assert_eq!(hff.status == Status::Solved, truth.cost.is_some(), "{init} / {goal}: hFF's search");
            assert_eq!(h.is_finite(), hf.is_finite(), "{init} / {goal}: h^max and hFF see the same dead ends");
            match truth.cost {
                Some(c) => {
                    assert!(h <= c, "{init} / {goal}: h^max = {h} exceeds the true cost {c}");
                    exact += usize::from(h == c && c >= 2.0);
                }
                None => dead += usize::from(!h.is_finite()),
            }
        }
    }
    assert_eq!(states, 3 * 54);
    // A busy hand that holds nothing can never pick again: the negated fact proves it.
    let r = run("(busy) (on-table b)", "(holding b)", Algorithm::Astar, HeuristicKind::HMax);
    assert_eq!((r.status, r.stats.initial_h), (Status::Unsolvable, Some(f64::INFINITY)));
    assert!(dead > 0, "some dead ends are proved by the negated facts");
    assert!(exact > 0, "h^max is exact somewhere beyond one step");
}
