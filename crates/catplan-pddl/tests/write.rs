//! The exact text the writer produces for small trees.

use catplan_pddl::{parse_domain, parse_problem, write_domain, write_problem};

#[test]
fn domain_text() {
    let src = "(define (domain Move) (:requirements :strips :typing :action-costs)
      (:types room - place Ball) (:constants hall - room)
      (:predicates (at ?b - ball ?p - place) (free))
      (:functions (total-cost) - number)
      (:action MOVE :parameters (?b - ball ?from ?to - place)
        :precondition (and (at ?b ?from) (not (= ?from ?to)))
        :effect (and (at ?b ?to) (not (at ?b ?from)) (when (free) (free))
                     (increase (total-cost) 1)))
      (:derived (free) (at hall hall)))";
    let expected = "\
(define (domain Move)
  (:requirements :strips :typing :action-costs)
  (:types room - place Ball)
  (:constants hall - room)
  (:predicates
    (at ?b - ball ?p - place)
    (free))
  (:functions
    (total-cost) - number)
  (:derived (free) (at hall hall))
  (:action MOVE
    :parameters (?b - ball ?from ?to - place)
    :precondition (and
      (at ?b ?from)
      (not (= ?from ?to)))
    :effect (and
      (at ?b ?to)
      (not (at ?b ?from))
      (when (free) (free))
      (increase (total-cost) 1)))
)
";
    assert_eq!(write_domain(&parse_domain(src).unwrap()), expected);
}

#[test]
fn problem_text() {
    let src = "(define (problem p1) (:domain move) (:objects b1 b2 - ball r1 - room x)
      (:init (at b1 r1) (= (total-cost) 0)) (:goal (at b1 hall)) (:metric minimize (total-cost)))";
    let expected = "\
(define (problem p1)
  (:domain move)
  (:objects
    b1 b2 - ball
    r1 - room
    x)
  (:init
    (at b1 r1)
    (= (total-cost) 0))
  (:goal (at b1 hall))
  (:metric minimize (total-cost))
)
";
    assert_eq!(write_problem(&parse_problem(src).unwrap()), expected);
}

/// An untyped entry before a typed group must keep its explicit `- object`, or it would take
/// the next group's type.
#[test]
fn default_type_is_written_when_a_typed_group_follows() {
    let src = "(define (problem p) (:domain d) (:objects a - object b - ball))";
    let text = write_problem(&parse_problem(src).unwrap());
    assert!(text.contains("    a - object\n    b - ball)"), "{text}");
}
