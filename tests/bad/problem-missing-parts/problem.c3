; A problem with neither `(:domain ...)` nor `(:goal ...)`, and a misspelt `:wrold`.
(define (problem toy)
  (:wrold
    (surface ground :z 0 :box (10 6))))
