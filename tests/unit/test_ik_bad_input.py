"""Bad input and impossible goals give a clear infeasible answer with a reason, never an exception."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from ik_support import standing_q

from domain.ik import (
    IkInputError,
    IkParams,
    Infeasibility,
    LinePath,
    ReachProblem,
    TrajectoryProblem,
    frame_pose,
    solve_reach,
    solve_trajectory,
)


def ahead(arm: str = "left", offset=(0.2, 0.0, 0.2)) -> pin.SE3:
    start = frame_pose(standing_q(), arm)
    return pin.SE3(start.rotation, start.translation + np.array(offset))


def test_unknown_arm() -> None:
    r = solve_reach(ReachProblem("middle", ahead(), standing_q()))
    assert not r.feasible and r.reason is Infeasibility.UNKNOWN_ARM and "middle" in r.message


@pytest.mark.parametrize("frame", ["no_such_frame", "arm_right_7_link", "leg_left_4_link"])
def test_unknown_or_foreign_frame(frame: str) -> None:
    r = solve_reach(ReachProblem("left", ahead(), standing_q(), frame=frame))
    assert not r.feasible and r.reason is Infeasibility.UNKNOWN_FRAME and frame in r.message


def test_model_frame_of_the_arm_is_accepted() -> None:
    q0 = standing_q()
    start = frame_pose(q0, "left", "gripper_left_base_link")
    target = pin.SE3(start.rotation, start.translation + np.array([0.15, 0.0, 0.15]))
    r = solve_reach(ReachProblem("left", target, q0, frame="gripper_left_base_link"))
    assert r.feasible, r.message
    assert np.linalg.norm(frame_pose(r.q, "left", "gripper_left_base_link").translation - target.translation) < 5e-3


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_nan_target(bad: float) -> None:
    target = pin.SE3(np.eye(3), np.array([0.5, bad, 1.0]))
    r = solve_reach(ReachProblem("left", target, standing_q()))
    assert r.reason is Infeasibility.INVALID_INPUT and "NaN" in r.message


def test_non_se3_target() -> None:
    r = solve_reach(ReachProblem("left", np.eye(4), standing_q()))  # type: ignore[arg-type]
    assert r.reason is Infeasibility.INVALID_INPUT and "SE3" in r.message


def test_nan_or_malformed_configuration() -> None:
    q = standing_q()
    q[20] = np.nan
    assert solve_reach(ReachProblem("left", ahead(), q)).reason is Infeasibility.INVALID_INPUT
    r = solve_reach(ReachProblem("left", ahead(), q[:12]))
    assert r.reason is Infeasibility.INVALID_INPUT and "shape" in r.message
    q = standing_q()
    q[3:7] = 0.0
    assert solve_reach(ReachProblem("left", ahead(), q)).reason is Infeasibility.INVALID_INPUT


def test_unreachable_target_reports_best_residual() -> None:
    target = ahead(offset=(1.2, 0.0, 0.0))
    r = solve_reach(ReachProblem("left", target, standing_q()))
    # stretching out, the CoM reaches the support polygon's margin: either reason is honest
    assert not r.feasible and r.reason in (Infeasibility.UNREACHABLE, Infeasibility.BALANCE)
    assert 0.2 < r.position_error_m < 1.2  # it got closer, then stopped
    assert "mm" in r.message
    assert r.iterations <= 100


def test_target_inside_the_torso_is_in_collision() -> None:
    q0 = standing_q()
    torso = q0[:3] + np.array([0.0, 0.0, 0.25])
    r = solve_reach(ReachProblem("left", pin.SE3(np.eye(3), torso), q0))
    assert r.reason is Infeasibility.TARGET_IN_COLLISION and "torso" in r.message
    assert r.compute_time_s < 1.0


def test_target_behind_the_body_is_blocked_by_self_collision() -> None:
    q0 = standing_q()
    start = frame_pose(q0, "left")
    # the right hand's side of the hip: only reachable through the body
    target = pin.SE3(start.rotation, q0[:3] + np.array([0.05, -0.30, -0.05]))
    r = solve_reach(ReachProblem("left", target, q0), IkParams(n_collision=200))
    assert not r.feasible
    assert r.reason in (Infeasibility.TARGET_IN_COLLISION, Infeasibility.UNREACHABLE, Infeasibility.BALANCE)
    assert r.min_distance_m >= 0.01


def test_time_limit_gives_timeout() -> None:
    r = solve_reach(ReachProblem("left", ahead(offset=(1.2, 0, 0)), standing_q()), IkParams(time_limit_s=1e-4))
    assert r.reason is Infeasibility.TIMEOUT
    assert math.isfinite(r.position_error_m)


def test_bad_trajectory_input() -> None:
    q0 = standing_q()
    path = LinePath(frame_pose(q0, "left"), ahead())
    assert solve_trajectory(TrajectoryProblem("leftish", path, q0)).reason is Infeasibility.UNKNOWN_ARM
    r = solve_trajectory(TrajectoryProblem("left", "not a path", q0))  # type: ignore[arg-type]
    assert r.reason is Infeasibility.INVALID_INPUT and r.waypoints == ()


def test_unreachable_trajectory_stops_at_first_bad_waypoint() -> None:
    q0 = standing_q()
    path = LinePath(frame_pose(q0, "left"), ahead(offset=(1.5, 0.0, 0.0)))
    r = solve_trajectory(TrajectoryProblem("left", path, q0), IkParams(n_traj=10))
    assert not r.feasible and r.reason in (Infeasibility.UNREACHABLE, Infeasibility.BALANCE)
    assert "waypoint" in r.message
    assert 1 < len(r.waypoints) < 10
    assert r.q_trajectory.shape == (len(r.waypoints) - 1, 51)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"n_collision": -1},
        {"n_traj": 1},
        {"n_max": 0},
        {"margin_m": float("nan")},
        {"influence_m": 0.005},
        {"damper_gain": 0.0},
        {"time_limit_s": -1.0},
        {"posture_gain": -0.1},
    ],
)
def test_bad_params_raise_naming_the_field(kwargs: dict) -> None:
    with pytest.raises(IkInputError, match=next(iter(kwargs))):
        IkParams(**kwargs)


junk = st.one_of(
    st.none(),
    st.integers(),
    st.text(max_size=5),
    st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=60),
    st.builds(lambda a: np.array(a), st.lists(st.floats(allow_nan=True), min_size=51, max_size=51)),
)


@settings(max_examples=60, deadline=None)
@given(arm=st.one_of(st.sampled_from(["left", "right"]), junk), target=junk, q=junk, frame=st.one_of(st.just("tool"), junk))
def test_no_exception_escapes_for_junk_input(arm, target, q, frame) -> None:
    r = solve_reach(ReachProblem(arm, target, q, frame=frame))  # type: ignore[arg-type]
    assert not r.feasible and r.reason is not None and r.message
    t = solve_trajectory(TrajectoryProblem(arm, target, q, frame=frame))  # type: ignore[arg-type]
    assert not t.feasible and t.reason is not None
