(define (problem p) (:domain lights)
  (:objects a b c d - lamp r1 r2 - room)
  (:init (in a r1) (in b r1) (in c r2) (in d r2) (broken d) (dark r1) (on d))
  (:goal (and (on a) (on b) (on c) (not (on d)))))
