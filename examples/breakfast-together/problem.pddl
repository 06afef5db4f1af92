; The kitchen in the morning.
; The :goal is required by PDDL but ignored: the goals are in scenario.toml.
(define (problem breakfast-together-morning)
  (:domain breakfast-together)
  (:objects eggs pancakes - dish
            coffee juice - drink)
  (:init)
  (:goal (and (cooked eggs) (made coffee) (table_set))))
