; A goal platform ringed by walls 3 m tall, 0.3 m from its edges: the robot cannot stand
; between a wall and the platform, and every jump onto the platform passes over a wall.
; Expected: infeasible.
(define (problem platform-ringed)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (10 0) (10 10) (0 10)))
    (static platform :on ground :z 0.5 :pose (6 6 0) :box (2 2))
    (static ring-w :on ground :z 3 :pose (4.6 6 0) :box (0.2 3))
    (static ring-e :on ground :z 3 :pose (7.4 6 0) :box (0.2 3))
    (static ring-s :on ground :z 3 :pose (6 4.6 0) :box (2.58 0.2))
    (static ring-n :on ground :z 3 :pose (6 7.4 0) :box (2.58 0.2))
    (robot minitaur :on ground :pose (2 2 0) :radius 0.25 :max-jump-height 1 :max-jump-distance 1.5))
  (:goal (= (on minitaur) platform)))
