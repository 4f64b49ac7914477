; A domain passed where the problem is expected.
(define (domain minitaur)
  (:requirements :c3))
