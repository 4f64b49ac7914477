; A U-shaped room and a staircase of non-box bodies: the goal platform (z = 3) inside the U
; needs two steps, a disk (z = 1) and a hexagon (z = 2), pushed into the U; a triangle (z = 1)
; stands in the mouth of the U.

(define (problem u-room-stairs)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (14 0) (14 10) (0 10)))
    (static u-walls :on ground :z 4
            :polygon ((6 1.5) (13 1.5) (13 8.5) (6 8.5) (6 7.5) (12 7.5) (12 2.5) (6 2.5)))
    (static goal :on ground :z 3 :pose (11 5 0) :box (1.4 2))
    (movable disk-step :on ground :z 1 :pose (2 2 0) :disk 0.6)
    (movable hexagon-step :on ground :z 2 :pose (2.5 8 0)
             :polygon ((0.7 0) (0.35 0.6) (-0.35 0.6) (-0.7 0) (-0.35 -0.6) (0.35 -0.6)))
    (movable triangle :on ground :z 1 :pose (6.8 4 0) :polygon ((-0.6 -0.5) (0.6 -0.5) (0 0.6)))
    (robot minitaur :on ground :pose (1 5 0) :radius 0.25 :max-jump-height 1 :max-jump-distance 1.5))
  (:goal (= (on minitaur) goal)))
