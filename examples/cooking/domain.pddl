; A robot that helps a person cook (issue 31's kitchen): three tools, a salad or a soup.
; The clock, what the stove does by itself, Des and the robot's schemes are in scenario.toml.
(define (domain cooking)
  (:requirements :strips :typing :negative-preconditions)
  (:types tool)
  (:constants knife pot spoon - tool)
  (:predicates
    (on_counter ?t - tool)   ; the tool lies on the counter
    (in_hand ?t - tool)      ; the person holds it
    (chopped)                ; the vegetables are chopped
    (stove_on)               ; the stove is on
    (water_boiling)          ; the pot's water boils (the free-run's doing)
    (burning)                ; the pot has boiled dry and burns
    (soup_ready)             ; the soup is cooked
    (warned))                ; the robot has told the person the stove is on

  ;; The person's actions (what HIRR plans with); take is the robot's too (agents.robot).
  (:action take
    :parameters (?t - tool)
    :precondition (on_counter ?t)
    :effect (and (in_hand ?t) (not (on_counter ?t))))
  (:action chop
    :parameters ()
    :precondition (and (in_hand knife) (not (chopped)))
    :effect (chopped))
  (:action turn_on_stove
    :parameters ()
    :precondition (not (stove_on))
    :effect (stove_on))
  (:action cook_soup
    :parameters ()
    :precondition (and (in_hand pot) (in_hand spoon) (stove_on) (not (burning)))
    :effect (soup_ready))

  ;; The robot's own actions.
  (:action turn_off_stove
    :parameters ()
    :precondition (stove_on)
    :effect (and (not (stove_on)) (not (water_boiling))))
  (:action warn
    :parameters ()
    :precondition (and (stove_on) (not (warned)))
    :effect (warned)))
