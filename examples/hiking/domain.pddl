; The hiking scenario of Buyukgoz, Grosinger, Chetouani and Saffiotti (2022), section 4.1.
; Actions of the paper's Table 1.  Which agent may do which action is said in
; scenario.toml ([agents]); the free-run, Des and the EqM action schemes are there too.
(define (domain hiking)
  (:requirements :strips :typing :negative-preconditions :disjunctive-preconditions)
  (:types agent obj weather)
  (:constants user - agent)         ; the human
  (:predicates
    (gathered ?o - obj)            ; the human has the object with them
    (brought ?o - obj)             ; the robot has brought the object to the human
    (outside ?a - agent)           ; the human has left the house
    (warned ?a - agent)            ; the robot has warned the human of the weather
    (breakfast ?a - agent)         ; the human is having breakfast
    (current_weather ?w - weather)
    (dishes_dirty)
    (dishes_half_dirty))

  ;; Human (and, through `bring`, robot) gathering and leaving objects.
  (:action gather
    :parameters (?o - obj)
    :precondition (and (not (outside user)) (not (gathered ?o)))
    :effect (gathered ?o))
  (:action leave_object
    :parameters (?o - obj)
    :precondition (and (not (outside user)) (gathered ?o))
    :effect (not (gathered ?o)))
  (:action leave_home
    :parameters ()
    :precondition (not (outside user))
    :effect (outside user))
  (:action clean_dishes
    :parameters ()
    :precondition (or (dishes_dirty) (dishes_half_dirty))
    :effect (and (not (dishes_dirty)) (not (dishes_half_dirty))))

  ;; Robot actions.
  (:action bring
    :parameters (?o - obj)
    :precondition (and (not (outside user)) (not (brought ?o)))
    :effect (and (gathered ?o) (brought ?o)))
  (:action warn
    :parameters ()
    :precondition (not (outside user))
    :effect (warned user))
  (:action tell_ready
    :parameters ()
    :precondition (not (outside user))
    :effect (outside user)))
