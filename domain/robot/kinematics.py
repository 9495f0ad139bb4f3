"""Forward kinematics of TALOS from a joint-state reading and an estimated base pose."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from domain.robot import talos
from domain.robot.model import RobotModel


def configuration(robot: RobotModel, names: Sequence[str], positions: np.ndarray,
                  base_position: np.ndarray, base_orientation_xyzw: np.ndarray) -> np.ndarray:
    """The Pinocchio configuration for joint readings (unknown names ignored) and a base pose
    ([m], quaternion x, y, z, w)."""
    q = robot.neutral()
    q[:3] = base_position
    q[3:7] = base_orientation_xyzw
    model = robot.model
    for name, value in zip(names, positions, strict=True):
        if model.existJointName(name):
            joint = model.joints[model.getJointId(name)]
            if joint.nq == 1:
                q[joint.idx_q] = value
    return q


def frame_positions(robot: RobotModel, q: np.ndarray, frames: dict[str, str]) -> dict[str, np.ndarray]:
    """World positions [m] of named frames (key → frame name) at configuration q."""
    data = robot.model.createData()
    pin.framesForwardKinematics(robot.model, data, q)
    return {key: data.oMf[robot.frame_id(frame)].translation.copy() for key, frame in frames.items()}


def hand_positions(robot: RobotModel, q: np.ndarray) -> dict[str, np.ndarray]:
    """Positions [m] of both hands (gripper base frames), keyed "left" and "right"."""
    return {side: position for side, (position, _rotation) in hand_poses(robot, q).items()}


def frame_poses(robot: RobotModel, q: np.ndarray, frames: dict[str, str]) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Positions [m] and rotation matrices (world) of named frames (key → frame name) at q."""
    data = robot.model.createData()
    pin.framesForwardKinematics(robot.model, data, q)
    poses = {key: data.oMf[robot.frame_id(frame)] for key, frame in frames.items()}
    return {key: (pose.translation.copy(), pose.rotation.copy()) for key, pose in poses.items()}


def hand_poses(robot: RobotModel, q: np.ndarray) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Positions [m] and rotation matrices (world) of both hands' gripper base frames, keyed
    "left" and "right"."""
    return frame_poses(robot, q, talos.HAND_FRAMES)


def planar_soles(robot: RobotModel, q: np.ndarray) -> tuple[dict[str, np.ndarray], float]:
    """Both soles as planar poses (x [m], y [m], yaw [rad]) in the world, keyed "left" and "right",
    and their mean height [m] (a footstep plan's start)."""
    poses = frame_poses(robot, q, talos.SOLE_FRAMES)
    planar = {side: np.array([p[0], p[1], float(np.arctan2(r[1, 0], r[0, 0]))]) for side, (p, r) in poses.items()}
    return planar, float(np.mean([p[2] for p, _ in poses.values()]))
