; A staircase of three movables among pillars: the goal platform (z = 4) stands in a corner
; of a room with six high pillars; the steps (z = 1, 2, 3; the middle one a disk) start on the
; far side of the pillars.

(define (problem stair-3-pillars)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (16 0) (16 12) (0 12)))
    (static pillar-1 :on ground :z 5 :pose (6 3 0) :disk 0.6)
    (static pillar-2 :on ground :z 5 :pose (6 9 0) :disk 0.6)
    (static pillar-3 :on ground :z 5 :pose (9 6 0) :disk 0.6)
    (static pillar-4 :on ground :z 5 :pose (11 2.5 0.4) :box (1 1))
    (static pillar-5 :on ground :z 5 :pose (11 9.5 0.4) :box (1 1))
    (static pillar-6 :on ground :z 5 :pose (3.5 6 0) :disk 0.5)
    (static goal :on ground :z 4 :pose (14.5 10.5 0) :box (2.5 2.5))
    (movable step-1 :on ground :z 1 :pose (2 2 0) :box (1.2 1.2))
    (movable step-2 :on ground :z 2 :pose (2 10 0) :disk 0.7)
    (movable step-3 :on ground :z 3 :pose (7.5 6 0) :box (1.2 1.2))
    (robot minitaur :on ground :pose (1 6 0) :radius 0.25 :max-jump-height 1 :max-jump-distance 1.5))
  (:goal (= (on minitaur) goal)))
