(define (problem log1) (:domain logistics)
 (:objects t1 t2 - truck a1 - airplane p1 p2 - package c1 c2 - city c1-a c2-a - airport c1-l1 c2-l1 - location)
 (:init (in-city c1-a c1) (in-city c1-l1 c1) (in-city c2-a c2) (in-city c2-l1 c2) (at t1 c1-l1) (at t2 c2-l1) (at a1 c1-a) (at p1 c1-l1) (at p2 c2-l1))
 (:goal (at p1 c2-l1)))
