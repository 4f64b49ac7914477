; An L-shaped room whose arms are 1.3 m wide: the cart (1.2 m across the arm) must be pushed
; round the bend from the east arm into the north arm. The disk enclosing the cart alone
; (radius 0.67 m) fits in neither arm, so the disk model (`domains/minitaur.c3`) proves
; this infeasible; the shape model of `domains/minitaur-shape.c3` turns the pair in the bend.
(define (problem l-bend)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (8 0) (8 1.3) (1.3 1.3) (1.3 8) (0 8)))
    (movable cart :on ground :z 0.5 :pose (5 0.65 0) :box (0.6 1.2))
    (region bay :on ground :polygon ((0 5) (1.3 5) (1.3 7.9) (0 7.9)))
    (robot minitaur :on ground :pose (7.2 0.65 0) :radius 0.25 :max-jump-height 1
           :max-jump-distance 1.5))
  (:goal (in-region cart (pose cart) bay)))
