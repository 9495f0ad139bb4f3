"""Leg odometry: the base pose from encoders, ankle force sensors and the IMU, never from ground truth.

The loaded foot is an anchor that does not move on the ground; the base pose follows from the
anchor through the leg's forward kinematics, with roll and pitch taken from the IMU (gravity is
observable) and the heading from the IMU relative to its value at the start (it sees a support
foot twisting on the floor; a real gyro's heading drifts slowly), or with imu_yaw=False from the
anchored foot. When the load
moves to the other foot (with hysteresis) that foot is re-anchored where kinematics puts it,
so kinematic errors, joint compliance, slip and tilted landings accumulate as a real robot's do.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from domain.robot import talos
from domain.robot.model import RobotModel
from sim.walking.footstep import rotation_rpy, yaw_of

SWITCH_FRACTION = 0.65
"""Share of the total vertical load the other foot must carry before it becomes the anchor [-]."""


def quat_xyzw_to_matrix(q: np.ndarray) -> np.ndarray:
    """Rotation matrix of a quaternion (x, y, z, w)."""
    x, y, z, w = (float(v) for v in q)
    return pin.Quaternion(w, x, y, z).normalized().toRotationMatrix()


def tilt_and_yaw(rotation: np.ndarray) -> tuple[np.ndarray, float]:
    """Split R = Rz(yaw) @ T into yaw [rad] and the tilt T (roll and pitch only)."""
    yaw = yaw_of(rotation)
    return rotation_rpy(0.0, 0.0, -yaw) @ rotation, yaw


class LegOdometry:
    """Base pose estimate in the odometry (plan) frame from joint angles, foot loads and the IMU.

    imu_frame: the model frame the IMU orientation refers to (the simulated base IMU sits on
    base_link with its axes; TALOS' own imu_link on the torso works too).
    """

    def __init__(self, robot: RobotModel, imu_frame: str = talos.BASE_FRAME, imu_yaw: bool = True) -> None:
        self.robot = robot
        self.model = robot.model
        self.data = robot.model.createData()
        self.actuated_q = np.array([robot.q_index(j) for j in talos.ACTUATED_JOINTS])
        self.sole_ids = {s: robot.frame_id(talos.SOLE_FRAMES[s]) for s in ("left", "right")}
        self.imu_id = robot.frame_id(imu_frame)
        self.imu_yaw = imu_yaw
        self._yaw0 = 0.0
        self._imu_yaw0 = 0.0
        self.com = np.zeros(3)
        self.q = robot.neutral()
        self.anchor_side = "left"
        self.anchor: tuple[np.ndarray, np.ndarray] = (np.zeros(3), np.eye(3))
        self.base_position = np.zeros(3)
        self.base_rotation = np.eye(3)
        self.base_sole: dict[str, pin.SE3] = {}
        self.switches = 0

    def _kinematics(self, actuated: np.ndarray) -> None:
        q = self.q
        q[:3] = 0.0
        q[3:7] = (0.0, 0.0, 0.0, 1.0)
        q[self.actuated_q] = actuated
        pin.forwardKinematics(self.model, self.data, q)
        pin.updateFramePlacements(self.model, self.data)
        self.base_sole = {s: self.data.oMf[i].copy() for s, i in self.sole_ids.items()}
        self.com_base = np.array(pin.centerOfMass(self.model, self.data, q, False))

    def base_rotation_from_imu(self, imu_orientation: np.ndarray) -> np.ndarray:
        """World rotation of the base given the IMU frame's orientation (x, y, z, w)."""
        r_imu = quat_xyzw_to_matrix(imu_orientation)
        return r_imu @ self.data.oMf[self.imu_id].rotation.T

    def reset(self, actuated: np.ndarray, imu_orientation: np.ndarray, base_xy_yaw: tuple[float, float, float],
              ground_z: float = 0.0) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """Start the estimate: the base at (x, y, yaw) [m, rad], the lower sole at ground_z [m].
        Returns both sole poses in the odometry frame."""
        self._kinematics(actuated)
        tilt, _ = tilt_and_yaw(self.base_rotation_from_imu(imu_orientation))
        x, y, yaw = base_xy_yaw
        _, self._imu_yaw0 = tilt_and_yaw(self.base_rotation_from_imu(imu_orientation))
        self._yaw0 = yaw
        self.base_rotation = rotation_rpy(0.0, 0.0, yaw) @ tilt
        soles = {s: self.base_rotation @ m.translation for s, m in self.base_sole.items()}
        z = ground_z - min(float(p[2]) for p in soles.values())
        self.base_position = np.array([x, y, z])
        feet = {s: (self.base_position + soles[s], self.base_rotation @ self.base_sole[s].rotation) for s in soles}
        self.anchor_side = "left"
        self.anchor = feet["left"]
        self.com = self.base_position + self.base_rotation @ self.com_base
        return feet

    def update(self, actuated: np.ndarray, imu_orientation: np.ndarray, loads: dict[str, float]) -> None:
        """One estimate from joint angles, the IMU orientation and the vertical foot loads [N]."""
        self._kinematics(actuated)
        total = max(1e-6, loads.get("left", 0.0) + loads.get("right", 0.0))
        other = "right" if self.anchor_side == "left" else "left"
        if loads.get(other, 0.0) > SWITCH_FRACTION * total and total > 50.0:
            self.anchor = self.sole_pose(other)
            self.anchor_side = other
            self.switches += 1
        tilt, imu_yaw = tilt_and_yaw(self.base_rotation_from_imu(imu_orientation))
        foot = self.base_sole[self.anchor_side]
        if self.imu_yaw:
            # heading from the IMU relative to its start (sees a support foot twisting on the floor)
            yaw = self._yaw0 + math.remainder(imu_yaw - self._imu_yaw0, 2 * math.pi)
        else:
            # yaw of the base from the anchored foot: R_anchor = R_base @ R_base_sole
            _, yaw = tilt_and_yaw(self.anchor[1] @ foot.rotation.T)
        self.base_rotation = rotation_rpy(0.0, 0.0, yaw) @ tilt
        self.base_position = self.anchor[0] - self.base_rotation @ foot.translation
        self.com = self.base_position + self.base_rotation @ self.com_base

    def sole_pose(self, side: str) -> tuple[np.ndarray, np.ndarray]:
        """Current estimate of a sole's pose in the odometry frame (position [m], rotation)."""
        m = self.base_sole[side]
        return self.base_position + self.base_rotation @ m.translation, self.base_rotation @ m.rotation

    @property
    def yaw(self) -> float:
        """Heading of the base [rad]."""
        return math.atan2(float(self.base_rotation[1, 0]), float(self.base_rotation[0, 0]))
