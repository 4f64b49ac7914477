; A staircase of three movables: the goal platform (z = 4) needs steps of z = 1, 2 and 3 pushed
; into a staircase against it; they start spread over the room.

(define (problem stair-3)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (14 0) (14 10) (0 10)))
    (static goal :on ground :z 4 :pose (12.5 5 0) :box (2 3))
    (movable step-1 :on ground :z 1 :pose (3 2 0) :box (1.2 1.2))
    (movable step-2 :on ground :z 2 :pose (3 8 0) :box (1.2 1.2))
    (movable step-3 :on ground :z 3 :pose (7 5 0) :box (1.2 1.2))
    (robot minitaur :on ground :pose (1 5 0) :radius 0.25 :max-jump-height 1 :max-jump-distance 1.5))
  (:goal (= (on minitaur) goal)))
