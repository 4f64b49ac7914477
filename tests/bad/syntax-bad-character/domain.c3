; `#` and `{` are not C3 syntax.
(define (domain mini)
  (:requirements :c3)
  (:variables
    (pose ?b - (either robot movable)) - pose   :world pose
    (on ?b - (either robot movable)) - body     :world support)
  (:contract fits-on
    :parameters (?b - (either robot movable) ?s - body ?p - pose)
    :provider #within))
