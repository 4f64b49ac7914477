; A staircase of two movables: the goal platform (z = 3) is two jumps higher than the robot
; can make (1 up, 1.5 across): push the low step (z = 1) and the high step (z = 2) into a
; staircase against the platform, then climb ground -> low -> high -> goal.

(define (problem stair-2)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (12 0) (12 8) (0 8)))
    (static goal :on ground :z 3 :pose (10.5 4 0) :box (2 3))
    (movable low-step :on ground :z 1 :pose (3 2 0) :box (1.2 1.2))
    (movable high-step :on ground :z 2 :pose (5 6 0) :box (1.2 1.2))
    (robot minitaur :on ground :pose (1 4 0) :radius 0.25 :max-jump-height 1 :max-jump-distance 1.5))
  (:goal (= (on minitaur) goal)))
