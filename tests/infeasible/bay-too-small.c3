; A 1 m cart to be pushed into a 0.8 m bay. Expected: infeasible.
(define (problem bay-too-small)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (8 0) (8 4) (0 4)))
    (movable cart :on ground :z 0.6 :pose (3 2 0) :box (1 1))
    (region bay :on ground :polygon ((6 1.6) (6.8 1.6) (6.8 2.4) (6 2.4)))
    (robot minitaur :on ground :pose (1 2 0) :radius 0.25 :max-jump-height 1 :max-jump-distance 1.5))
  (:goal (in-region cart (pose cart) bay)))
