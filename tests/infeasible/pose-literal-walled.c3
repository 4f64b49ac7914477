; An exact pose as the goal, in a room the robot cannot enter (a doorway 0.3 m wide).
; Expected: infeasible (and lint's warning to use `in-region`).
(define (problem pose-literal-walled)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (10 0) (10 4) (0 4)))
    (static wall-south :on ground :z 1 :pose (5 0.925 0) :box (0.2 1.85))
    (static wall-north :on ground :z 1 :pose (5 3.075 0) :box (0.2 1.85))
    (robot minitaur :on ground :pose (2 2 0) :radius 0.25 :max-jump-height 0.5
           :max-jump-distance 1.5))
  (:goal (= (pose minitaur) (8 2 0))))
