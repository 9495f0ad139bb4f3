"""The executor's pure decisions: parsing symbolic actions, grasp and pour poses from tracked
poses, the local-feedback re-plan rule, and the P/M/E clock."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from domain.errors import InvalidValue
from domain.execution import (
    ITEMS,
    FeedbackParams,
    PmeClock,
    Pour,
    ReachGrasp,
    UnknownAction,
    lifted,
    parse_action,
    pour_poses,
    side_grasp,
    target_moved,
)
from domain.execution.errors import ExecutionError

ITEM_NAMES = frozenset({"plastic_bottle", "cup"})
SUPPORTS = frozenset({"table"})


def test_actions_parse_by_name_and_symbols() -> None:
    assert parse_action("reach_grasp", ("larm", "plastic_bottle", "table"), ITEM_NAMES, SUPPORTS) == \
        ReachGrasp("larm", "plastic_bottle", "table")
    assert parse_action("pour", ["larm", "rarm", "plastic_bottle", "cup"], ITEM_NAMES, SUPPORTS) == \
        Pour("larm", "rarm", "plastic_bottle", "cup")


@pytest.mark.parametrize(("name", "args", "fragment"), [
    ("juggle", ("larm",), "unknown action 'juggle'"),
    ("pick", ("larm", "cup"), "takes 3 arguments"),
    ("pick", ("leg", "cup", "table"), "'leg' is not a known arm"),
    ("reach_put", ("rarm", "cup", "floor"), "'floor' is not a known support"),
    ("release", ("rarm", "teapot"), "'teapot' is not a known item"),
    ("pour", ("larm", "larm", "plastic_bottle", "cup"), "two different arms"),
])
def test_bad_actions_are_refused_naming_the_fault(name: str, args: tuple[str, ...], fragment: str) -> None:
    with pytest.raises(UnknownAction, match=fragment) as info:
        parse_action(name, args, ITEM_NAMES, SUPPORTS)
    assert isinstance(info.value, InvalidValue)


coords = st.floats(-2.0, 2.0, allow_nan=False)


@settings(max_examples=60, deadline=None)
@given(x=st.floats(0.3, 1.0), y=st.floats(-0.5, 0.5), vx=coords, vy=coords, side=st.sampled_from(["left", "right"]))
def test_side_grasp_faces_the_item_from_the_robot(x: float, y: float, vx: float, vy: float, side: str) -> None:
    centre = np.array([x, y, 0.82])
    if math.hypot(x - vx, y - vy) < 0.05:
        return
    item = ITEMS["plastic_bottle"]
    tool = side_grasp(centre, item, side, np.array([vx, vy]))
    rot = tool[:3, :3]
    assert np.allclose(rot.T @ rot, np.eye(3), atol=1e-9) and np.linalg.det(rot) == pytest.approx(1.0)
    assert np.allclose(tool[:3, 3], centre + [0, 0, item.grasp_dz_m])
    approach = -rot[:, 2]
    towards = np.array([x - vx, y - vy]) / math.hypot(x - vx, y - vy)
    assert approach[:2] @ towards == pytest.approx(math.cos(0.4))  # horizontal part points at the item
    assert approach[2] == pytest.approx(-math.sin(0.4))  # tilted down
    assert abs(rot[2, 1]) < 1e-9  # fingers close horizontally
    # the right hand's frame is the left's turned half a turn about the approach
    other = side_grasp(centre, item, "right" if side == "left" else "left", np.array([vx, vy]))
    assert np.allclose(other[:3, 2], rot[:, 2]) and np.allclose(other[:3, 1], -rot[:, 1])


def test_side_grasp_matches_the_sim_grasp_test_pose() -> None:
    from tests.scenario.test_sim_grasp import FLIP_ABOUT_APPROACH, SIDE_GRASP

    left = side_grasp(np.array([0.5, 0.22, 0.82]), ITEMS["plastic_bottle"], "left", np.array([0.0, 0.22]))
    right = side_grasp(np.array([0.5, -0.22, 0.8]), ITEMS["cup"], "right", np.array([0.0, -0.22]))
    assert np.allclose(left[:3, :3], SIDE_GRASP) and np.allclose(right[:3, :3], SIDE_GRASP @ FLIP_ABOUT_APPROACH)


def test_bad_geometry_input_is_refused() -> None:
    with pytest.raises(ExecutionError, match="side"):
        side_grasp(np.zeros(3), ITEMS["cup"], "middle", np.ones(2))
    with pytest.raises(ExecutionError, match="straight above"):
        side_grasp(np.array([0.5, 0.0, 0.8]), ITEMS["cup"], "left", np.array([0.5, 0.0]))
    with pytest.raises(ExecutionError, match="item_center"):
        side_grasp(np.array([np.nan, 0, 0]), ITEMS["cup"], "left", np.zeros(2))
    with pytest.raises(ExecutionError, match="height_m"):
        lifted(np.eye(4), math.inf)


@given(tilt=st.floats(0.9, 1.4), clearance=st.floats(0.0, 0.15), dx=st.floats(-0.1, 0.1))
def test_pour_places_the_cup_at_the_spot_and_the_tilted_bottle_top_over_its_opening(
        tilt: float, clearance: float, dx: float) -> None:
    bottle, cup = ITEMS["plastic_bottle"], ITEMS["cup"]
    cup_c, bottle_c = np.array([0.5, -0.22, 0.92]), np.array([0.5 + dx, 0.22, 0.93])
    hold_tool = side_grasp(cup_c, cup, "right", np.zeros(2))
    pour_tool = side_grasp(bottle_c, bottle, "left", np.zeros(2))
    spot = np.array([0.45, -0.05, 0.9])
    placed = pour_poses(hold_tool, cup_c, cup, pour_tool, bottle_c, bottle, spot, clearance, tilt, lift_m=0.05)
    # hands keep their orientation and move with the items they hold
    assert np.allclose(placed.hold_tool[:3, :3], hold_tool[:3, :3])
    assert np.allclose(placed.hold_tool[:3, 3] - hold_tool[:3, 3], spot - cup_c)
    bottle_after = bottle_c + (placed.pour_tool[:3, 3] - pour_tool[:3, 3])
    assert np.allclose(bottle_after, placed.pivot + [0, 0, bottle.half_height_m])  # the pivot is its bottom
    # beside the cup, on the bottle's side, clear of it
    gap = np.linalg.norm(bottle_after[:2] - spot[:2])
    assert gap > bottle.radius_m + cup.radius_m
    # lifted and tilted about its bottom toward the cup: the top is over the cup's axis, above the rim
    toward = np.append((spot[:2] - bottle_after[:2]) / gap, 0.0)
    axis = math.sin(tilt) * toward + math.cos(tilt) * np.array([0, 0, 1.0])
    top = placed.pivot + [0, 0, 0.05] + axis * 2 * bottle.half_height_m
    assert np.allclose(top[:2], spot[:2], atol=1e-9)
    assert top[2] == pytest.approx(spot[2] + cup.half_height_m + clearance)


@given(moved=st.floats(0.0, 0.2), done=st.integers(0, 8))
def test_replan_only_when_the_object_moved_beyond_the_threshold_within_budget(moved: float, done: int) -> None:
    params = FeedbackParams(threshold_m=0.02, max_replans=5)
    planned = np.array([0.5, 0.2, 0.82])
    latest = planned + np.array([0.0, moved, 0.0])
    assert target_moved(planned, latest, params, done) == (moved > 0.02 and done < 5)


def test_feedback_params_are_checked() -> None:
    with pytest.raises(ExecutionError, match="threshold_m"):
        FeedbackParams(threshold_m=0.0)
    with pytest.raises(ExecutionError, match="max_replans"):
        FeedbackParams(max_replans=-1)


def test_pme_clock_accumulates_each_phase() -> None:
    now = [0.0]
    clock = PmeClock(clock=lambda: now[0])
    with clock.phase("perception"):
        now[0] += 0.5
    with clock.phase("planning"):
        now[0] += 0.25
    with clock.phase("execution"):
        now[0] += 2.0
    with clock.phase("planning"):
        now[0] += 0.25
    assert (clock.perception_s, clock.planning_s, clock.execution_s) == (0.5, 0.5, 2.0)
    with pytest.raises(ValueError, match="phase"), clock.phase("dreaming"):
        pass


@given(err=st.tuples(st.floats(-0.1, 0.1), st.floats(-0.1, 0.1), st.floats(-0.1, 0.1)))
def test_compensation_aims_off_by_the_opposite_of_the_error(err: tuple[float, float, float]) -> None:
    from domain.execution import compensated

    planned = side_grasp(np.array([0.5, 0.2, 0.8]), ITEMS["cup"], "left", np.zeros(2))
    reached = planned.copy()
    reached[:3, 3] += err
    target = lifted(planned, 0.05)
    out = compensated(target, planned, reached)
    assert np.allclose(out[:3, :3], target[:3, :3])
    # a hand that repeats the same error lands on the target
    assert np.allclose(out[:3, 3] + np.asarray(err), target[:3, 3])


@given(x=st.floats(0.3, 0.7), y=st.floats(-0.4, 0.4), z=st.floats(0.7, 1.1), side=st.sampled_from(["left", "right"]))
def test_a_grasp_seen_from_the_hand_puts_the_item_back_where_it_was(x: float, y: float, z: float, side: str) -> None:
    from domain.execution import hold_in_tool, nominal_hold

    centre = np.array([x, y, z])
    tool = side_grasp(centre, ITEMS["cup"], side, np.zeros(2))
    offset, rotation = hold_in_tool(tool, centre)
    assert np.allclose(tool[:3, 3] + tool[:3, :3] @ offset, centre)
    assert np.allclose(rotation @ tool[:3, :3], np.eye(3))
    # the nominal side grasp holds the item the same way wherever it stood
    nominal_offset, _ = nominal_hold(ITEMS["cup"], side)
    assert np.allclose(nominal_offset, offset, atol=1e-9)
