(define (problem breakfast-1)
  (:domain breakfast)
  (:init)
  (:goal (made_breakfast)))
