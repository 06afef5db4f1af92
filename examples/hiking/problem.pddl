; s0 of the paper: sunny morning, the human is having breakfast.
; The :goal is required by PDDL but ignored: the human goals are in scenario.toml.
(define (problem hiking-s0)
  (:domain hiking)
  (:objects
    backpack compass water_bottle hat dog walking_stick sugar tea remote glasses book - obj
    sun clouds rain hail - weather)
  (:init (breakfast user) (current_weather sun))
  (:goal (and (gathered backpack) (gathered compass) (gathered water_bottle) (outside user))))
