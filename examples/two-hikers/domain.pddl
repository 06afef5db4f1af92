; Two hikers: Ann and Ben prepare different outings on the same morning.
; Each human's actions are their own schemas (ann_take, ben_take, ...), as
; in multi-agent PDDL; scenario.toml says whose they are ([agents.humans]).
(define (domain two-hikers)
  (:requirements :strips :typing :negative-preconditions)
  (:types person obj)
  (:constants ann ben - person)
  (:predicates
    (carries ?h - person ?o - obj)   ; the human has the object with them
    (out ?h - person)                ; the human has left the house
    (warned ?h - person)             ; the robot has warned the human of the storm
    (storm))                         ; a storm is coming

  ;; Ann's actions (the robot may take over ann_take: HIRR)
  (:action ann_take
    :parameters (?o - obj)
    :precondition (and (not (out ann)) (not (carries ann ?o)))
    :effect (carries ann ?o))
  (:action ann_leave
    :parameters ()
    :precondition (not (out ann))
    :effect (out ann))

  ;; Ben's actions (the robot may take over ben_take)
  (:action ben_take
    :parameters (?o - obj)
    :precondition (and (not (out ben)) (not (carries ben ?o)))
    :effect (carries ben ?o))
  (:action ben_leave
    :parameters ()
    :precondition (not (out ben))
    :effect (out ben))

  ;; The robot's own action
  (:action warn
    :parameters (?h - person)
    :precondition (not (out ?h))
    :effect (warned ?h)))
