; A file holds exactly one definition.
(define (domain mini)
  (:requirements :c3)
  (:variables
    (pose ?b - (either robot movable)) - pose   :world pose
    (on ?b - (either robot movable)) - body     :world support))
(define (domain other)
  (:requirements :c3))
