"""Standing robot states: the half-sitting configuration placed at a ground pose (x, y, yaw)."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
import pinocchio as pin

from domain.errors import InvalidValue
from domain.robot import talos
from domain.robot.model import load_talos


@dataclass(frozen=True)
class StandPose:
    """Where the robot stands: midpoint between the soles on the ground and heading [m, m, rad]."""

    x: float
    y: float
    yaw: float

    def __post_init__(self) -> None:
        if not np.all(np.isfinite([self.x, self.y, self.yaw])):
            raise InvalidValue(f"StandPose must be finite, got {self}")

    def se3(self, ground_z: float = 0.0) -> pin.SE3:
        """The stand pose as a rigid transform on the ground plane at height ground_z [m]."""
        c, s = np.cos(self.yaw), np.sin(self.yaw)
        return pin.SE3(np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]), np.array([self.x, self.y, ground_z]))


@cache
def _base_in_stance() -> pin.SE3:
    robot = load_talos()
    data = robot.model.createData()
    pin.framesForwardKinematics(robot.model, data, robot.neutral())
    soles = [data.oMf[robot.frame_id(talos.SOLE_FRAMES[s])].translation for s in ("left", "right")]
    mid = 0.5 * (soles[0] + soles[1])
    return pin.SE3(np.eye(3), -mid)


def standing_configuration(stand: StandPose, ground_z: float = 0.0) -> np.ndarray:
    """Full TALOS configuration in half-sitting whose soles are flat on the ground at `stand` [m, rad]."""
    q = load_talos().neutral()
    base = stand.se3(ground_z) * _base_in_stance()
    q[:7] = pin.SE3ToXYZQUAT(base)
    return q
