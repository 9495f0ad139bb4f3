"""The IK problems of the motion kinds the IK actor serves: "reach" (the tool frame to a pose; the
arm moves there in joint space), "line" (the tool frame along the straight line and constant-rate
turn to a pose, as waypoints: a held item keeps its attitude on the way), "approach" (straight in
along the tool's approach axis from a pre-grasp pose) and "pour" (lift, then tilt about an axis
through a pivot)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from domain.ik.api import frame_pose
from domain.ik.environment import BoxObstacle
from domain.ik.errors import IkInputError
from domain.ik.held import HeldItem
from domain.ik.paths import LinePath, PathSequence
from domain.ik.problem import ReachProblem, TrajectoryProblem
from domain.ik.task_paths import pouring_path, reach_path

KINDS: tuple[str, ...] = ("reach", "line", "approach", "pour")


def motion_problem(kind: str, arm: str, target: pin.SE3, q_init: np.ndarray, held: tuple[HeldItem, ...] = (),
                   obstacles: tuple[BoxObstacle, ...] = (), tilt_axis: np.ndarray | None = None, lift_m: float = 0.05,
                   tilt_rad: float = 1.2, held_obstacles: tuple[BoxObstacle, ...] = ()) -> ReachProblem | TrajectoryProblem:
    """The problem of one motion request from the full configuration `q_init` [m, rad]; for "pour",
    `target`'s position is the pivot [m], `tilt_axis` the world axis (default +x) [-].
    `held_obstacles`: boxes kept off the held items only."""
    if kind == "reach":
        return ReachProblem(arm, target, q_init, obstacles=obstacles, held=held, held_obstacles=held_obstacles)
    if kind == "line":
        return TrajectoryProblem(arm, PathSequence((LinePath(frame_pose(q_init, arm), target),)), q_init,
                                 obstacles=obstacles, held=held, held_obstacles=held_obstacles)
    if kind == "approach":
        return TrajectoryProblem(arm, reach_path(frame_pose(q_init, arm), target), q_init, obstacles=obstacles,
                                 held=held, held_obstacles=held_obstacles)
    if kind == "pour":
        axis = np.array([1.0, 0.0, 0.0]) if tilt_axis is None else np.asarray(tilt_axis, dtype=float)
        path = pouring_path(frame_pose(q_init, arm), target.translation, axis, lift_m=lift_m, tilt_rad=tilt_rad)
        return TrajectoryProblem(arm, path, q_init, obstacles=obstacles, held=held, held_obstacles=held_obstacles)
    raise IkInputError(f"unknown motion kind {kind!r}; kinds: {', '.join(KINDS)}")
