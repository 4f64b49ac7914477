; A cart standing 2 cm from the room's south wall, to be pushed along the wall into the bay at
; the east end. The disk enclosing the robot and the cart (radius about 0.74 m) never fits within
; 0.74 m of the wall, so the paper's disk model (`domains/minitaur.c3`) proves this
; infeasible; the shape model of `domains/minitaur-shape.c3` pushes the cart along the wall.
(define (problem cart-wall)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (8 0) (8 4) (0 4)))
    (movable cart :on ground :z 0.5 :pose (2 0.32 0) :box (1.2 0.6))
    (region bay :on ground :polygon ((5 0) (7.9 0) (7.9 0.75) (5 0.75)))
    (robot minitaur :on ground :pose (4 2.5 0) :radius 0.25 :max-jump-height 1
           :max-jump-distance 1.5))
  (:goal (in-region cart (pose cart) bay)))
