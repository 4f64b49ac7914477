; Two rooms joined by a doorway 0.4 m wide; the robot's disk is 0.5 m across and there is no
; movable body. Expected: infeasible (the far room is another freespace component).
(define (problem doorway-narrow)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (10 0) (10 4) (0 4)))
    (static wall-south :on ground :z 1 :pose (5 0.9 0) :box (0.2 1.8))
    (static wall-north :on ground :z 1 :pose (5 3.1 0) :box (0.2 1.8))
    (region east-room :on ground :polygon ((7 1) (9 1) (9 3) (7 3)))
    (robot minitaur :on ground :pose (2 2 0) :radius 0.25 :max-jump-height 0.5
           :max-jump-distance 1.5))
  (:goal (in-region minitaur (pose minitaur) east-room)))
