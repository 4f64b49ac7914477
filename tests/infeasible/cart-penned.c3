; decided during search
; The toy problem's goal platform (z = 2) needs the cart (z = 1) as a step, but the cart stands
; in a closed pen of 3 m walls, roomy enough for it to be pushed about inside: the robot cannot get in to take hold of it, and no
; jump clears the walls. The proof before search takes the cart as movable anywhere, so it
; cannot decide; the search never holds the cart, and the refined proof fixes it where it
; stands. Expected: infeasible, found during search.
(define (problem cart-penned)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (10 0) (10 6) (0 6)))
    (static pen-south :on ground :z 3 :pose (3 0.4 0) :box (3.4 0.2))
    (static pen-north :on ground :z 3 :pose (3 3.6 0) :box (3.4 0.2))
    (static pen-west :on ground :z 3 :pose (1.4 2 0) :box (0.2 3))
    (static pen-east :on ground :z 3 :pose (4.6 2 0) :box (0.2 3))
    (static goal :on ground :z 2 :pose (8.5 3 0) :box (2 2))
    (movable cart :on ground :z 1 :pose (3 2 0) :box (1.2 1.2))
    (robot minitaur :on ground :pose (1 5 0) :radius 0.25 :max-jump-height 1 :max-jump-distance 1.5))
  (:goal (= (on minitaur) goal)))
