; The pill reminder of Grosinger, Pecora and Saffiotti (IJCAI 2016), "Making robots
; proactive through equilibrium maintenance".  The clock, the day's free-run, Des and the
; robot's action schemes are in scenario.toml.
(define (domain medication)
  (:requirements :strips :negative-preconditions :disjunctive-preconditions)
  (:constants user - object)
  (:predicates
    (meal)                 ; a meal is being served (breakfast, lunch or dinner)
    (bedtime)              ; the user is going to bed
    (pills_taken)          ; she has taken today's pills
    (has_pills ?a)         ; she carries the pills with her
    (plans_out ?a)         ; she is about to leave for the whole day
    (out ?a)               ; she is away from home
    (reminded ?a))         ; the robot has just reminded her

  ;; The user's own actions (what HIRR plans with).
  (:action take_pills
    :parameters ()
    :precondition (and (meal) (not (pills_taken)))
    :effect (pills_taken))
  (:action leave_home
    :parameters ()
    :precondition (not (out user))
    :effect (out user))

  ;; The robot's actions.
  (:action remind
    :parameters ()
    :precondition (and (meal) (not (pills_taken)) (not (out user)))
    :effect (and (reminded user) (pills_taken)))
  (:action bring_pills
    :parameters ()
    :precondition (and (not (pills_taken)) (not (has_pills user)) (not (out user))
                       (or (bedtime) (plans_out user)))
    :effect (has_pills user)))
