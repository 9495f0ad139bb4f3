"""Scene elements as plain data: geoms, hinges, bodies and height fields, with units in [m], [kg], [rad]."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

GeomKind = Literal["box", "cylinder", "capsule", "sphere"]
Mobility = Literal["static", "free", "mocap", "hinge"]

Rgba = tuple[float, float, float, float]
Vec3 = tuple[float, float, float]


@dataclass(frozen=True)
class Geom:
    """One collision shape. size follows MuJoCo: box half-extents, cylinder/capsule (radius,
    half-length), sphere (radius) [m]; pos [m] and euler (x, y, z) [rad] in the body frame;
    mass [kg] (None: density of water-filled plastic is not assumed, MuJoCo's default 1000 kg/m^3)."""

    kind: GeomKind
    size: tuple[float, ...]
    pos: Vec3 = (0.0, 0.0, 0.0)
    euler: Vec3 = (0.0, 0.0, 0.0)
    rgba: Rgba = (0.7, 0.7, 0.7, 1.0)
    mass: float | None = None
    friction: float = 1.0
    name: str = ""


@dataclass(frozen=True)
class Hinge:
    """A revolute joint: axis (unit, body frame), pos [m] in the body frame, range [rad] (None:
    unlimited), damping [N m s/rad], frictionloss [N m], stiffness [N m/rad] towards 0."""

    axis: Vec3
    pos: Vec3 = (0.0, 0.0, 0.0)
    range: tuple[float, float] | None = None
    damping: float = 1.0
    frictionloss: float = 0.0
    stiffness: float = 0.0


@dataclass(frozen=True)
class Body:
    """A named scene object: pose (pos [m], yaw [rad]) in its parent, geoms, how it can move
    (static, free, mocap: moved only by the sim's disturbances, hinge: one revolute joint),
    and child bodies (e.g. a door's handle)."""

    name: str
    pos: Vec3
    geoms: tuple[Geom, ...]
    mobility: Mobility = "static"
    yaw: float = 0.0
    hinge: Hinge | None = None
    children: tuple[Body, ...] = ()


@dataclass(frozen=True)
class HeightField:
    """A terrain patch: centre pos [m], half-extents (rx, ry) [m], heights [m] (nrow x ncol,
    row = y, column = x, all >= 0) above the floor."""

    name: str
    pos: Vec3
    half_extent: tuple[float, float]
    heights: tuple[tuple[float, ...], ...]
    rgba: Rgba = (0.45, 0.55, 0.35, 1.0)


@dataclass(frozen=True)
class Scene:
    """A world for the robot: its bodies, terrains, and where the robot starts (x [m], y [m],
    yaw [rad]) standing on the floor."""

    name: str
    description: str
    bodies: tuple[Body, ...] = ()
    terrains: tuple[HeightField, ...] = ()
    robot_start: Vec3 = (0.0, 0.0, 0.0)
    floor_rgba: Rgba = field(default=(0.5, 0.5, 0.5, 1.0))
