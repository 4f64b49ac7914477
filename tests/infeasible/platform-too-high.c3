; A platform 2 m high; the Minitaur jumps at most 1 m up. Expected: infeasible.
(define (problem platform-too-high)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (8 0) (8 4) (0 4)))
    (static platform :on ground :z 2 :pose (6 2 0) :box (2 2))
    (robot minitaur :on ground :pose (1 2 0) :radius 0.25 :max-jump-height 1 :max-jump-distance 1.5))
  (:goal (= (on minitaur) platform)))
