; A world with no robot.
(define (problem toy)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (10 0) (10 6) (0 6))))
  (:goal (= (on cart) ground)))
