; The morning: the human is at home with nothing gathered yet.
; The :goal is required by PDDL but ignored: the human goals are in scenario.toml.
(define (problem errand-morning)
  (:domain errand)
  (:objects
    bag gloves - obj
    shop garden - place)
  (:init)
  (:goal (and (gathered bag) (at shop))))
