; With the domain beside it: dash can never apply.
(define (problem go)
  (:domain walk)
  (:world
    (surface ground :box (10 10))
    (region there :on ground :polygon ((3 3) (4 3) (4 4) (3 4)))
    (robot r1 :on ground :pose (0 0 0) :radius 0.25 :max-jump-height 1 :max-jump-distance 1.5))
  (:init (= (target r1) none))
  (:goal (= (on r1) ground)))
