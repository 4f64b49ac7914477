; A doorway 0.49 m wide for a disk 0.5 m across: one centimetre too narrow, in either contract
; mode. Expected: infeasible.
(define (problem doorway-gap-049)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (10 0) (10 4) (0 4)))
    (static wall-south :on ground :z 1 :pose (5 0.8775 0) :box (0.2 1.755))
    (static wall-north :on ground :z 1 :pose (5 3.1225 0) :box (0.2 1.755))
    (region east-room :on ground :polygon ((7 1) (9 1) (9 3) (7 3)))
    (robot minitaur :on ground :pose (2 2 0) :radius 0.25 :max-jump-height 0.5
           :max-jump-distance 1.5))
  (:goal (in-region minitaur (pose minitaur) east-room)))
