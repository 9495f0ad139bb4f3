; The door scene (sim scene "door"): the robot starts away from the door, both hands empty.
(define (problem open_the_door)
  (:domain door)
  (:objects larm rarm - arm
            start door_front - place
            lever - handle
            door1 - door)
  (:init (at start)
         (front door_front door1)
         (part_of lever door1)
         (handempty larm)
         (handempty rarm))
  (:goal (and (open door1) (handempty larm) (handempty rarm))))
