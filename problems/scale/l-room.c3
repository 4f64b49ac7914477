; An L-shaped room with three non-box bodies: the goal platform (z = 2) is at the end of the
; east arm, the robot and the only useful step (a pentagon, z = 1) in the north arm; a disk
; (z = 0.5) and a triangle (z = 1) stand in the corridor.

(define (problem l-room)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (12 0) (12 4) (4 4) (4 12) (0 12)))
    (static goal :on ground :z 2 :pose (10.5 2 0) :box (2 2.4))
    (movable pentagon :on ground :z 1 :pose (2 9.5 0)
             :polygon ((0.7 0) (0.22 0.67) (-0.57 0.41) (-0.57 -0.41) (0.22 -0.67)))
    (movable disk :on ground :z 0.5 :pose (2 5.5 0) :disk 0.5)
    (movable triangle :on ground :z 1 :pose (6.5 2.5 0) :polygon ((-0.6 -0.5) (0.6 -0.5) (0 0.6)))
    (robot minitaur :on ground :pose (2 11 0) :radius 0.25 :max-jump-height 1 :max-jump-distance 1.5))
  (:goal (= (on minitaur) goal)))
