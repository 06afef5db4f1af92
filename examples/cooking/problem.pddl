; Before cooking: every tool on the counter, the stove off.
(define (problem cooking-evening)
  (:domain cooking)
  (:init (on_counter knife) (on_counter pot) (on_counter spoon))
  (:goal (chopped)))
