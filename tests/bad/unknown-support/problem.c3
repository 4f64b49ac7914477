; `grond` is a typo for `ground`.
(define (problem toy)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (10 0) (10 6) (0 6)))
    (movable cart :on grond :z 1 :pose (3 1.5 0) :box (1.2 1.2))
    (robot minitaur :on ground :pose (1 3 0) :radius 0.25
           :max-jump-height 1 :max-jump-distance 1))
  (:goal (= (on minitaur) cart)))
