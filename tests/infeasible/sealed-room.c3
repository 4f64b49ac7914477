; The goal region is inside a room walled off on all four sides by walls 2 m tall, which no
; jump clears (the corners leave 1 cm gaps).  Expected: infeasible.
(define (problem sealed-room)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (10 0) (10 10) (0 10)))
    (static wall-w :on ground :z 2 :pose (6 7 0) :box (0.2 4.2))
    (static wall-e :on ground :z 2 :pose (9 7 0) :box (0.2 4.2))
    (static wall-s :on ground :z 2 :pose (7.5 5 0) :box (2.78 0.2))
    (static wall-n :on ground :z 2 :pose (7.5 9 0) :box (2.78 0.2))
    (region vault :on ground :polygon ((7 6) (8 6) (8 8) (7 8)))
    (robot minitaur :on ground :pose (2 2 0) :radius 0.25 :max-jump-height 1 :max-jump-distance 1.5))
  (:goal (in-region minitaur (pose minitaur) vault)))
