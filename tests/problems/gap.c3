; Two platforms of the same height (z = 2) on the ground, 1.6 apart edge to edge: wider than the
; robot's max-jump-distance (1), and with the robot's radius (0.25) a jump between them spans at
; least 2.1, still under 2.5. The robot starts on the west platform and must reach the east one.
; There is no cart, and the ground is 2 below the platforms, out of the robot's jump height, so
; with the plain minitaur domain the problem is infeasible; tests/variant_domain.rs solves it
; with the `jump-across` action of tests/domains/minitaur-jump-across.c3.
(define (problem gap)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (10 0) (10 4) (0 4)))
    (static west :on ground :z 2 :pose (2 2 0) :box (2 2))
    (static east :on ground :z 2 :pose (5.6 2 0) :box (2 2))
    (robot minitaur :on west :pose (2 2 0) :radius 0.25 :max-jump-height 1 :max-jump-distance 1))
  (:goal (= (on minitaur) east)))
