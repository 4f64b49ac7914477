; A ledge behind a 3 m wall that spans the yard: the only way onto the ledge would be a jump
; over the wall, which no Minitaur can do. Expected: no plan.
(define (problem jump-wall)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (8 0) (8 4) (0 4)))
    (static wall :on ground :z 3 :pose (5.4 2 0) :box (0.2 4))
    (static ledge :on ground :z 0.5 :pose (7 2 0) :box (2 4))
    (robot minitaur :on ground :pose (1 2 0) :radius 0.25 :max-jump-height 1 :max-jump-distance 1.5))
  (:goal (= (on minitaur) ledge)))
