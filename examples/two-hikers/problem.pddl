; The morning: nobody has anything yet.
; The :goal is required by PDDL but ignored: the goals are in scenario.toml.
(define (problem two-hikers-morning)
  (:domain two-hikers)
  (:objects boots map bag list rod bait book glasses tea - obj)
  (:init)
  (:goal (and (out ann) (out ben))))
