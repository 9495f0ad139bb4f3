"""The contract between the simulated robot and its low-level controllers (standing, walking, arms).

At every control tick the world hands the active controller a `ProprioReading` (sensors only,
never ground truth) and applies the `JointCommand` it returns to the position actuators.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

import numpy as np


@dataclass(frozen=True)
class ProprioReading:
    """What the robot senses of itself at one control tick. Joint arrays follow
    `domain.robot.talos.ACTUATED_JOINTS`.

    time_s: robot clock [s]; q [rad], dq [rad/s], tau [N m]; imu_orientation quaternion
    (x, y, z, w) in the world frame; imu_gyro [rad/s] and imu_accel [m/s^2] in the IMU frame;
    wrenches: limb ("left_ankle", "right_ankle", "left_wrist", "right_wrist") → (force [N] (3,),
    torque [N m] (3,)) in the sensor frame.
    """

    time_s: float
    q: np.ndarray
    dq: np.ndarray
    tau: np.ndarray
    imu_orientation: np.ndarray
    imu_gyro: np.ndarray
    imu_accel: np.ndarray
    wrenches: dict[str, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)


@dataclass(frozen=True)
class JointCommand:
    """Targets for the position actuators, in ACTUATED_JOINTS order: q_des [rad], optional
    dq_des [rad/s] and feed-forward torque tau_ff [N m]."""

    q_des: np.ndarray
    dq_des: np.ndarray | None = None
    tau_ff: np.ndarray | None = None


class Controller(Protocol):
    """A low-level controller: called at the control rate with the latest reading."""

    def update(self, reading: ProprioReading) -> JointCommand:
        """Return the joint command for this tick; must not block (a few ms at most)."""
        ...
