(define (problem door1) (:domain door) (:init) (:goal (out)))
