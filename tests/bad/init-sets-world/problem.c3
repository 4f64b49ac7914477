; `:init` cannot set a world-bound variable: the pose comes from the world entry.
(define (problem toy)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (10 0) (10 6) (0 6)))
    (static goal :on ground :z 1 :pose (8.5 3 0) :box (2 2))
    (robot minitaur :on ground :pose (1 3 0) :radius 0.25
           :max-jump-height 1 :max-jump-distance 1))
  (:init (= (pose minitaur) (2 3 0)))
  (:goal (= (on minitaur) goal)))
