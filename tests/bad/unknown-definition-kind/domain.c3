; `domian` is a typo for `domain`.
(define (domian mini)
  (:requirements :c3))
