; `:pos` is not an attribute of a body (`:pose` is); a robot does not take `:z`.
(define (problem toy)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (10 0) (10 6) (0 6)))
    (static goal :on ground :z 1 :pos (8.5 3 0) :box (2 2))
    (robot minitaur :on ground :z 0 :pose (1 3 0) :radius 0.25
           :max-jump-height 1 :max-jump-distance 1))
  (:goal (= (on minitaur) goal)))
