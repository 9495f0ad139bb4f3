"""Grasp pose generator for the task objects: bottle, cup, door handle (lever), valve.

A grasp is a pose of the hand's tool frame (`domain.ik` convention: the hand approaches along the
tool's -z axis and the fingers close along its y axis) plus a pre-grasp pose backed off along
the approach. Candidates are ordered best first for a robot standing at `viewer_xy`: the ones
approached most directly from the robot come first.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from domain.stance.errors import StanceInputError

UP = np.array([0.0, 0.0, 1.0])
APPROACH_M = 0.10


def _check_pose(pose: pin.SE3, name: str) -> None:
    if not isinstance(pose, pin.SE3) or not (
        np.isfinite(pose.translation).all() and np.isfinite(pose.rotation).all()
    ):
        raise StanceInputError(f"{name} must be a finite pinocchio.SE3")


def _check_positive(**values: float) -> None:
    for name, value in values.items():
        if not (math.isfinite(value) and value > 0):
            raise StanceInputError(f"{name} must be finite and > 0, got {value}")


@dataclass(frozen=True)
class Bottle:
    """Upright bottle: `pose` at the centre of its base (z up) [m]; radius, height [m]."""

    pose: pin.SE3
    radius_m: float = 0.035
    height_m: float = 0.25

    def __post_init__(self) -> None:
        _check_pose(self.pose, "Bottle.pose")
        _check_positive(radius_m=self.radius_m, height_m=self.height_m)


@dataclass(frozen=True)
class Cup:
    """Upright cup: `pose` at the centre of its base (z up) [m]; radius, height [m]."""

    pose: pin.SE3
    radius_m: float = 0.04
    height_m: float = 0.10

    def __post_init__(self) -> None:
        _check_pose(self.pose, "Cup.pose")
        _check_positive(radius_m=self.radius_m, height_m=self.height_m)


@dataclass(frozen=True)
class DoorHandle:
    """Lever handle: `pose` at the lever's rotation axis, x along the lever, z out of the door towards the robot [m].

    hinge_offset_m: signed distance along the lever's x from the lever axis to the door hinge
    line (negative when the hinge is on the other side from where the lever points) [m].
    """

    pose: pin.SE3
    length_m: float = 0.12
    hinge_offset_m: float = -0.75

    def __post_init__(self) -> None:
        _check_pose(self.pose, "DoorHandle.pose")
        _check_positive(length_m=self.length_m)
        if not math.isfinite(self.hinge_offset_m):
            raise StanceInputError("DoorHandle.hinge_offset_m must be finite")

    @property
    def door_normal(self) -> np.ndarray:
        """Unit normal of the door towards the robot (pull side)."""
        return self.pose.rotation[:, 2].copy()

    @property
    def hinge_point(self) -> np.ndarray:
        """A point of the hinge axis (at the handle's height) [m]."""
        return self.pose.translation + self.pose.rotation[:, 0] * self.hinge_offset_m


@dataclass(frozen=True)
class Valve:
    """Hand wheel: `pose` at its centre, z along its axis towards the robot [m]; rim radius [m]."""

    pose: pin.SE3
    radius_m: float = 0.15

    def __post_init__(self) -> None:
        _check_pose(self.pose, "Valve.pose")
        _check_positive(radius_m=self.radius_m)


TaskObject = Bottle | Cup | DoorHandle | Valve


@dataclass(frozen=True)
class Grasp:
    """One grasp: tool pose and pre-grasp pose in the world [m, rad], with a label."""

    tool: pin.SE3
    pregrasp: pin.SE3
    label: str


def tool_pose(position: np.ndarray, approach: np.ndarray, closing: np.ndarray) -> pin.SE3:
    """Tool pose at `position` approaching along `approach`, fingers closing along `closing` (made orthogonal)."""
    z = -np.asarray(approach, dtype=float)
    z /= np.linalg.norm(z)
    y = np.asarray(closing, dtype=float) - z * (z @ closing)
    norm = np.linalg.norm(y)
    if norm < 1e-9:
        raise StanceInputError("closing direction is parallel to the approach")
    y /= norm
    x = np.cross(y, z)
    return pin.SE3(np.column_stack([x, y, z]), np.asarray(position, dtype=float))


def _grasp(position: np.ndarray, approach: np.ndarray, closing: np.ndarray, label: str) -> Grasp:
    tool = tool_pose(position, approach, closing)
    pre = pin.SE3(tool.rotation, tool.translation + tool.rotation[:, 2] * APPROACH_M)
    return Grasp(tool=tool, pregrasp=pre, label=label)


def _side_grasps(
    pose: pin.SE3, height: float, viewer_xy: np.ndarray, kind: str, count: int, spread: float, arm: str
) -> tuple[Grasp, ...]:
    centre = pose.translation + pose.rotation[:, 2] * height
    to_obj = centre[:2] - np.asarray(viewer_xy, dtype=float)[:2]
    base = math.atan2(to_obj[1], to_obj[0])
    offsets = sorted(np.linspace(-spread, spread, count), key=abs)
    out = []
    for off in offsets:
        a = np.array([math.cos(base + off), math.sin(base + off), 0.0])
        # the grippers are mirror images: the left hand closes towards its left, the right to its right
        closing = np.cross(UP, a) * (1.0 if arm == "left" else -1.0)
        out.append(_grasp(centre, a, closing, f"{kind} side {math.degrees(off):+.0f} deg"))
    return tuple(out)


def grasp_candidates(obj: TaskObject, viewer_xy: np.ndarray, count: int = 5, arm: str = "left") -> tuple[Grasp, ...]:
    """Grasp candidates for `obj`, best first for a robot at `viewer_xy` (world x, y) [m], for `arm`.

    Side grasps of the right hand are the left hand's turned by 180 deg about the approach axis
    (mirror-image grippers); lever and rim grasps are the same for both hands.
    """
    if arm not in ("left", "right"):
        raise StanceInputError(f"unknown arm {arm!r}; expected 'left' or 'right'")
    if count < 1:
        raise StanceInputError(f"count must be >= 1, got {count}")
    viewer = np.asarray(viewer_xy, dtype=float)
    if viewer.shape[0] < 2 or not np.isfinite(viewer[:2]).all():
        raise StanceInputError("viewer_xy must hold two finite numbers")
    if isinstance(obj, Bottle):
        return _side_grasps(obj.pose, min(0.6 * obj.height_m, obj.height_m - 0.04), viewer, "bottle", count, math.radians(60), arm)
    if isinstance(obj, Cup):
        return _side_grasps(obj.pose, 0.5 * obj.height_m, viewer, "cup", count, math.radians(60), arm)
    if isinstance(obj, DoorHandle):
        r = obj.pose.rotation
        out = []
        for k, frac in enumerate(sorted(np.linspace(0.4, 0.8, count), key=lambda f: abs(f - 0.6))):
            p = obj.pose.translation + r[:, 0] * obj.length_m * frac
            out.append(_grasp(p, -r[:, 2], UP, f"lever {frac:.2f} of length" if k else "lever centre"))
        return tuple(out)
    if isinstance(obj, Valve):
        r = obj.pose.rotation
        angles = np.linspace(0.0, 2 * math.pi, max(count, 1), endpoint=False) + math.pi / 2
        out = []
        for a in angles:  # from the top of the wheel around
            radial = r[:, 0] * math.cos(a) + r[:, 1] * math.sin(a)
            p = obj.pose.translation + radial * obj.radius_m
            out.append(_grasp(p, -r[:, 2], radial, f"rim {math.degrees(a) % 360:.0f} deg"))
        return tuple(sorted(out, key=lambda g: -g.tool.translation[2]))
    raise StanceInputError(f"no grasps for object of type {type(obj).__name__}")
