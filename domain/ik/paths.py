"""End-effector paths in SE(3) (straight screws, arcs about an axis, sequences) sampled into N waypoints.

Sampling is uniform in a length that mixes translation and rotation:
length = |translation| + ROTATION_LENGTH_M * |angle|, so a pure wrist turn still gets waypoints.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np
import pinocchio as pin

from domain.ik.errors import IkInputError

ROTATION_LENGTH_M = 0.1
"""Path length counted for one radian of hand rotation [m/rad]."""


class EndEffectorPath(Protocol):
    """A path of hand poses parametrised by s in [0, 1]."""

    def pose(self, s: float) -> pin.SE3:
        """Pose at path parameter s in [0, 1] (world frame) [m, rad]."""
        ...

    def length(self) -> float:
        """Mixed length of the path (see module docstring) [m]."""
        ...


def _check_se3(pose: pin.SE3, name: str) -> None:
    if not isinstance(pose, pin.SE3):
        raise IkInputError(f"{name} must be a pinocchio.SE3, got {type(pose).__name__}")
    if not (np.all(np.isfinite(pose.translation)) and np.all(np.isfinite(pose.rotation))):
        raise IkInputError(f"{name} has NaN or infinite entries")
    r = pose.rotation
    if np.abs(r.T @ r - np.eye(3)).max() > 1e-6 or np.linalg.det(r) < 0:
        raise IkInputError(f"{name}.rotation is not a rotation matrix")


@dataclass(frozen=True)
class LinePath:
    """Geodesic from `start` to `goal`: straight translation, constant-rate rotation."""

    start: pin.SE3
    goal: pin.SE3

    def __post_init__(self) -> None:
        _check_se3(self.start, "LinePath.start")
        _check_se3(self.goal, "LinePath.goal")

    def pose(self, s: float) -> pin.SE3:
        """Pose at s in [0, 1]."""
        rot = pin.exp3(s * pin.log3(self.start.rotation.T @ self.goal.rotation))
        trans = (1 - s) * self.start.translation + s * self.goal.translation
        return pin.SE3(self.start.rotation @ rot, trans)

    def length(self) -> float:
        """Mixed length [m]."""
        angle = np.linalg.norm(pin.log3(self.start.rotation.T @ self.goal.rotation))
        dist = np.linalg.norm(self.goal.translation - self.start.translation)
        return float(dist + ROTATION_LENGTH_M * angle)


@dataclass(frozen=True)
class ArcPath:
    """Rigid rotation of `start` by `angle_rad` about the world axis `axis` through `pivot` [m, rad]."""

    start: pin.SE3
    pivot: np.ndarray
    axis: np.ndarray
    angle_rad: float

    def __post_init__(self) -> None:
        _check_se3(self.start, "ArcPath.start")
        pivot = np.asarray(self.pivot, dtype=float)
        axis = np.asarray(self.axis, dtype=float)
        if pivot.shape != (3,) or axis.shape != (3,):
            raise IkInputError("ArcPath.pivot and ArcPath.axis must have shape (3,)")
        norm = float(np.linalg.norm(axis))
        if not (np.all(np.isfinite(pivot)) and np.isfinite(norm) and norm > 1e-9):
            raise IkInputError("ArcPath.pivot must be finite and ArcPath.axis finite and non-zero")
        if not np.isfinite(self.angle_rad):
            raise IkInputError("ArcPath.angle_rad must be finite")
        object.__setattr__(self, "pivot", pivot)
        object.__setattr__(self, "axis", axis / norm)

    def pose(self, s: float) -> pin.SE3:
        """Pose at s in [0, 1]."""
        rot = pin.exp3(self.axis * self.angle_rad * s)
        trans = self.pivot + rot @ (self.start.translation - self.pivot)
        return pin.SE3(rot @ self.start.rotation, trans)

    def length(self) -> float:
        """Mixed length [m]."""
        offset = self.start.translation - self.pivot
        radius = np.linalg.norm(offset - self.axis * (offset @ self.axis))
        return float((radius + ROTATION_LENGTH_M) * abs(self.angle_rad))


@dataclass(frozen=True)
class PathSequence:
    """Paths followed one after another; each part should start where the previous one ends."""

    parts: tuple[EndEffectorPath, ...]

    def __post_init__(self) -> None:
        if not self.parts:
            raise IkInputError("PathSequence needs at least one part")

    def _lengths(self) -> np.ndarray:
        lengths = np.array([max(p.length(), 1e-9) for p in self.parts])
        return lengths

    def pose(self, s: float) -> pin.SE3:
        """Pose at s in [0, 1], each part getting a share of s proportional to its length."""
        lengths = self._lengths()
        bounds = np.concatenate([[0.0], np.cumsum(lengths) / lengths.sum()])
        k = int(np.clip(np.searchsorted(bounds, s, side="right") - 1, 0, len(self.parts) - 1))
        local = (s - bounds[k]) / (bounds[k + 1] - bounds[k])
        return self.parts[k].pose(float(np.clip(local, 0.0, 1.0)))

    def length(self) -> float:
        """Mixed length [m]."""
        return float(sum(p.length() for p in self.parts))


def sample_path(path: EndEffectorPath, n: int) -> list[pin.SE3]:
    """N waypoints at uniform parameter steps, both ends included (n >= 2)."""
    if n < 2:
        raise IkInputError(f"a path needs at least 2 waypoints, got {n}")
    return [path.pose(k / (n - 1)) for k in range(n)]
