"""The executor's pure decisions: parsing symbolic actions, grasp and pour poses from tracked
poses, the local-feedback re-plan rule, and the P/M/E clock."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from domain.errors import InvalidValue
from domain.execution import (
    ITEMS,
    FeedbackParams,
    PmeClock,
    Pour,
    ReachGrasp,
    UnknownAction,
    bottle_placement,
    cup_spot,
    hold_in_tool,
    lifted,
    parse_action,
    retarget,
    side_grasp,
    standing_on,
    target_moved,
    tilted_top,
    upright_hold_tool,
)
from domain.execution.errors import ExecutionError
from domain.execution.heading import heading_axes, in_heading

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


UP = np.array([0.0, 0.0, 1.0])


def _grasp(name: str, side: str, centre: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """A side grasp's measured hold (centre and upright axes in the tool frame)."""
    return hold_in_tool(side_grasp(centre, ITEMS[name], side, np.zeros(2)), centre)


@given(x=st.floats(0.25, 0.6), y=st.floats(-0.4, 0.4), z=st.floats(0.7, 1.2), viewer_y=st.floats(-0.3, 0.3))
def test_a_held_item_turned_about_its_axis_stays_upright_at_the_centre_with_the_hand_away_from_the_viewer(
        x: float, y: float, z: float, viewer_y: float) -> None:
    offset, rotation = _grasp("cup", "right", np.array([0.5, -0.22, 0.8]))
    centre, viewer = np.array([x, y, z]), np.array([0.0, viewer_y])
    tool = upright_hold_tool(centre, viewer, offset, rotation)
    assert np.allclose(tool[:3, 3] + tool[:3, :3] @ offset, centre)
    assert np.allclose((tool[:3, :3] @ rotation)[:, 2], UP)  # the item's axis stays vertical
    approach = -tool[:2, 2] / np.linalg.norm(tool[:2, 2])
    away = (centre[:2] - viewer) / np.linalg.norm(centre[:2] - viewer)
    assert approach @ away == pytest.approx(1.0)


@given(tilt=st.floats(1.05, 1.4), clearance=st.floats(0.05, 0.2), pivot_up=st.floats(0.0, 0.1),
       dx=st.floats(0.35, 0.5), dy=st.floats(-0.15, 0.05), side=st.sampled_from(["left", "right"]))
@settings(max_examples=60)
def test_the_tilted_bottle_top_ends_clear_above_the_cup_placed_by_the_pour_geometry(
        tilt: float, clearance: float, pivot_up: float, dx: float, dy: float, side: str) -> None:
    bottle, cup = ITEMS["plastic_bottle"], ITEMS["cup"]
    mirror = 1.0 if side == "left" else -1.0
    offset, rotation = _grasp("plastic_bottle", side, np.array([0.5, 0.22 * mirror, 0.9]))
    spot = np.array([dx, dy * mirror, 0.85])
    shoulder = np.array([0.0, 0.2 * mirror])
    tool = bottle_placement(spot, shoulder, offset, rotation, bottle, cup, np.array([0.0, mirror]), tilt, clearance,
                            pivot_up)
    centre = tool[:3, 3] + tool[:3, :3] @ offset
    assert np.allclose((tool[:3, :3] @ rotation)[:, 2], UP)  # upright before the tilt
    assert (centre[1] - spot[1]) * mirror > 0  # on its hand's side of the cup
    assert np.linalg.norm(centre[:2] - spot[:2]) > bottle.radius_m + cup.radius_m  # beside it, clear
    top, pivot, axis = tilted_top(tool, centre, bottle, spot - centre, tilt, pivot_up)
    assert np.allclose(pivot, centre - UP * (bottle.half_height_m - pivot_up))
    assert np.allclose(axis, -tool[:3, 2]) or np.allclose(axis, tool[:3, 2])  # about the approach axis
    assert np.linalg.norm(top[:2] - spot[:2]) < 1e-3  # over the cup's axis
    assert np.allclose(cup_spot(top, cup, clearance), spot, atol=1e-3)  # the rim `clearance` below it
    assert (top[:2] - (centre[:2])) @ (spot[:2] - centre[:2]) > 0  # the top leans toward the cup


def test_pour_geometry_refuses_bad_numbers() -> None:
    bottle, cup = ITEMS["plastic_bottle"], ITEMS["cup"]
    offset, rotation = _grasp("plastic_bottle", "left", np.array([0.5, 0.22, 0.9]))
    tool = upright_hold_tool(np.array([0.45, 0.1, 0.95]), np.zeros(2), offset, rotation)
    with pytest.raises(ExecutionError, match="tilt_rad"):
        tilted_top(tool, np.array([0.45, 0.1, 0.95]), bottle, np.array([0, -1.0, 0]), 2.0, 0.1)
    with pytest.raises(ExecutionError, match="pivot_up_m"):
        tilted_top(tool, np.array([0.45, 0.1, 0.95]), bottle, np.array([0, -1.0, 0]), 1.2, 0.5)
    with pytest.raises(ExecutionError, match="clearance_m"):
        cup_spot(np.zeros(3), cup, -0.1)
    with pytest.raises(ExecutionError, match="side"):
        bottle_placement(np.array([0.45, 0.0, 0.85]), np.zeros(2), offset, rotation, bottle, cup, np.zeros(2), 1.2,
                         0.1, 0.1)
    with pytest.raises(ExecutionError, match="viewer"):
        upright_hold_tool(np.array([0.0, 0.0, 0.9]), np.zeros(2), offset, rotation)


@given(moved=st.floats(0.0, 0.2), done=st.integers(0, 8))
def test_replan_only_when_the_object_moved_beyond_the_threshold_within_budget(moved: float, done: int) -> None:
    params = FeedbackParams(threshold_m=0.02, max_replans=5)
    planned = np.array([0.5, 0.2, 0.82])
    latest = planned + np.array([0.0, moved, 0.0])
    assert target_moved(planned, latest, params, done) == (moved > 0.02 and done < 5)


@given(moved=st.floats(0.0, 0.2), heading=st.floats(-math.pi, math.pi))
def test_a_small_move_is_taken_up_at_the_pregrasp_and_a_jump_is_not(moved: float, heading: float) -> None:
    planned = np.array([0.5, 0.2, 0.82])
    latest = planned + moved * np.array([math.cos(heading), math.sin(heading), 0.0])
    assert retarget(planned, latest, 0.008, 0.06) == (0.008 < float(np.linalg.norm(latest - planned)) < 0.06)
    assert not retarget(planned, planned, 0.008, 0.06)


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


@given(yaw=st.floats(-3.1, 3.1), forward=st.floats(-1.0, 1.0), left=st.floats(-1.0, 1.0))
def test_points_in_the_robots_heading_turn_with_its_yaw(yaw: float, forward: float, left: float) -> None:
    quat = Rotation.from_euler("z", yaw).as_quat()
    ahead, to_left = heading_axes(quat)
    assert np.allclose(ahead, [math.cos(yaw), math.sin(yaw)]) and np.allclose(to_left, [-math.sin(yaw), math.cos(yaw)])
    point = in_heading(np.array([0.3, -0.2, 1.0]), quat, forward, left)
    assert np.allclose(point, np.array([0.3, -0.2]) + forward * ahead + left * to_left)


def test_a_heading_needs_a_real_orientation() -> None:
    with pytest.raises(ExecutionError, match="quaternion"):
        heading_axes(np.array([0.0, 0.0, 0.0, 0.0]))
    with pytest.raises(ExecutionError, match="no heading"):
        heading_axes(np.array([0.0, np.sin(np.pi / 4), 0.0, np.cos(np.pi / 4)]))  # pitched 90 deg


@given(dz=st.floats(-0.1, 0.1))
def test_an_item_standing_on_a_support_has_its_height_from_the_support_else_it_is_not_standing(dz: float) -> None:
    bottle = ITEMS["plastic_bottle"]
    tracked = np.array([0.5, 0.22, 0.72 + bottle.half_height_m + dz])
    with pytest.raises(ExecutionError, match="tolerance_m"):
        standing_on(tracked, bottle, 0.72, -1.0)
    out = standing_on(tracked, bottle, 0.72, 0.04)
    standing = 0.72 + bottle.half_height_m
    if abs(tracked[2] - standing) > 0.04:  # lifted, fallen, or a track slipped off it: not standing there
        assert out is None
        return
    assert out is not None and np.allclose(out[:2], tracked[:2])
    assert math.isclose(out[2], standing, abs_tol=1e-12)


def test_a_plans_speed_counts_the_first_segment_from_where_the_joints_are() -> None:
    from domain.execution.plan_speed import plan_speed
    times, q = np.array([0.5, 1.0]), np.array([[0.1, 0.0], [0.2, 0.0]])
    assert plan_speed(times, q) == {"duration_s": 1.0, "peak_rad_s": 0.2}
    assert plan_speed(times, q, np.array([-0.4, 0.0])) == {"duration_s": 1.0, "peak_rad_s": 1.0}
    assert plan_speed(np.zeros(0), np.zeros((0, 2))) == {}
