"""Trajectories along the thesis task paths: door opening, reach to a bottle, pouring."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from ik_support import (
    POS_TOL_M,
    ROT_TOL_RAD,
    check_solution,
    pose_error,
    standing_q,
    tool_pose_full,
)

from domain.ik import (
    IkParams,
    TrajectoryProblem,
    door_opening_path,
    frame_pose,
    pouring_path,
    reach_path,
    solve_trajectory,
)

LEVER_GRASP = np.column_stack([[0, -1, 0], [0, 0, 1], [-1, 0, 0]]).astype(float)
"""Tool axes for a horizontal lever in front of the robot: approach +x, fingers close vertically."""
SIDE_GRASP = np.column_stack([[0, 0, 1], [0, 1, 0], [-1, 0, 0]]).astype(float)
"""Tool axes for an upright bottle in front: approach +x, fingers close horizontally."""


def door_path():
    grasp = pin.SE3(LEVER_GRASP, np.array([0.6, 0.3, 1.0]))
    return door_opening_path(
        grasp,
        lever_pivot=np.array([0.6, 0.38, 1.0]),
        door_normal=np.array([-1.0, 0.0, 0.0]),
        hinge_point=np.array([0.6, -0.45, 1.0]),
    )


def bottle_path(q0: np.ndarray):
    grasp = pin.SE3(SIDE_GRASP, np.array([0.45, 0.25, 0.85]))
    return reach_path(frame_pose(q0, "left"), grasp)


def pour_path():
    hold = pin.SE3(SIDE_GRASP, np.array([0.4, 0.2, 0.95]))
    return pouring_path(hold, spout=np.array([0.4, 0.2, 1.05]), tilt_axis=np.array([1.0, 0.0, 0.0]), tilt_rad=-1.0)


@pytest.mark.parametrize("task", ["door", "bottle", "pour"])
@pytest.mark.parametrize("n_traj", [5, 12])
def test_task_trajectories_are_feasible_and_every_waypoint_holds(task: str, n_traj: int) -> None:
    q0 = standing_q()
    path = {"door": door_path(), "bottle": bottle_path(q0), "pour": pour_path()}[task]
    params = IkParams(n_collision=30, n_traj=n_traj)
    result = solve_trajectory(TrajectoryProblem("left", path, q0), params)
    assert result.feasible, result.message
    assert len(result.waypoints) == n_traj
    assert result.targets.shape == (n_traj, 4, 4)
    assert result.q_trajectory.shape == (n_traj, 51)
    for q, target in zip(result.q_trajectory, result.targets, strict=True):
        pe, re = pose_error(tool_pose_full(q, "left"), pin.SE3(target))
        assert pe <= POS_TOL_M and re <= ROT_TOL_RAD
        check_solution(q, q0, params)
    assert result.min_distance_m >= params.margin_m
    assert result.iterations == sum(w.iterations for w in result.waypoints)


def test_waypoints_follow_the_path_in_order() -> None:
    q0 = standing_q()
    result = solve_trajectory(TrajectoryProblem("left", door_path(), q0), IkParams(n_traj=8))
    assert result.feasible
    hinge = np.array([0.6, -0.45])
    # the last waypoints are on the door arc: constant distance to the hinge axis
    radii = [np.linalg.norm(t[:2, 3] - hinge) for t in result.targets[-3:]]
    assert np.ptp(radii) < 1e-9
    # consecutive joint configurations change smoothly (warm start: no jumps)
    steps = np.abs(np.diff(result.q_trajectory[1:, 7:], axis=0)).max()  # after the initial reach
    assert steps < 0.4


def test_right_arm_door_mirror() -> None:
    q0 = standing_q()
    grasp = pin.SE3(LEVER_GRASP, np.array([0.6, -0.3, 1.0]))
    path = door_opening_path(
        grasp, np.array([0.6, -0.38, 1.0]), np.array([-1.0, 0.0, 0.0]), np.array([0.6, 0.45, 1.0])
    )
    result = solve_trajectory(TrajectoryProblem("right", path, q0), IkParams(n_traj=6))
    assert result.feasible, result.message
