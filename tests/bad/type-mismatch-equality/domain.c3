; A support compared with a pose can never be equal.
(define (domain mini)
  (:requirements :c3)
  (:variables
    (pose ?b - (either robot movable)) - pose   :world pose
    (on ?b - (either robot movable)) - body     :world support)
  (:contract fits-on
    :parameters (?b - (either robot movable) ?s - body ?p - pose)
    :provider within)
  (:contract reachable
    :parameters (?r - robot ?s - body ?from - pose ?to - pose)
    :provider motion)
  (:contract leap
    :parameters (?r - robot ?from - body ?to - body ?takeoff - pose ?landing - pose
                 ?max-height - real ?max-distance - real)
    :provider jump)
  (:sampler robot-spot
    :inputs (?r - robot ?s - body)
    :outputs (?p - pose)
    :provider placement
    :certified (fits-on ?r ?s ?p))
  (:action move
    :parameters (?r - robot ?s - body ?p - pose)
    :sample ((?p (robot-spot ?r ?s)))
    :requirement (and (= (on ?r) ?s)
                      (fits-on ?r ?s ?p)
                      (reachable ?r ?s (pose ?r) ?p))
    :effect (assign (pose ?r) ?p))
  (:action jump
    :parameters (?r - robot ?from - body ?to - body ?p - pose)
    :sample ((?p (robot-spot ?r ?to)))
    :requirement (and (= (on ?r) (pose ?r))
                      (leap ?r ?from ?to (pose ?r) ?p (max-jump-height ?r) (max-jump-distance ?r)))
    :effect (and (assign (on ?r) ?to)
                 (assign (pose ?r) ?p))))
