; domain: domains/charging.c3
; The robot must end up charged, but the world has no charger. Expected: infeasible.
(define (problem charger-missing)
  (:domain charging)
  (:world
    (surface ground :z 0 :polygon ((0 0) (6 0) (6 4) (0 4)))
    (robot minitaur :on ground :pose (1 2 0) :radius 0.25 :max-jump-height 1 :max-jump-distance 1.5))
  (:init (= (charged-at minitaur) none) (= (carrying minitaur) none))
  (:goal (not (= (charged-at minitaur) none))))
