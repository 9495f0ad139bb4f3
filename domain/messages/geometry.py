"""Poses: position [m] and unit quaternion (x, y, z, w) in a named frame."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from domain.errors import InvalidValue
from domain.messages.arrays import frozen_array
from domain.messages.base import message
from domain.messages.stamp import Stamp


@message("Pose")
@dataclass(frozen=True)
class Pose:
    """A rigid transform: position [m] (3,) and orientation quaternion (x, y, z, w) (4,), unit norm."""

    position: np.ndarray = field(default_factory=lambda: np.zeros(3))
    orientation: np.ndarray = field(default_factory=lambda: np.array([0.0, 0.0, 0.0, 1.0]))

    def __post_init__(self) -> None:
        object.__setattr__(self, "position", frozen_array(self.position, np.float64, (3,), "Pose.position"))
        quat = frozen_array(self.orientation, np.float64, (4,), "Pose.orientation")
        norm = float(np.linalg.norm(quat))
        if abs(norm - 1.0) > 1e-6:
            raise InvalidValue(f"Pose.orientation must be a unit quaternion (x, y, z, w), norm is {norm:.6f}")
        object.__setattr__(self, "orientation", quat)


@message("PoseStamped")
@dataclass(frozen=True)
class PoseStamped:
    """A pose of `child` expressed in `frame` at a time (e.g. an estimated base pose)."""

    stamp: Stamp
    frame: str
    child: str
    pose: Pose
