; The ground's vertices are collinear (no area), the obstacle's box has zero width and the
; goal repeats a vertex.
(define (problem toy)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (5 0) (10 0)))
    (static obstacle :on ground :z 1 :pose (4.5 3.8 0) :box (0 1.2))
    (static goal :on ground :z 2 :polygon ((7 2) (9 2) (9 2) (9 4) (7 4)))
    (robot minitaur :on ground :pose (1 3 0) :radius 0.25
           :max-jump-height 1 :max-jump-distance 1))
  (:goal (= (on minitaur) goal)))
