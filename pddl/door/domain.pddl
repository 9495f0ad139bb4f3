; The door task of Ueda (2015), thesis 7.3 (Fig. 7.13-7.14): walk to the door, grasp its lever
; handle, turn the lever, pull the door open, let go. PDDL 2.1: each action's on-condition (what
; must stay true while it runs) is its `over all` condition; the planner uses the classical
; compilation, the task controller monitors the `over all` conditions.
(define (domain door)
  (:requirements :strips :typing :negative-preconditions :durative-actions)
  (:types arm place handle door)
  (:predicates
    (at ?p - place)
    (front ?p - place ?d - door)
    (part_of ?h - handle ?d - door)
    (handempty ?arm - arm)
    (grasp ?arm - arm ?h - handle)
    (unlatched ?d - door)
    (open ?d - door))

  (:durative-action walk_to
    :parameters (?from - place ?to - place)
    :duration (= ?duration 1)
    :condition (and (at start (at ?from)))
    :effect (and (at end (not (at ?from))) (at end (at ?to))))

  (:durative-action grasp_handle
    :parameters (?arm - arm ?h - handle ?d - door ?p - place)
    :duration (= ?duration 1)
    :condition (and (at start (handempty ?arm))
                    (at start (part_of ?h ?d))
                    (at start (front ?p ?d))
                    (at start (at ?p))
                    (over all (at ?p)))
    :effect (and (at end (not (handempty ?arm))) (at end (grasp ?arm ?h))))

  (:durative-action turn_handle
    :parameters (?arm - arm ?h - handle ?d - door)
    :duration (= ?duration 1)
    :condition (and (at start (grasp ?arm ?h))
                    (at start (part_of ?h ?d))
                    (over all (grasp ?arm ?h)))
    :effect (at end (unlatched ?d)))

  (:durative-action open_door
    :parameters (?arm - arm ?h - handle ?d - door)
    :duration (= ?duration 1)
    :condition (and (at start (grasp ?arm ?h))
                    (at start (unlatched ?d))
                    (at start (part_of ?h ?d))
                    (over all (grasp ?arm ?h)))
    :effect (at end (open ?d)))

  (:durative-action release_handle
    :parameters (?arm - arm ?h - handle)
    :duration (= ?duration 1)
    :condition (and (at start (grasp ?arm ?h)))
    :effect (and (at end (handempty ?arm)) (at end (not (grasp ?arm ?h))))))
