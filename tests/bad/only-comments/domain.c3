; This file has comments and blank lines but no definition.

;; (define (domain commented-out))
