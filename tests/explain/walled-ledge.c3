; A ledge behind a 3 m wall across the yard: a jump would pass over the wall, and the way round
; is a gap 0.503 m wide at the wall's north end (the disk fits with 1.5 mm to spare, so no proof
; of "no plan" applies; the global contract's 5 mm margin closes it).
(define (problem walled-ledge)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (10 0) (10 6) (0 6)))
    (static wall :on ground :z 3 :pose (6 2.7485 0) :box (0.3 5.497))
    (static ledge :on ground :z 0.5 :pose (6.75 3 0) :box (1.2 2))
    (robot minitaur :on ground :pose (1 3 0) :radius 0.25 :max-jump-height 1 :max-jump-distance 1.5))
  (:goal (= (on minitaur) ledge)))
