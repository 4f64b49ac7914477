; Two separate surfaces 3 m apart; the Minitaur jumps at most 1.5 m. Expected: infeasible.
(define (problem island-far)
  (:domain minitaur)
  (:world
    (surface shore :z 0 :polygon ((0 0) (4 0) (4 4) (0 4)))
    (surface island :z 0 :polygon ((7 0) (10 0) (10 4) (7 4)))
    (region beach :on island :polygon ((8 1) (9 1) (9 3) (8 3)))
    (robot minitaur :on shore :pose (1 2 0) :radius 0.25 :max-jump-height 1 :max-jump-distance 1.5))
  (:goal (in-region minitaur (pose minitaur) beach)))
