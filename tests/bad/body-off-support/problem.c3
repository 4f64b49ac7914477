; The goal platform hangs over the edge of the ground, and the robot starts off it.
(define (problem toy)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (10 0) (10 6) (0 6)))
    (static goal :on ground :z 1 :pose (9.5 3 0) :box (2 2))
    (robot minitaur :on ground :pose (-1 3 0) :radius 0.25
           :max-jump-height 1 :max-jump-distance 1))
  (:goal (= (on minitaur) goal)))
