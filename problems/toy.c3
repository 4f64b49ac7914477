; The paper's toy problem (Fig. 2(c)): the goal platform (z = 2) is out of reach of a jump
; from the ground (z = 0) and too far from the obstacle (z = 1): the robot jumps at most 1 unit
; up (and 1.5 across), so it must push the cart (z = 1) next to the platform, jump onto the cart,
; then onto the goal.

(define (problem toy)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (10 0) (10 6) (0 6)))
    (static obstacle :on ground :z 1 :pose (4.5 3.8 0) :box (1.5 1.2))
    (static goal :on ground :z 2 :pose (8.5 3 0) :box (2 2))
    (movable cart :on ground :z 1 :pose (3 1.5 0) :box (1.2 1.2))
    (robot minitaur :on ground :pose (1 3 0) :radius 0.25 :max-jump-height 1 :max-jump-distance 1.5))
  (:goal (= (on minitaur) goal)))
