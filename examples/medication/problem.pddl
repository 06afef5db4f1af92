; Morning: breakfast is served; the pills are not taken yet.
(define (problem medication-day)
  (:domain medication)
  (:init (meal))
  (:goal (pills_taken)))
