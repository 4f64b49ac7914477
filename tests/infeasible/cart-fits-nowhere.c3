; A corridor 1.2 m wide and a cart 1 m square: the disk enclosing the robot and the cart is at
; least 1.41 m across, so the cart cannot be pushed anywhere. Expected: infeasible.
(define (problem cart-fits-nowhere)
  (:domain minitaur)
  (:world
    (surface corridor :z 0 :polygon ((0 0) (12 0) (12 1.2) (0 1.2)))
    (movable cart :on corridor :z 0.6 :pose (3 0.6 0) :box (1 1))
    (region bay :on corridor :polygon ((8 0.05) (10 0.05) (10 1.15) (8 1.15)))
    (robot minitaur :on corridor :pose (1 0.6 0) :radius 0.25 :max-jump-height 1
           :max-jump-distance 1.5))
  (:goal (in-region cart (pose cart) bay)))
