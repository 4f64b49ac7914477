; A long goal strip, 6 m by 0.45 m: large in area, too narrow for the 0.5 m disk.
; Expected: infeasible.
(define (problem region-thin)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (8 0) (8 4) (0 4)))
    (region strip :on ground :polygon ((1 3) (7 3) (7 3.45) (1 3.45)))
    (robot minitaur :on ground :pose (1 1 0) :radius 0.25 :max-jump-height 1 :max-jump-distance 1.5))
  (:goal (in-region minitaur (pose minitaur) strip)))
