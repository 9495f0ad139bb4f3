; The tea task of Ueda (2015), thesis Fig. 6.21 and Table 6.2, in PDDL 2.1.
; An action's on-condition (what must stay true while it runs) is its `over all` condition.
; The task planner plans on the classical compilation (at-start conditions as preconditions,
; at-end effects as effects); the task controller monitors the `over all` conditions.
; Fixes of the thesis' listing (THESIS.md 6.7 [Reading]): reach_grasp takes ?obj; in pour the
; first arm holds the poured-from object, so the printed plan (pour larm rarm plastic_bottle cup)
; is valid. pour needs both objects lifted off every support, so they are picked first
; (the thesis' plan, Fig. 6.22). (reachable ?arm ?obj) is a static fact of the scene (the bottle
; stands on the robot's left, the cup on its right), so the plan uses the arms as the thesis does.
(define (domain tea)
  (:requirements :strips :typing :negative-preconditions :universal-preconditions :durative-actions)
  (:types arm item support)
  (:predicates
    (on ?obj - item ?sup - support)
    (handempty ?arm - arm)
    (grasp ?arm - arm ?obj - item)
    (poured ?obj - item)
    (reachable ?arm - arm ?obj - item))

  (:durative-action reach_grasp
    :parameters (?arm - arm ?obj - item ?from - support)
    :duration (= ?duration 1)
    :condition (and (at start (handempty ?arm))
                    (at start (not (grasp ?arm ?obj)))
                    (at start (on ?obj ?from))
                    (at start (reachable ?arm ?obj))
                    (over all (on ?obj ?from)))
    :effect (and (at end (not (handempty ?arm)))
                 (at end (grasp ?arm ?obj))))

  (:durative-action pick
    :parameters (?arm - arm ?obj - item ?from - support)
    :duration (= ?duration 1)
    :condition (and (at start (grasp ?arm ?obj))
                    (at start (on ?obj ?from))
                    (over all (grasp ?arm ?obj)))
    :effect (at end (not (on ?obj ?from))))

  (:durative-action reach_put
    :parameters (?arm - arm ?obj - item ?to - support)
    :duration (= ?duration 1)
    :condition (and (at start (not (handempty ?arm)))
                    (at start (grasp ?arm ?obj))
                    (at start (not (on ?obj ?to)))
                    (over all (grasp ?arm ?obj))
                    (over all (not (handempty ?arm))))
    :effect (at end (on ?obj ?to)))

  (:durative-action release
    :parameters (?arm - arm ?obj - item)
    :duration (= ?duration 1)
    :condition (and (at start (not (handempty ?arm)))
                    (at start (grasp ?arm ?obj)))
    :effect (and (at end (handempty ?arm))
                 (at end (not (grasp ?arm ?obj)))))

  (:durative-action pour
    :parameters (?pour_arm - arm ?hold_arm - arm ?from_obj - item ?to_obj - item)
    :duration (= ?duration 1)
    :condition (and (at start (not (poured ?to_obj)))
                    (at start (poured ?from_obj))
                    (at start (forall (?s - support) (and (not (on ?from_obj ?s)) (not (on ?to_obj ?s)))))
                    (at start (grasp ?pour_arm ?from_obj))
                    (at start (grasp ?hold_arm ?to_obj))
                    (over all (grasp ?pour_arm ?from_obj))
                    (over all (grasp ?hold_arm ?to_obj)))
    :effect (and (at end (poured ?to_obj))
                 (at end (not (poured ?from_obj))))))
