; A cart parked in a niche 1.4 m wide and 0.8 m deep in the room's north wall, to be pulled out
; and pushed to the bay in the room. The disk enclosing the cart alone (radius 0.67 m) does not
; fit in the niche, so the disk model (`domains/minitaur.c3`) proves this infeasible; the
; shape model of `domains/minitaur.c3` pulls the cart straight out.
(define (problem cart-niche)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (8 0) (8 5) (4.4 5) (4.4 5.8) (3 5.8) (3 5) (0 5)))
    (movable cart :on ground :z 0.5 :pose (3.7 5.45 0) :box (1.2 0.6))
    (region bay :on ground :polygon ((5 1) (7 1) (7 3) (5 3)))
    (robot minitaur :on ground :pose (1 1 0) :radius 0.25 :max-jump-height 1 :max-jump-distance 1.5))
  (:goal (in-region cart (pose cart) bay)))
