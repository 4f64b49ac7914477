; Inline allow comments that name no warning: an unknown code, an error, a misspelt directive (E0009 each); the W0002 is still reported.
(define (domain walk)
  (:variables
    (pose ?b - robot) - pose :world pose
    (on ?b - robot) - body   :world support)
  (:contract fits  :parameters (?r - robot ?s - body ?p - pose) :provider within)
  (:contract reach :parameters (?r - robot ?s - body ?a - pose ?b - pose) :provider motion)
  (:sampler spot :inputs (?r - robot ?s - body) :outputs (?p - pose)
    :provider placement :certified (fits ?r ?s ?p))
  ; c3c: allow(W0020, E0106)
  (:sampler spare :inputs (?r - robot ?s - body) :outputs (?p - pose)
    :provider placement :certified (fits ?r ?s ?p))
  (:action move ; c3c: alow(W0003)
    :parameters (?r - robot ?s - body ?p - pose)
    :sample ((?p (spot ?r ?s)))
    :requirement (and (= (on ?r) ?s) (reach ?r ?s (pose ?r) ?p))
    :effect (assign (pose ?r) ?p)))
