; decided during search
; A crate to be pushed onto the dock, but it stands in a room walled on all four sides with no
; door: the robot, outside, can never touch it. The crate is small enough to be pushed in
; the room, and the dock is large enough for it, so the proof before search cannot decide; the
; search never holds the crate, and the refined proof finds that it never moves.
; Expected: infeasible, found during search.
(define (problem crate-sealed)
  (:domain minitaur)
  (:world
    (surface floor :z 0 :polygon ((0 0) (12 0) (12 6) (0 6)))
    (static wall-south :on floor :z 1.5 :pose (7 1 0) :box (4.2 0.2))
    (static wall-north :on floor :z 1.5 :pose (7 5 0) :box (4.2 0.2))
    (static wall-west :on floor :z 1.5 :pose (5 3 0) :box (0.2 3.8))
    (static wall-east :on floor :z 1.5 :pose (9 3 0) :box (0.2 3.8))
    (movable crate :on floor :z 0.4 :pose (7 3 0) :box (0.6 0.6))
    (region dock :on floor :polygon ((1 1) (3 1) (3 3) (1 3)))
    (robot minitaur :on floor :pose (1 5 0) :radius 0.25 :max-jump-height 1 :max-jump-distance 1.5))
  (:goal (in-region crate (pose crate) dock)))
