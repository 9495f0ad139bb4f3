"""End-effector paths of the thesis tasks: door opening (Fig. 7.14), reach to a bottle, pouring."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from domain.ik.errors import IkInputError
from domain.ik.paths import ArcPath, LinePath, PathSequence

UP = np.array([0.0, 0.0, 1.0])


def approach_offset(grasp: pin.SE3, distance_m: float) -> pin.SE3:
    """The pre-grasp pose: `grasp` moved back by `distance_m` against the approach axis.

    The tool frame approaches along its -z axis (fingers point along -z), so back is +z [m].
    """
    return pin.SE3(grasp.rotation, grasp.translation + grasp.rotation[:, 2] * distance_m)


def reach_path(start: pin.SE3, grasp: pin.SE3, approach_m: float = 0.10) -> PathSequence:
    """Reach from the current hand pose to a pre-grasp pose, then straight in along the approach axis."""
    pre = approach_offset(grasp, approach_m)
    return PathSequence((LinePath(start, pre), LinePath(pre, grasp)))


def door_opening_path(
    grasp: pin.SE3,
    lever_pivot: np.ndarray,
    door_normal: np.ndarray,
    hinge_point: np.ndarray,
    lever_turn_rad: float = 0.5,
    open_angle_rad: float = 0.25,
    push: bool = False,
) -> PathSequence:
    """Door opening (thesis Fig. 7.14): turn the lever, then pull (or push) the door open on its arc.

    grasp: tool pose on the lever [m, rad]; lever_pivot: a point of the lever's rotation axis [m];
    door_normal: unit vector from the door towards the robot; the lever turns about it
    (downwards), the door about the vertical axis through `hinge_point` [m].
    The rotation senses are chosen from the geometry: the lever's grasp point goes down and the
    handle moves towards the robot (pull door) or away from it (`push=True`, as at the DRC).
    """
    normal = np.asarray(door_normal, dtype=float)
    if normal.shape != (3,) or not np.isfinite(normal).all() or np.linalg.norm(normal) < 1e-9:
        raise IkInputError("door_normal must be a finite non-zero 3-vector")
    normal = normal / np.linalg.norm(normal)
    pivot = np.asarray(lever_pivot, dtype=float)
    hinge = np.asarray(hinge_point, dtype=float)
    lever_arm = grasp.translation - pivot
    # lever: rotate about +-normal so that the grasp point moves down
    down_sign = -1.0 if np.cross(normal, lever_arm) @ UP > 0 else 1.0
    turn = ArcPath(grasp, pivot, normal * down_sign, abs(lever_turn_rad))
    turned = turn.pose(1.0)
    back = ArcPath(turned, pivot, normal * down_sign, -abs(lever_turn_rad))
    # door: rotate about +-z through the hinge so that the handle moves towards (away from) the robot
    radius = grasp.translation - hinge
    pull_sign = 1.0 if np.cross(UP, radius) @ normal > 0 else -1.0
    if push:
        pull_sign = -pull_sign
    opened = ArcPath(back.pose(1.0), hinge, UP * pull_sign, abs(open_angle_rad))
    return PathSequence((turn, back, opened))


def pouring_path(
    hold: pin.SE3, spout: np.ndarray, tilt_axis: np.ndarray, lift_m: float = 0.05, tilt_rad: float = 1.2
) -> PathSequence:
    """Pouring: lift the held bottle by `lift_m`, then tilt it by `tilt_rad` about `tilt_axis` through the spout."""
    lifted = pin.SE3(hold.rotation, hold.translation + UP * lift_m)
    spout_lifted = np.asarray(spout, dtype=float) + UP * lift_m
    return PathSequence((LinePath(hold, lifted), ArcPath(lifted, spout_lifted, tilt_axis, tilt_rad)))
