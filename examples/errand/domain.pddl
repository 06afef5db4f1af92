; The errand scenario: a morning on which the human may go shopping or turn to
; the garden, where the sprinklers are about to start.  Built to separate the
; late (integrated) and early integration of HIRR and EqM: see README.md.
(define (domain errand)
  (:requirements :strips :typing :negative-preconditions)
  (:types obj place)
  (:predicates
    (gathered ?o - obj)            ; the human has the object with them
    (at ?p - place)                ; where the human has gone
    (away)                         ; the human has left the house
    (sprinklers_on)                ; the garden sprinklers are running
    (sprinklers_disabled)          ; the robot has switched them off for the day
    (wet))                         ; the human got soaked in the garden

  ;; Human actions (the robot may take over gather: HIRR).
  (:action gather
    :parameters (?o - obj)
    :precondition (and (not (away)) (not (gathered ?o)))
    :effect (gathered ?o))
  (:action go_to
    :parameters (?p - place)
    :precondition (not (away))
    :effect (and (at ?p) (away)))

  ;; Robot action.
  (:action stop_sprinklers
    :parameters ()
    :precondition (not (sprinklers_disabled))
    :effect (and (sprinklers_disabled) (not (sprinklers_on)))))
