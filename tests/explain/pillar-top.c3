; A pillar whose top is 0.53 m square, for a robot 0.5 m across: the robot fits on it with
; 15 mm to spare on each side, so no proof of "no plan" applies, but a landing spot drawn near its edge
; almost never leaves the disk inside the top. Every candidate of the landing sampler's key is
; rejected by the fact it certifies (`fits-on`, provider `within`).
(define (problem pillar-top)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (6 0) (6 4) (0 4)))
    (static pillar :on ground :z 0.5 :pose (4 2 0) :box (0.53 0.53))
    (robot minitaur :on ground :pose (1 2 0) :radius 0.25 :max-jump-height 1 :max-jump-distance 1.5))
  (:goal (= (on minitaur) pillar)))
