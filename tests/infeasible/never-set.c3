; domain: domains/charging.c3
; Pocket the key: `take-key` is the only action that writes `carrying`, and it reads
; `(key-of minitaur)`, which nothing sets. Expected: infeasible.
(define (problem never-set)
  (:domain charging)
  (:world
    (surface ground :z 0 :polygon ((0 0) (6 0) (6 4) (0 4)))
    (movable key :on ground :z 0.1 :pose (4 2 0) :box (0.1 0.1))
    (robot minitaur :on ground :pose (1 2 0) :radius 0.25 :max-jump-height 1 :max-jump-distance 1.5))
  (:init (= (charged-at minitaur) none) (= (carrying minitaur) none))
  (:goal (= (carrying minitaur) key)))
