; `dash` needs (= (target ?r) ?g), which nothing ever assigns: W0006 (the goal is reachable by `move`).
(define (domain walk)
  (:variables
    (pose ?b - robot) - pose :world pose
    (on ?b - robot) - body   :world support
    (target ?r - robot) - (either region none))
  (:contract fits  :parameters (?r - robot ?s - body ?p - pose) :provider within)
  (:contract reach :parameters (?r - robot ?s - body ?a - pose ?b - pose) :provider motion)
  (:sampler spot :inputs (?r - robot ?s - body) :outputs (?p - pose)
    :provider placement :certified (fits ?r ?s ?p))
  (:sampler spare :inputs (?r - robot ?s - body) :outputs (?p - pose) ; c3c: allow(W0002) (an inline allow: not reported)
    :provider placement :certified (fits ?r ?s ?p))
  (:action move
    :parameters (?r - robot ?s - body ?p - pose)
    :sample ((?p (spot ?r ?s)))
    :requirement (and (= (on ?r) ?s) (reach ?r ?s (pose ?r) ?p))
    :effect (assign (pose ?r) ?p))
  (:action dash
    :parameters (?r - robot ?s - body ?g - region ?p - pose)
    :sample ((?p (spot ?r ?s)))
    :requirement (and (= (on ?r) ?s) (= (target ?r) ?g) (reach ?r ?s (pose ?r) ?p))
    :effect (and (assign (pose ?r) ?p) (assign (target ?r) none))))
