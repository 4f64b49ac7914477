; The goal platform is 3 units high, the robot jumps 1 and there is nothing to climb on:
; impossible, and provably so without any geometry search.
(define (problem toy)
  (:domain minitaur)
  (:world
    (surface ground :z 0 :polygon ((0 0) (10 0) (10 6) (0 6)))
    (static goal :on ground :z 3 :pose (8.5 3 0) :box (2 2))
    (robot minitaur :on ground :pose (1 3 0) :radius 0.25
           :max-jump-height 1 :max-jump-distance 1))
  (:goal (= (on minitaur) goal)))
