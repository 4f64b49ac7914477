; A U-shaped room with three non-box bodies: high walls (z = 4) open to the west enclose the
; goal platform (z = 2). The only step high enough (a disk, z = 1) is outside; a triangle
; (z = 1) and a hexagon (z = 0.5) stand near the mouth of the U.

(define (problem u-room)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (12 0) (12 10) (0 10)))
    (static u-walls :on ground :z 4
            :polygon ((6 2) (11 2) (11 8) (6 8) (6 6.8) (10 6.8) (10 3.2) (6 3.2)))
    (static goal :on ground :z 2 :pose (9 5 0) :box (1.4 2))
    (movable disk-step :on ground :z 1 :pose (2 2 0) :disk 0.6)
    (movable triangle :on ground :z 1 :pose (4 8 0) :polygon ((-0.7 -0.6) (0.7 -0.6) (0 0.7)))
    (movable hexagon :on ground :z 0.5 :pose (4.5 4 0)
             :polygon ((0.6 0) (0.3 0.52) (-0.3 0.52) (-0.6 0) (-0.3 -0.52) (0.3 -0.52)))
    (robot minitaur :on ground :pose (1 5 0) :radius 0.25 :max-jump-height 1 :max-jump-distance 1.5))
  (:goal (= (on minitaur) goal)))
