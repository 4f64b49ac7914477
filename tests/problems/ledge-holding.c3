; A ledge to stand on while holding the cart: with `jump` free to carry a body
; (tests/domains/minitaur-jump-holding.c3), the search once grasped the cart and jumped onto the
; ledge holding it, and the validator accepted the plan. Both now refuse the jump.
(define (problem ledge-holding)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (8 0) (8 4) (0 4)))
    (static ledge :on ground :z 0.5 :pose (6.5 2 0) :box (2 3))
    (movable cart :on ground :z 0.5 :pose (3 2 0) :box (0.8 0.8))
    (robot minitaur :on ground :pose (1 2 0) :radius 0.25 :max-jump-height 1 :max-jump-distance 1.5))
  (:goal (and (= (on minitaur) ledge) (= (holding minitaur) cart))))
