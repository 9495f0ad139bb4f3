"""Items held in the hands as moving collision bodies of the IK: a bottle or cup in a gripper must
keep clear of the body, the other arm and the other hand's item, as the robot's own links do.

A held item is a cylinder fixed in its arm's tool frame (measured at the grasp). It moves with the
wrist joint, so each near pair gives a velocity damper with two moving points: d' = n . (v_p2 - v_p1)
(coal's normal points from the item to the other body). The holding hand's own wrist and gripper
and its forearm touch or nearly touch the item by construction and are not checked.

Static obstacles (a table top) are kept off the held items too, except those an item already
touches at the start (it rests on the table at the grasp; lifting it off is the motion).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin

from domain.ik.environment import BoxObstacle
from domain.ik.errors import IkInputError
from domain.ik.ik_model import ARMS, IkModel, tool_frame

OWN_ARM_JOINTS: tuple[str, ...] = ("arm_{arm}_5_joint", "arm_{arm}_6_joint", "arm_{arm}_7_joint")
"""Joints of the holding arm whose bodies the held item is not checked against: the hand and the
forearm behind it (a bottle held low reaches up past the wrist; its damper against the forearm
refused the lift of a grasped bottle)."""


@dataclass(frozen=True)
class HeldItem:
    """An item in a hand: a cylinder of `radius_m` and `half_height_m` [m] whose centre and axis
    (the z axis of `in_tool`) are given in the arm's tool frame [m, rad], and its name."""

    arm: str
    radius_m: float
    half_height_m: float
    in_tool: pin.SE3
    name: str = "item"

    def __post_init__(self) -> None:
        if self.arm not in ARMS:
            raise IkInputError(f"held item {self.name!r}: unknown arm {self.arm!r}; expected one of {ARMS}")
        for field in ("radius_m", "half_height_m"):
            value = getattr(self, field)
            if not (isinstance(value, int | float) and math.isfinite(value) and 0 < value < 1.0):
                raise IkInputError(f"held item {self.name!r}: {field} must be in (0, 1) m, got {value!r}")
        pose = self.in_tool
        if not isinstance(pose, pin.SE3) or not (np.isfinite(pose.translation).all() and np.isfinite(pose.rotation).all()):
            raise IkInputError(f"held item {self.name!r}: in_tool must be a finite pinocchio.SE3")
        r = pose.rotation
        if np.abs(r.T @ r - np.eye(3)).max() > 1e-6 or np.linalg.det(r) < 0:
            raise IkInputError(f"held item {self.name!r}: in_tool.rotation is not a rotation matrix")
        if float(np.linalg.norm(pose.translation)) > 0.5:
            raise IkInputError(f"held item {self.name!r}: its centre is {np.linalg.norm(pose.translation):.2f} m "
                               "from the hand's tool point (more than 0.5 m): not in the hand")


@dataclass(frozen=True)
class HeldHit:
    """A held item near another body: distance [m], the two bodies' joints (0: the world), their
    nearest points [m] and the normal from the item to the other body, and the pair's names."""

    distance_m: float
    joint1: int
    point1: np.ndarray
    joint2: int
    point2: np.ndarray
    normal: np.ndarray
    names: tuple[str, str]


class HeldItems:
    """Held items prepared for repeated distance queries against the IK model's hulls."""

    def __init__(self, items: Sequence[HeldItem], ik: IkModel, radii: np.ndarray,
                 obstacles: Sequence[BoxObstacle] = ()) -> None:
        self.items = tuple(items)
        self.obstacles = tuple(obstacles)
        self._boxes = [coal.Box(*(2.0 * np.array(o.half_extents))) for o in self.obstacles]
        self._skip: set[tuple[int, int]] = set()
        arms = [it.arm for it in self.items]
        if len(set(arms)) != len(arms):
            raise IkInputError(f"at most one held item per hand, got arms {arms}")
        model = ik.model
        self._shapes = [coal.Cylinder(it.radius_m, 2.0 * it.half_height_m) for it in self.items]
        self._reach = np.array([math.hypot(it.radius_m, it.half_height_m) for it in self.items])
        self._tools = [model.getFrameId(tool_frame(it.arm)) for it in self.items]
        self._joints = [int(model.frames[f].parentJoint) for f in self._tools]
        self._geometry = ik.collision
        self._radii = radii
        self._checked: list[list[int]] = []
        for it in self.items:
            own = {model.getJointId(name.format(arm=it.arm)) for name in OWN_ARM_JOINTS}
            self._checked.append([k for k, g in enumerate(ik.collision.geometryObjects) if g.parentJoint not in own])
        self._request = coal.DistanceRequest()
        self._result = coal.DistanceResult()

    def __bool__(self) -> bool:
        return bool(self.items)

    def placements(self, data: pin.Data) -> list[pin.SE3]:
        """World poses of the items' centres at the last frame update of `data`."""
        return [data.oMf[f] * it.in_tool for f, it in zip(self._tools, self.items, strict=True)]

    def skip_touching(self, data: pin.Data, margin_m: float) -> None:
        """Leave out the item-obstacle pairs closer than `margin_m` at the frames of `data` (the start)."""
        poses = self.placements(data)
        for i, (shape, pose) in enumerate(zip(self._shapes, poses, strict=True)):
            for j, (box, obstacle) in enumerate(zip(self._boxes, self.obstacles, strict=True)):
                if self._distance(shape, pose, box, obstacle.pose) < margin_m:
                    self._skip.add((i, j))

    def _distance(self, shape1: coal.CollisionGeometry, pose1: pin.SE3, shape2: coal.CollisionGeometry,
                  pose2: pin.SE3) -> float:
        self._result.clear()
        return float(coal.distance(shape1, coal.Transform3s(pose1.rotation, pose1.translation), shape2,
                                   coal.Transform3s(pose2.rotation, pose2.translation), self._request, self._result))

    def hits(self, data: pin.Data, gdata: pin.GeometryData, influence_m: float) -> tuple[list[HeldHit], float, tuple[str, str]]:
        """Pairs closer than `influence_m` (item-body and item-item), the smallest distance computed
        (inf if none) and its names; needs `data`'s frames and `gdata`'s placements up to date."""
        out: list[HeldHit] = []
        best, names = math.inf, ("", "")
        poses = self.placements(data)
        objects = self._geometry.geometryObjects
        for i, (item, shape, pose) in enumerate(zip(self.items, self._shapes, poses, strict=True)):
            others = [(objects[k].geometry, gdata.oMg[k], int(objects[k].parentJoint), objects[k].name, self._radii[k])
                      for k in self._checked[i]]
            others += [(self._shapes[j], poses[j], self._joints[j], f"held {self.items[j].name}", self._reach[j])
                       for j in range(i + 1, len(self.items))]
            others += [(box, obstacle.pose, 0, f"obstacle {obstacle.name}", float(np.linalg.norm(obstacle.half_extents)))
                       for j, (box, obstacle) in enumerate(zip(self._boxes, self.obstacles, strict=True))
                       if (i, j) not in self._skip]
            for geometry, placement, joint, name, radius in others:
                if np.linalg.norm(placement.translation - pose.translation) - radius - self._reach[i] > influence_m:
                    continue
                d = self._distance(shape, pose, geometry, placement)
                if d < best:
                    best, names = d, (f"held {item.name}", name)
                if d < influence_m:
                    out.append(HeldHit(d, self._joints[i], self._result.getNearestPoint1().copy(), joint,
                                       self._result.getNearestPoint2().copy(), self._result.normal.copy(),
                                       (f"held {item.name}", name)))
        return out, best, names
