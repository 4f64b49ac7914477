; A staircase of two movables behind a wall: both steps start west of a high wall with one
; doorway 2.6 m wide; the goal platform (z = 3) is east of it. Push both steps through the
; doorway into a staircase, then climb. Two pillars stand in the west half.

(define (problem stair-2-doorway)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (14 0) (14 10) (0 10)))
    (static wall-south :on ground :z 4 :polygon ((7 0) (7.5 0) (7.5 3.7) (7 3.7)))
    (static wall-north :on ground :z 4 :polygon ((7 6.3) (7.5 6.3) (7.5 10) (7 10)))
    (static pillar-a :on ground :z 4 :pose (4 3 0) :disk 0.5)
    (static pillar-b :on ground :z 4 :pose (4.5 7.5 0) :disk 0.5)
    (static goal :on ground :z 3 :pose (12.5 5 0) :box (2 3))
    (movable low-step :on ground :z 1 :pose (2 2 0) :box (1.2 1.2))
    (movable high-step :on ground :z 2 :pose (2.5 8 0) :box (1.2 1.2))
    (robot minitaur :on ground :pose (1 5 0) :radius 0.25 :max-jump-height 1 :max-jump-distance 1.5))
  (:goal (= (on minitaur) goal)))
