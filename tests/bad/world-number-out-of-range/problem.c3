; A body 1e300 m high: world numbers are at most 1e9 in magnitude.

(define (problem toy)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (10 0) (10 6) (0 6)))
    (static obstacle :on ground :z 1 :pose (4.5 3.8 0) :box (1.5 1.2))
    (static goal :on ground :z 1e300 :pose (8.5 3 0) :box (2 2))
    (movable cart :on ground :z 1 :pose (3 1.5 0) :box (1.2 1.2))
    (robot minitaur :on ground :pose (1 3 0) :radius 0.25
           :max-jump-height 1 :max-jump-distance 1.5))
  (:goal (= (on minitaur) goal)))
