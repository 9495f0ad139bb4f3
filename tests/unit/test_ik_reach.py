"""Single-waypoint whole-body reaches: every feasible answer meets the must-hold properties."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from hypothesis import given, settings
from hypothesis import strategies as st
from ik_support import (
    POS_TOL_M,
    ROT_TOL_RAD,
    check_solution,
    full_fk,
    pose_error,
    standing_q,
    tool_pose_full,
)

from domain.ik import IkParams, ReachProblem, frame_pose, solve_reach


def reachable_target(arm: str, seed: int) -> pin.SE3:
    """A target that the arm alone reaches: FK of a random arm posture around the default one."""
    from domain.robot.model import load_talos

    robot = load_talos()
    rng = np.random.default_rng(seed)
    q = standing_q()
    for i in range(1, 8):
        idx = robot.q_index(f"arm_{arm}_{i}_joint")
        lo, hi = robot.model.lowerPositionLimit[idx], robot.model.upperPositionLimit[idx]
        q[idx] = np.clip(q[idx] + rng.uniform(-0.6, 0.6), lo + 0.1, hi - 0.1)
    q[robot.q_index(f"arm_{arm}_4_joint")] = min(q[robot.q_index(f"arm_{arm}_4_joint")], -0.3)
    if arm == "left":
        q[robot.q_index("arm_left_2_joint")] = max(q[robot.q_index("arm_left_2_joint")], 0.15)
    else:
        q[robot.q_index("arm_right_2_joint")] = min(q[robot.q_index("arm_right_2_joint")], -0.15)
    return frame_pose(q, arm)


@settings(max_examples=25, deadline=None)
@given(arm=st.sampled_from(["left", "right"]), seed=st.integers(0, 100_000), n=st.sampled_from([0, 10, 30, 100]))
def test_feasible_reaches_meet_target_limits_balance_and_margin(arm: str, seed: int, n: int) -> None:
    q0 = standing_q()
    target = reachable_target(arm, seed)
    params = IkParams(n_collision=n)
    result = solve_reach(ReachProblem(arm, target, q0), params)
    if not result.feasible:
        assert result.reason is not None and result.message
        assert np.isfinite(result.position_error_m)
        return
    pe, re = pose_error(tool_pose_full(result.q, arm), target)
    assert pe <= POS_TOL_M and re <= ROT_TOL_RAD
    assert result.iterations <= params.n_max
    check_solution(result.q, q0, params)


def test_most_arm_reachable_targets_are_solved() -> None:
    q0 = standing_q()
    solved = 0
    for seed in range(20):
        arm = "left" if seed % 2 else "right"
        result = solve_reach(ReachProblem(arm, reachable_target(arm, seed), q0), IkParams(n_collision=30))
        solved += result.feasible
    assert solved >= 16


def test_forward_reach_uses_the_whole_body_and_keeps_balance() -> None:
    q0 = standing_q()
    start = frame_pose(q0, "left")
    target = pin.SE3(start.rotation, start.translation + np.array([0.35, -0.1, 0.3]))
    params = IkParams(n_collision=30, com_mode="hold")
    result = solve_reach(ReachProblem("left", target, q0), params)
    assert result.feasible, result.message
    assert result.position_error_m <= params.accept_position_m
    moved = np.abs(result.q[7:19] - q0[7:19]).max()  # legs moved to hold the CoM
    assert moved > 1e-3
    check_solution(result.q, q0, params)
    _, data = full_fk(result.q)
    _, data0 = full_fk(q0)
    assert np.linalg.norm(data.com[0][:2] - data0.com[0][:2]) < 2e-3  # CoM held


def test_default_reach_keeps_the_legs_nearly_still() -> None:
    q0 = standing_q()
    start = frame_pose(q0, "left")
    target = pin.SE3(start.rotation, start.translation + np.array([0.15, -0.05, 0.15]))
    result = solve_reach(ReachProblem("left", target, q0), IkParams())
    assert result.feasible
    assert np.abs(result.q[7:19] - q0[7:19]).max() < 0.04
    assert np.abs(result.q[:3] - q0[:3]).max() < 0.04


def test_result_reports_iterations_time_and_closest_pair() -> None:
    q0 = standing_q()
    start = frame_pose(q0, "right")
    target = pin.SE3(start.rotation, start.translation + np.array([0.2, 0.0, 0.2]))
    result = solve_reach(ReachProblem("right", target, q0), IkParams(n_collision=30))
    assert result.feasible
    assert 1 <= result.iterations <= 100
    assert result.compute_time_s > 0
    assert result.closest_pair != ("", "") and result.min_distance_m >= 0.01


def test_zero_pairs_reports_no_distance() -> None:
    q0 = standing_q()
    start = frame_pose(q0, "right")
    target = pin.SE3(start.rotation, start.translation + np.array([0.1, 0.0, 0.1]))
    result = solve_reach(ReachProblem("right", target, q0), IkParams(n_collision=0))
    assert result.feasible and result.min_distance_m == float("inf")


def test_answers_do_not_depend_on_earlier_calls() -> None:
    """coal's GJK warm starts are reset per solve: the same problem gives the same answer."""
    q0 = standing_q()
    start = frame_pose(q0, "left")
    problem = ReachProblem("left", pin.SE3(start.rotation, q0[:3] + np.array([0.05, -0.30, -0.05])), q0)
    params = IkParams(n_collision=200)
    first = solve_reach(problem, params)
    for offset in ([0.3, 0.0, 0.2], [1.2, 0.0, 0.0], [0.1, -0.2, 0.3]):
        solve_reach(ReachProblem("left", pin.SE3(start.rotation, start.translation + np.array(offset)), q0), params)
    again = solve_reach(problem, params)
    assert again.reason == first.reason and again.iterations == first.iterations
    assert np.array_equal(again.q, first.q)


def test_pelvis_stays_within_its_interval() -> None:
    q0 = standing_q()
    start = frame_pose(q0, "left")
    for offset in ([0.35, -0.1, 0.3], [0.3, 0.2, -0.2], [0.1, -0.35, 0.2]):
        target = pin.SE3(start.rotation, start.translation + np.array(offset))
        for bound in (0.02, 0.05):
            r = solve_reach(ReachProblem("left", target, q0), IkParams(max_base_shift_m=bound))
            assert np.abs(r.q[:2] - q0[:2]).max() <= bound + 1e-3
            if not r.feasible:
                assert r.reason is not None and r.message
