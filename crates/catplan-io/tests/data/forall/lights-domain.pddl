(define (domain lights)
  (:requirements :adl :typing)
  (:types lamp room)
  (:predicates (on ?l - lamp) (in ?l - lamp ?r - room) (dark ?r - room) (broken ?l - lamp))
  (:action flip-room
    :parameters (?r - room)
    :precondition (dark ?r)
    :effect (and (not (dark ?r))
                 (forall (?l - lamp) (when (and (in ?l ?r) (not (broken ?l))) (on ?l)))))
  (:action all-off
    :parameters ()
    :effect (forall (?l - lamp) (not (on ?l))))
  (:action darken
    :parameters (?r - room)
    :effect (dark ?r)))
