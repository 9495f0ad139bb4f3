"""Turn scene data into MuJoCo: add the floor, lights, objects and terrains to a robot's MjSpec."""

from __future__ import annotations

import math

import mujoco
import numpy as np

from sim.robot.params import COLLISION
from sim.scenes.elements import Body, Geom, HeightField, Scene

_GEOM_TYPES = {
    "box": mujoco.mjtGeom.mjGEOM_BOX,
    "cylinder": mujoco.mjtGeom.mjGEOM_CYLINDER,
    "capsule": mujoco.mjtGeom.mjGEOM_CAPSULE,
    "sphere": mujoco.mjtGeom.mjGEOM_SPHERE,
}


def _yaw_quat(yaw: float) -> list[float]:
    return [math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]


def _euler_quat(euler: tuple[float, float, float]) -> list[float]:
    q = np.zeros(4)
    mujoco.mju_euler2Quat(q, np.asarray(euler, dtype=float), "xyz")
    return list(q)


def _world_geom(parent: mujoco.MjsBody, g: Geom, name: str) -> None:
    geom = parent.add_geom(name=name, type=_GEOM_TYPES[g.kind])
    size = list(g.size) + [0.0] * (3 - len(g.size))
    geom.size = size
    geom.pos = list(g.pos)
    geom.quat = _euler_quat(g.euler)
    geom.rgba = list(g.rgba)
    geom.friction = [g.friction, 0.005, 0.0001]
    geom.contype = COLLISION.world_contype
    geom.conaffinity = COLLISION.world_conaffinity
    geom.group = COLLISION.world_group
    geom.condim = 4 if g.kind in ("cylinder", "box") else 3
    if g.mass is not None:
        geom.mass = g.mass


def _add_body(parent: mujoco.MjsBody, b: Body) -> None:
    body = parent.add_body(name=b.name, pos=list(b.pos), quat=_yaw_quat(b.yaw))
    if b.mobility == "free":
        body.add_freejoint(name=f"{b.name}:free")
    elif b.mobility == "mocap":
        body.mocap = True
    elif b.mobility == "hinge":
        if b.hinge is None:
            raise ValueError(f"hinged body {b.name!r} needs a Hinge")
        h = b.hinge
        joint = body.add_joint(
            name=f"{b.name}:hinge",
            type=mujoco.mjtJoint.mjJNT_HINGE,
            axis=list(h.axis),
            pos=list(h.pos),
        )
        joint.damping = [h.damping, 0.0, 0.0]
        joint.frictionloss = h.frictionloss
        joint.stiffness = [h.stiffness, 0.0, 0.0]
        joint.armature = 0.01
        if h.range is not None:
            joint.limited = mujoco.mjtLimited.mjLIMITED_TRUE
            joint.range = list(h.range)
    for k, g in enumerate(b.geoms):
        _world_geom(body, g, g.name or f"{b.name}:{k}")
    for child in b.children:
        _add_body(body, child)


def _add_terrain(spec: mujoco.MjSpec, t: HeightField) -> None:
    heights = np.asarray(t.heights, dtype=float)
    top = float(heights.max()) if heights.size else 0.0
    zmax = max(top, 1e-3)
    hfield = spec.add_hfield(name=t.name)
    hfield.nrow, hfield.ncol = heights.shape
    hfield.size = [t.half_extent[0], t.half_extent[1], zmax, 0.01]
    hfield.userdata = list((heights / zmax).ravel())
    geom = spec.worldbody.add_geom(
        name=t.name,
        type=mujoco.mjtGeom.mjGEOM_HFIELD,
        hfieldname=t.name,
        pos=list(t.pos),
        rgba=list(t.rgba),
    )
    geom.contype = COLLISION.world_contype
    geom.conaffinity = COLLISION.world_conaffinity
    geom.group = COLLISION.world_group


def compose(spec: mujoco.MjSpec, scene: Scene) -> mujoco.MjSpec:
    """Add `scene` (floor, light, bodies, terrains) to `spec` in place and return it."""
    world = spec.worldbody
    floor = world.add_geom(
        name="floor",
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[50.0, 50.0, 0.1],
        rgba=list(scene.floor_rgba),
    )
    floor.contype = COLLISION.world_contype
    floor.conaffinity = COLLISION.world_conaffinity
    floor.group = COLLISION.world_group
    floor.friction = [1.0, 0.005, 0.0001]
    world.add_light(name="sun", pos=[0.0, 0.0, 5.0], dir=[0.0, 0.0, -1.0])
    for body in scene.bodies:
        _add_body(world, body)
    for terrain in scene.terrains:
        _add_terrain(spec, terrain)
    return spec
