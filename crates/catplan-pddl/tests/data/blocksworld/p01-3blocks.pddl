(define (problem blocks-4-3)
  (:domain blocks)
  (:objects b1 b2 b3)
  (:init
    (handempty)
    (ontable b3)
    (on b2 b3)
    (ontable b1)
    (clear b1)
    (clear b2)
  )
  (:goal
    (and
      (on b1 b2)
      (on b3 b1)
    )
  )
)
