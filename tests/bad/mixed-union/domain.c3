; A union that mixes an object type with a continuous one: `(either robot pose)`.
(define (domain mini)
  (:requirements :c3)
  (:variables
    (pose ?b - (either robot movable)) - pose   :world pose
    (on ?b - (either robot movable)) - body     :world support
    (marker ?b - (either robot pose)) - pose)
  (:contract fits-on
    :parameters (?b - (either robot movable) ?s - body ?p - pose)
    :provider within)
  (:sampler robot-spot
    :inputs (?r - robot ?s - body)
    :outputs (?p - pose)
    :provider placement
    :certified (fits-on ?r ?s ?p))
  (:action move
    :parameters (?r - robot ?s - body ?p - pose)
    :sample ((?p (robot-spot ?r ?s)))
    :requirement (and (= (on ?r) ?s)
                      (fits-on ?r ?s ?p))
    :effect (assign (pose ?r) ?p)))
