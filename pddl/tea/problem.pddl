; The tea task's scene (thesis 6.7): a plastic bottle holding water and an empty cup on a table.
(define (problem pour_tea)
  (:domain tea)
  (:objects larm rarm - arm
            plastic_bottle cup - item
            table - support)
  (:init (on plastic_bottle table)
         (on cup table)
         (handempty larm)
         (handempty rarm)
         (poured plastic_bottle)
         (reachable larm plastic_bottle)
         (reachable rarm cup))
  (:goal (poured cup)))
