; A problem passed where the domain is expected.
(define (problem toy)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :box (10 6))
    (robot minitaur :on ground :pose (1 3 0) :radius 0.25
           :max-jump-height 1 :max-jump-distance 1))
  (:goal (= (on minitaur) ground)))
