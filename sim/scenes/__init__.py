"""Scenes as data (floor, table with bottle and cup, door, valve, stairs, hills, cable) and their composition."""

from sim.scenes.catalog import SCENES, scene
from sim.scenes.compose import compose
from sim.scenes.elements import Body, Geom, HeightField, Hinge, Scene

__all__ = ["SCENES", "Body", "Geom", "HeightField", "Hinge", "Scene", "compose", "scene"]
