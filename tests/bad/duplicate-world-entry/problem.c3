; Two bodies named `cart`, and `:z` given twice.
(define (problem toy)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (10 0) (10 6) (0 6)))
    (movable cart :on ground :z 1 :pose (3 1.5 0) :box (1.2 1.2))
    (movable cart :on ground :z 1 :z 2 :pose (6 1.5 0) :box (1.2 1.2))
    (robot minitaur :on ground :pose (1 3 0) :radius 0.25
           :max-jump-height 1 :max-jump-distance 1))
  (:goal (= (on minitaur) cart)))
