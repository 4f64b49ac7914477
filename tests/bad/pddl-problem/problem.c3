; A classical PDDL problem given with the shipped domain: one E0010.
(define (problem b3)
  (:domain blocks)
  (:objects a b c - block)
  (:init (clear a) (ontable a) (on b c) (handempty))
  (:goal (and (on a b))))
