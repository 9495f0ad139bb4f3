"""Where the head looks: the head joints [rad] that point the camera's optical axis at a point, the
rest of the body as it is (or as a planned motion will have it).

The head camera looks along +x of its frame (`rgbd_link`; the sim's camera casts its rays so). Held
at the walk's fixed look (pitched down 0.78 rad), the cup left the image entirely once the torso
bent 0.73 rad and turned 0.5-0.9 rad to reach it (0 of 208 cup pixels at the pre-grasp and grasp
poses, in-process sim), and the tracker, seeing nothing of it, slid 5-17 cm off it: the hand
followed the slid track and closed beside the cup.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from domain.execution.errors import ExecutionError
from domain.robot import talos
from domain.robot.model import RobotModel

CAMERA_FRAME = "rgbd_link"


def _bearing(robot: RobotModel, data: pin.Data, q: np.ndarray, target: np.ndarray, camera: int) -> np.ndarray:
    """The target's direction in the camera frame, as (left, up) over forward: (0, 0) when centred."""
    pin.framesForwardKinematics(robot.model, data, q)
    frame = data.oMf[camera]
    d = frame.rotation.T @ (target - frame.translation)
    forward = max(float(d[0]), 1e-6)  # a target behind the camera counts as far off to the side
    return np.array([d[1] / forward, d[2] / forward])


def gaze_at(robot: RobotModel, q: np.ndarray, target: np.ndarray, camera_frame: str = CAMERA_FRAME,
            head_joints: tuple[str, str] = talos.HEAD_JOINTS, iterations: int = 10) -> np.ndarray:
    """Head joint positions [rad] (in `head_joints` order: pitch, yaw) that centre `target` [m]
    (world frame) in the camera's image for the configuration `q` (its head joints ignored), kept
    within the joint limits (the target may then stay off centre)."""
    point = np.asarray(target, dtype=float)
    if point.shape != (3,) or not np.all(np.isfinite(point)):
        raise ExecutionError(f"gaze target must be 3 finite numbers [m], got {target!r}")
    camera = robot.frame_id(camera_frame)
    index = [robot.q_index(j) for j in head_joints]
    model = robot.model
    low = np.array([model.lowerPositionLimit[i] for i in index])
    high = np.array([model.upperPositionLimit[i] for i in index])
    work = np.array(q, dtype=float)
    data = model.createData()
    head = np.clip(work[index], low, high)
    step = 1e-4
    for _ in range(max(1, iterations)):
        work[index] = head
        error = _bearing(robot, data, work, point, camera)
        if float(np.max(np.abs(error))) < 1e-4:
            break
        jacobian = np.empty((2, 2))
        for k in range(2):
            probe = work.copy()
            probe[index[k]] += step
            jacobian[:, k] = (_bearing(robot, data, probe, point, camera) - error) / step
        delta = np.linalg.lstsq(jacobian, -error, rcond=None)[0]
        delta = np.clip(delta, -0.5, 0.5)  # Newton steps bounded: the bearing is a tangent, steep far off
        head = np.clip(head + delta, low, high)
    return head


def gazes_along(robot: RobotModel, q: np.ndarray, names: tuple[str, ...] | list[str], positions: np.ndarray,
                target: np.ndarray) -> np.ndarray:
    """The head joints [rad] (K x 2) that centre `target` [m] at each of a motion's K waypoints:
    `q` with the named joints set to each row of `positions` (K x len(names)) [rad]."""
    work = np.array(q, dtype=float)
    rows = np.asarray(positions, dtype=float)
    out = np.empty((len(rows), 2))
    for k, row in enumerate(rows):
        for name, value in zip(names, row, strict=True):
            work[robot.q_index(name)] = value
        out[k] = gaze_at(robot, work, target)
    return out


def off_centre_rad(robot: RobotModel, q: np.ndarray, target: np.ndarray, camera_frame: str = CAMERA_FRAME) -> float:
    """The angle [rad] between the camera's optical axis and the direction to `target` [m]."""
    data = robot.model.createData()
    pin.framesForwardKinematics(robot.model, data, np.asarray(q, dtype=float))
    frame = data.oMf[robot.frame_id(camera_frame)]
    d = np.asarray(target, dtype=float) - frame.translation
    axis = frame.rotation[:, 0]
    return math.acos(max(-1.0, min(1.0, float(axis @ d) / max(float(np.linalg.norm(d)), 1e-12))))
