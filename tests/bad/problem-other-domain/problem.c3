; This problem is written for a domain called `quadruped`, not `minitaur`.
(define (problem toy)
  (:domain quadruped)
  (:world
    (surface ground :z 0 :box (10 6) :pose (5 3 0))
    (robot minitaur :on ground :pose (1 3 0) :radius 0.25
           :max-jump-height 1 :max-jump-distance 1))
  (:goal (= (on minitaur) ground)))
