; An action over three bodies that no requirement narrows at compile time: with the problem's
; 101 bodies, 101^3 = 1,030,301 bindings to examine, more than the grounding cap (E0206).
(define (domain triples)
  (:requirements :c3)
  (:variables
    (pose ?b - robot) - pose :world pose
    (on ?b - robot) - body :world support)
  (:action hop
    :parameters (?r - robot ?a - body ?b - body ?c - body)
    :requirement (and (= (on ?r) ?a) (= ?a ?b) (= ?b ?c))
    :effect (assign (on ?r) ?c)))
