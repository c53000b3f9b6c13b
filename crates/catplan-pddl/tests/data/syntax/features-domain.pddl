; Hand-written domain that uses every construct the parser represents, including those a
; STRIPS translation refuses. It is syntax only: it is not a meaningful planning domain.
(define (domain Features)
  (:requirements :strips :typing :equality :negative-preconditions
                 :disjunctive-preconditions :existential-preconditions
                 :universal-preconditions :conditional-effects :action-costs)
  (:types truck crate - locatable
          depot distributor - place
          Locatable place)
  (:constants Home - depot lorry - (either truck crate))
  (:predicates (at ?x - locatable ?p - place)(clear ?x)
               (on ?x ?y - (either crate place)) (ready))
  (:functions (total-cost) - number (distance ?a ?b - place))
  (:action Drive
   :parameters (?t - truck ?from ?to - place)
   :precondition (and (at ?t ?from) (not (= ?from ?to))
                      (or (ready) (clear ?t))
                      (imply (clear ?t) (ready))
                      (exists (?c - crate) (at ?c ?from))
                      (forall (?c - crate) (not (on ?c ?t)))
                      (>= (distance ?from ?to) 0))
   :effect (and (at ?t ?to) (not (at ?t ?from))
                (forall (?c - crate) (when (on ?c ?t) (and (at ?c ?to) (not (at ?c ?from)))))
                (increase (total-cost) (distance ?from ?to))))
  (:action wait
   :parameters ()
   :precondition ()
   :effect (increase (total-cost) 1))
  (:derived (ready) (exists (?t - truck) (at ?t Home)))
  (:durative-action fly
   :parameters (?t - truck)
   :duration (= ?duration 5)
   :condition (at start (ready))
   :effect (at end (clear ?t)))
)
