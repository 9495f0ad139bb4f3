"""plan_motion: IK answer as a timed joint trajectory with predicted q_M, q_E and duration."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from ik_support import standing_q
from test_ik_trajectory import door_path

from domain.ik import IkParams, Infeasibility, ReachProblem, TrajectoryProblem, frame_pose
from domain.motion_quality.errors import MotionQualityInputError
from domain.motion_quality.motion_plan import COMMANDED_JOINTS, interpolate_quality, plan_motion
from domain.motion_quality.table import QualityTimeEntry, QualityTimeTable
from domain.robot.model import load_talos

QE = QualityTimeTable(
    "E:door",
    tuple(QualityTimeEntry({"speed_fraction": f}, time_s=1.0 / f, quality=1.0 - (f - 0.1) / 0.9) for f in (0.1, 0.55, 1.0)),
)


def test_trajectory_plan_is_timed_and_predicts_quality() -> None:
    q0 = standing_q()
    params = IkParams(n_collision=30, n_traj=10)
    plan = plan_motion(TrajectoryProblem("left", door_path(), q0), params, 0.5, execution_table=QE)
    assert plan.feasible
    assert plan.positions.shape == (10, len(COMMANDED_JOINTS)) and plan.times_s.shape == (10,)
    assert np.all(np.diff(plan.times_s) > 0) and plan.duration_s == plan.times_s[-1]
    assert plan.q_m == pytest.approx(30 / 883 * 5 / 15)
    assert plan.q_e == pytest.approx(1 - 0.4 / 0.9)
    robot = load_talos()
    last = plan.ik.q_trajectory[-1]
    for k, name in enumerate(COMMANDED_JOINTS):
        assert plan.positions[-1, k] == last[robot.q_index(name)]
    slower = plan_motion(TrajectoryProblem("left", door_path(), q0), params, 0.25)
    assert slower.duration_s == pytest.approx(2 * plan.duration_s)
    assert slower.q_e is None


def test_reach_plan_and_infeasible_answer() -> None:
    q0 = standing_q()
    start = frame_pose(q0, "right")
    ok = plan_motion(ReachProblem("right", pin.SE3(start.rotation, start.translation + [0.1, 0, 0.1]), q0), IkParams(), 1.0)
    assert ok.feasible and ok.positions.shape == (1, len(COMMANDED_JOINTS)) and ok.duration_s > 0
    bad = plan_motion(ReachProblem("tail", start, q0), IkParams(), 1.0)
    assert not bad.feasible and bad.reason is Infeasibility.UNKNOWN_ARM and bad.positions.shape[0] == 0
    with pytest.raises(MotionQualityInputError):
        plan_motion(ReachProblem("right", start, q0), IkParams(), 0.05)


def test_interpolate_quality_clamps_and_interpolates() -> None:
    assert interpolate_quality(QE, "speed_fraction", 0.0) == 1.0
    assert interpolate_quality(QE, "speed_fraction", 2.0) == 0.0
    assert interpolate_quality(QE, "speed_fraction", 0.325) == pytest.approx(0.75)
    with pytest.raises(MotionQualityInputError):
        interpolate_quality(QE, "n_traj", 3)


def test_a_line_motion_keeps_the_hand_on_the_straight_line_to_its_target() -> None:
    """The "line" kind: waypoints along the straight line (and constant-rate turn) to the target,
    so a held item keeps its attitude on the way; "reach" gives one configuration at the target."""
    from domain.ik.requests import motion_problem

    q0 = standing_q()
    start = frame_pose(q0, "left")
    turn = pin.exp3(np.array([0.0, 0.0, 0.3]))
    target = pin.SE3(turn @ start.rotation, start.translation + np.array([0.08, -0.06, 0.05]))
    problem = motion_problem("line", "left", target, q0)
    assert isinstance(problem, TrajectoryProblem)
    plan = plan_motion(problem, IkParams(n_collision=30, n_traj=6), 0.5)
    assert plan.feasible, plan.message
    waypoints = plan.ik.q_trajectory
    assert len(waypoints) == 6
    direction = (target.translation - start.translation) / np.linalg.norm(target.translation - start.translation)
    for q in waypoints:
        hand = frame_pose(q, "left")
        offset = hand.translation - start.translation
        off_line = offset - (offset @ direction) * direction
        assert np.linalg.norm(off_line) < 0.004  # on the line, within the IK's acceptance
        tilt = np.degrees(np.arccos(np.clip((hand.rotation @ start.rotation.T)[2, 2], -1.0, 1.0)))
        assert tilt < 1.0  # the turn is about the vertical only: no tilt on the way
    assert np.linalg.norm(frame_pose(waypoints[-1], "left").translation - target.translation) < 0.004
    assert isinstance(motion_problem("reach", "left", target, q0), ReachProblem)
