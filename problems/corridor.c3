; A corridor: a high wall splits the ground, and the only way through is a doorway 0.7 wide for a
; robot 0.5 wide. Two pillars stand in front of the doorway. The goal platform (z = 0.8) is on
; the far side. The direct route needs the narrow passage: one walk for the global contract
; (same freespace component), several straight segments lined up with the doorway for the local one.

(define (problem corridor)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (12 0) (12 6) (0 6)))
    ; the wall at x = 6, from y = 0 to 2.65 and from 3.35 to 6 (too high to jump onto)
    (static wall-south :on ground :z 2 :polygon ((5.8 0) (6.2 0) (6.2 2.65) (5.8 2.65)))
    (static wall-north :on ground :z 2 :polygon ((5.8 3.35) (6.2 3.35) (6.2 6) (5.8 6)))
    (static pillar-a :on ground :z 2 :pose (4.2 3.6 0) :disk 0.5)
    (static pillar-b :on ground :z 2 :pose (4.2 2.0 0) :disk 0.5)
    (static crate :on ground :z 2 :pose (8 2.4 0.4) :box (1 1))
    (movable cart :on ground :z 0.5 :pose (2.5 4.5 0) :box (1 0.8))
    (static goal :on ground :z 0.8 :pose (10.5 4.5 0) :box (1.6 1.6))
    (robot minitaur :on ground :pose (1 1 0) :radius 0.25 :max-jump-height 1 :max-jump-distance 1.5))
  (:goal (= (on minitaur) goal)))
