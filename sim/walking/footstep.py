"""Footsteps: which foot goes where (an SE(3) sole pose on the ground), with optional swing height and duration."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from sim.errors import BadCommand

SIDES: tuple[str, str] = ("left", "right")


def other_side(side: str) -> str:
    """The opposite foot."""
    if side not in SIDES:
        raise BadCommand(f"foot side must be 'left' or 'right', got {side!r}")
    return "right" if side == "left" else "left"


def rotation_rpy(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Rotation matrix R = Rz(yaw) Ry(pitch) Rx(roll) [rad]."""
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def yaw_of(rotation: np.ndarray) -> float:
    """Heading of a rotation matrix: angle of its x axis projected on the ground [rad]."""
    return math.atan2(float(rotation[1, 0]), float(rotation[0, 0]))


@dataclass(frozen=True)
class Footstep:
    """Put the `side` foot's sole frame at `position` [m] (3,) with `rotation` (3, 3) in the plan
    (odometry) frame. `swing_height_m` [m] is the clearance above the higher of the lift-off and
    landing heights, `duration_s` [s] the whole step (single + double support); None = defaults."""

    side: str
    position: np.ndarray
    rotation: np.ndarray = field(default_factory=lambda: np.eye(3))
    swing_height_m: float | None = None
    duration_s: float | None = None

    def __post_init__(self) -> None:
        other_side(self.side)
        position = np.array(self.position, dtype=float).reshape(-1)
        rotation = np.array(self.rotation, dtype=float)
        if position.shape != (3,) or not np.isfinite(position).all():
            raise BadCommand(f"Footstep.position must be 3 finite numbers [m], got {self.position!r}")
        if rotation.shape != (3, 3) or not np.isfinite(rotation).all():
            raise BadCommand("Footstep.rotation must be a finite 3x3 matrix")
        if np.abs(rotation.T @ rotation - np.eye(3)).max() > 1e-6 or np.linalg.det(rotation) < 0:
            raise BadCommand("Footstep.rotation is not a rotation matrix")
        if self.swing_height_m is not None and not (0.0 <= self.swing_height_m <= 0.3):
            raise BadCommand(f"Footstep.swing_height_m must be in [0, 0.3] m, got {self.swing_height_m}")
        if self.duration_s is not None and not (0.2 <= self.duration_s <= 10.0):
            raise BadCommand(f"Footstep.duration_s must be in [0.2, 10] s, got {self.duration_s}")
        position.flags.writeable = False
        rotation.flags.writeable = False
        object.__setattr__(self, "position", position)
        object.__setattr__(self, "rotation", rotation)

    @classmethod
    def flat(
        cls,
        side: str,
        x: float,
        y: float,
        yaw: float = 0.0,
        z: float = 0.0,
        roll: float = 0.0,
        pitch: float = 0.0,
        swing_height_m: float | None = None,
        duration_s: float | None = None,
    ) -> Footstep:
        """A footstep from x, y, z [m] and roll, pitch, yaw [rad]."""
        return cls(side, np.array([x, y, z]), rotation_rpy(roll, pitch, yaw), swing_height_m, duration_s)

    @property
    def yaw(self) -> float:
        """Heading of the sole [rad]."""
        return yaw_of(self.rotation)
