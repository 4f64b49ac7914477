; The robot has a negative radius and no `:max-jump-distance`.
(define (problem toy)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (10 0) (10 6) (0 6)))
    (robot minitaur :on ground :pose (1 3 0) :radius -0.25
           :max-jump-height 1))
  (:goal (= (on minitaur) ground)))
