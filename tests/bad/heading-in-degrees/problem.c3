; A heading written in degrees (90): a warning with the value in radians; the problem still plans.
(define (problem toy)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (10 0) (10 6) (0 6)))
    (static step :on ground :z 0.5 :pose (3 3 90) :box (2 1))
    (robot minitaur :on ground :pose (1 3 0) :radius 0.25
           :max-jump-height 1 :max-jump-distance 1))
  (:goal (= (on minitaur) step)))
