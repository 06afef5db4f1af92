; Breakfast together: Ann and Ben make breakfast as a team.  Each human's
; actions are their own schemas (ann_brew, ben_cook, ...), as in multi-agent
; PDDL; scenario.toml says whose they are and that they collaborate.
(define (domain breakfast-together)
  (:requirements :strips :typing :negative-preconditions)
  (:types dish drink)
  (:predicates
    (cooked ?d - dish)
    (made ?k - drink)
    (table_set)
    (stove_on))

  ;; Ann's actions
  (:action ann_make
    :parameters (?k - drink)
    :precondition (not (made ?k))
    :effect (made ?k))
  (:action ann_set_table
    :parameters ()
    :precondition (not (table_set))
    :effect (table_set))

  ;; Ben's actions
  (:action ben_cook
    :parameters (?d - dish)
    :precondition (not (cooked ?d))
    :effect (and (cooked ?d) (stove_on)))
  (:action ben_set_table
    :parameters ()
    :precondition (not (table_set))
    :effect (table_set))

  ;; The robot's own action
  (:action turn_off_stove
    :parameters ()
    :precondition (stove_on)
    :effect (not (stove_on))))
