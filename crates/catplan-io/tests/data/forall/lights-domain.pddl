(define (domain lights)
  (:requirements :adl :typing :conditional-effects :universal-preconditions)
  (:types lamp room)
  (:predicates (on ?l - lamp) (in ?l - lamp ?r - room) (dark ?r - room) (broken ?l - lamp))
  (:action flip-room
    :parameters (?r - room)
    :precondition (dark ?r)
    :effect (and (not (dark ?r))
                 (forall (?l - lamp) (when (and (in ?l ?r) (not (broken ?l))) (on ?l)))))
  (:action all-off
    :parameters ()
    :precondition (and)
    :effect (forall (?l - lamp) (not (on ?l))))
  (:action darken
    :parameters (?r - room)
    :precondition (not (dark ?r))
    :effect (dark ?r)))
