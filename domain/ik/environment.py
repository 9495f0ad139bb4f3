"""Static obstacles for the IK (boxes such as a table top or a door leaf) and robot-obstacle distances.

Every robot link hull is checked against every box whose bounding sphere comes within the
influence distance (coal GJK, signed); the near pairs become velocity dampers like the
self-collision pairs (the box does not move, so only the robot point's velocity counts).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin

from domain.ik.errors import IkInputError


@dataclass(frozen=True)
class BoxObstacle:
    """A static box: world pose of its centre [m, rad], half extents (3,) [m], and a name."""

    pose: pin.SE3
    half_extents: tuple[float, float, float]
    name: str = "obstacle"

    def __post_init__(self) -> None:
        if not isinstance(self.pose, pin.SE3) or not (
            np.isfinite(self.pose.translation).all() and np.isfinite(self.pose.rotation).all()
        ):
            raise IkInputError(f"BoxObstacle {self.name!r}: pose must be a finite pinocchio.SE3")
        half = tuple(float(h) for h in self.half_extents)
        if len(half) != 3 or not all(math.isfinite(h) and h > 0 for h in half):
            raise IkInputError(f"BoxObstacle {self.name!r}: half_extents must be 3 positive numbers, got {self.half_extents}")
        object.__setattr__(self, "half_extents", half)


@dataclass(frozen=True)
class ObstacleHit:
    """One robot-obstacle pair near enough to matter: distance [m], which bodies, nearest robot point, normal."""

    distance_m: float
    geometry: int
    obstacle: int
    robot_point: np.ndarray
    normal: np.ndarray


def bounding_radii(geometry: pin.GeometryModel) -> np.ndarray:
    """Radius about each geometry's origin of a sphere containing it [m]."""
    out = []
    for obj in geometry.geometryObjects:
        obj.geometry.computeLocalAABB()
        box = obj.geometry.aabb_local
        out.append(float(np.linalg.norm(np.abs(np.array([box.min_, box.max_])).max(axis=0))))
    return np.array(out)


class Environment:
    """Obstacles prepared for repeated distance queries against the IK model's hulls."""

    def __init__(self, obstacles: Sequence[BoxObstacle], geometry: pin.GeometryModel, radii: np.ndarray) -> None:
        self.obstacles = tuple(obstacles)
        self._boxes = [coal.Box(*(2.0 * np.array(o.half_extents))) for o in self.obstacles]
        self._tfs = [coal.Transform3s(o.pose.rotation, o.pose.translation) for o in self.obstacles]
        self._centres = np.array([o.pose.translation for o in self.obstacles]).reshape(-1, 3)
        self._reach = np.array([np.linalg.norm(o.half_extents) for o in self.obstacles])
        self._geometry = geometry
        self._radii = radii
        self._request = coal.DistanceRequest()
        self._result = coal.DistanceResult()

    def __bool__(self) -> bool:
        return bool(self.obstacles)

    def hits(self, placements: Sequence[pin.SE3], influence_m: float) -> tuple[list[ObstacleHit], float, tuple[str, str]]:
        """Pairs closer than `influence_m`, the smallest distance computed (inf if none) and its names."""
        out: list[ObstacleHit] = []
        best, names = math.inf, ("", "")
        objects = self._geometry.geometryObjects
        for j, (box, tf) in enumerate(zip(self._boxes, self._tfs, strict=True)):
            for k, placement in enumerate(placements):
                gap = np.linalg.norm(placement.translation - self._centres[j]) - self._radii[k] - self._reach[j]
                if gap > influence_m:
                    continue
                self._result.clear()
                d = coal.distance(
                    objects[k].geometry,
                    coal.Transform3s(placement.rotation, placement.translation),
                    box,
                    tf,
                    self._request,
                    self._result,
                )
                if d < best:
                    best, names = float(d), (objects[k].name, self.obstacles[j].name)
                if d < influence_m:
                    out.append(
                        ObstacleHit(float(d), k, j, self._result.getNearestPoint1().copy(), self._result.normal.copy())
                    )
        return out, best, names

    def contains(self, point: np.ndarray, probe_radius_m: float) -> str | None:
        """Name of an obstacle that a sphere of `probe_radius_m` at `point` intersects, else None."""
        probe = coal.Sphere(probe_radius_m)
        tf = coal.Transform3s(np.eye(3), np.asarray(point, dtype=float))
        for box, box_tf, obstacle in zip(self._boxes, self._tfs, self.obstacles, strict=True):
            self._result.clear()
            if coal.distance(probe, tf, box, box_tf, self._request, self._result) < 0:
                return obstacle.name
        return None
