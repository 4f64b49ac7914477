; An L-shaped room and a staircase of non-box bodies: the goal platform (z = 3) at the end of
; the east arm needs a disk (z = 1) and a hexagon (z = 2) from the north arm pushed round the
; corner into a staircase; a triangle (z = 1) stands in the corner.

(define (problem l-room-stairs)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (13 0) (13 4.5) (4.5 4.5) (4.5 13) (0 13)))
    (static goal :on ground :z 3 :pose (11.5 2.25 0) :box (2 2.5))
    (movable disk-step :on ground :z 1 :pose (1.5 10 0) :disk 0.6)
    (movable hexagon-step :on ground :z 2 :pose (3 7.5 0)
             :polygon ((0.7 0) (0.35 0.6) (-0.35 0.6) (-0.7 0) (-0.35 -0.6) (0.35 -0.6)))
    (movable triangle :on ground :z 1 :pose (3.5 3.5 0) :polygon ((-0.6 -0.5) (0.6 -0.5) (0 0.6)))
    (robot minitaur :on ground :pose (2 12 0) :radius 0.25 :max-jump-height 1 :max-jump-distance 1.5))
  (:goal (= (on minitaur) goal)))
