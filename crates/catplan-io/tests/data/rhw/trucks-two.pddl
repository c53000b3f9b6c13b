(define (problem two-trucks) (:domain trucks)
  (:objects l1 l2 - loc t1 t2 - truck p - pkg)
  (:init (at t1 l1) (at t2 l1) (at p l1) (road l1 l2) (road l2 l1))
  (:goal (at p l2)))
