; The narrow doorway again, with a cart in the west room: pushing the cart cannot widen a gap
; between two static walls. Expected: infeasible.
(define (problem doorway-narrow-cart)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (10 0) (10 4) (0 4)))
    (static wall-south :on ground :z 1 :pose (5 0.9 0) :box (0.2 1.8))
    (static wall-north :on ground :z 1 :pose (5 3.1 0) :box (0.2 1.8))
    (movable cart :on ground :z 0.6 :pose (3 1 0) :box (0.6 0.6))
    (region east-room :on ground :polygon ((7 1) (9 1) (9 3) (7 3)))
    (robot minitaur :on ground :pose (1.5 2.5 0) :radius 0.25 :max-jump-height 0.5
           :max-jump-distance 1.5))
  (:goal (in-region minitaur (pose minitaur) east-room)))
