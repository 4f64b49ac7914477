; A robot whose only way to the goal platform is a doorway 0.503 m wide: its disk (0.5 m) fits
; with 1.5 mm to spare, so no proof of "no plan" applies (docs/infeasibility.md), but the global
; contract's 5 mm margin closes the doorway and a local sweep must pass within 1.5 mm of its middle.
(define (problem narrow-door)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (12 0) (12 6) (0 6)))
    (static wall-south :on ground :z 3 :pose (6 1.4 0) :box (0.4 2.8))
    (static wall-north :on ground :z 3 :pose (6 4.6515 0) :box (0.4 2.697))
    (static goal :on ground :z 0.5 :pose (10 3 0) :box (1.5 1.5))
    (robot minitaur :on ground :pose (1 3 0) :radius 0.25 :max-jump-height 1 :max-jump-distance 1.5))
  (:goal (= (on minitaur) goal)))
