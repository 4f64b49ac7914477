; The goal region is 0.4 m square; the robot's disk is 0.5 m across. Expected: infeasible.
(define (problem region-too-small)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (6 0) (6 4) (0 4)))
    (region spot :on ground :polygon ((4 2) (4.4 2) (4.4 2.4) (4 2.4)))
    (robot minitaur :on ground :pose (1 2 0) :radius 0.25 :max-jump-height 1 :max-jump-distance 1.5))
  (:goal (in-region minitaur (pose minitaur) spot)))
