; The file must start with `(define ...)`.
(domain mini
  (:requirements :c3))
