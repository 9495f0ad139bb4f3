"""IK restarts (IkParams.restarts): a reach that stalls from one start is solved again from nearby
upper-body starts; the answer found is a real solution, the same request gives the same answer."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from actors.ik import IkActor
from domain.execution.geometry import ITEMS
from domain.grounding.world import tea_world
from domain.ik import (
    BoxObstacle,
    HeldItem,
    IkInputError,
    IkParams,
    ReachProblem,
    frame_pose,
    solve_reach,
)
from domain.perception.clouds import pose_matrix

CASE = json.loads((Path(__file__).parent / "data" / "ik_stalled_cup_placement.json").read_text())


def unit(q: list[float]) -> np.ndarray:
    v = np.asarray(q, dtype=float)
    return v / np.linalg.norm(v)


def stalled_case() -> ReachProblem:
    """The logged request: the cup hand to under the bottle, both held, the table an obstacle."""
    c, h = tea_world().supports["table"].box()
    held = tuple(HeldItem(v[0], ITEMS[name].radius_m, ITEMS[name].half_height_m,
                          pin.SE3(pose_matrix(np.asarray(v[1:4]), unit(v[4:]))), name)
                 for name, v in CASE["held_in_tool"].items())
    return ReachProblem(CASE["arm"], pin.SE3(pose_matrix(np.asarray(CASE["target"]), unit(CASE["target_orientation"]))),
                        np.asarray(CASE["q_init"]), held=held,
                        obstacles=(BoxObstacle(pin.SE3(np.eye(3), np.asarray(c)), h, "table"),))


def params(restarts: int) -> IkParams:
    d = IkActor.DEFAULT_PARAMS
    return IkParams(n_collision=d["n_collision"], n_traj=d["n_traj"], com_mode=d["com_mode"], upright_base=d["upright_base"],
                    max_base_shift_m=d["max_base_shift_m"], hold_other_hand=True, restarts=restarts,
                    time_limit_s=60.0)  # the answer must not depend on how loaded the machine is


def test_a_stalled_reach_is_found_from_a_nearby_start_and_is_a_real_solution() -> None:
    problem = stalled_case()
    stalled = solve_reach(problem, params(0))
    assert not stalled.feasible and stalled.position_error_m > 0.05, stalled.message
    found = solve_reach(problem, params(3))
    assert found.feasible, found.message
    assert found.compute_time_s > stalled.compute_time_s  # every try is counted
    hand = frame_pose(found.q, CASE["arm"])
    assert np.linalg.norm(hand.translation - problem.target.translation) <= IkParams().accept_position_m
    assert found.min_held_distance_m >= IkParams().margin_m
    again = solve_reach(problem, params(3))
    assert np.array_equal(again.q, found.q)  # seeded: the same request, the same answer


def test_restarts_do_not_retry_bad_input_and_bad_values_are_named() -> None:
    problem = stalled_case()
    bad = solve_reach(ReachProblem("middle", problem.target, problem.q_init), params(3))
    assert not bad.feasible and bad.reason.value in ("unknown_arm", "invalid_input")
    with pytest.raises(IkInputError, match="restarts"):
        IkParams(restarts=-1)
    with pytest.raises(IkInputError, match="restart_noise_rad"):
        IkParams(restart_noise_rad=0.0)
