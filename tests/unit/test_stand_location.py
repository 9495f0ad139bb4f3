"""Where the robot stands to work at a support (domain.execution.stand), the outline distance of a
support, the soles as a footstep plan's start, and the walk's successor limits."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from actors.stand_walk import StandWalkParams
from domain.execution.errors import ExecutionError
from domain.execution.stand import (
    arrived,
    feet_pose,
    levelled,
    squared_up,
    stance_soles,
    stance_steps,
    stand_pose,
)
from domain.footstep.successors import SuccessorSet
from domain.grounding.world import SupportSurface, tea_world
from domain.robot import talos
from domain.robot.kinematics import configuration, planar_soles
from domain.robot.model import load_talos

TABLE = tea_world().supports["table"]
coords = st.floats(-5.0, 5.0, allow_nan=False)


def test_the_tea_stand_is_in_front_of_the_table_facing_it() -> None:
    pose = stand_pose(TABLE, np.array([-1.0, 0.1]), 0.47)
    assert np.allclose(pose, [0.72 - 0.30 - 0.47, 0.0, 0.0])  # where deploy/systems/tea.toml used to put it


@settings(max_examples=200, deadline=None)
@given(x=coords, y=coords, standoff=st.floats(0.1, 1.0))
def test_a_stand_pose_is_standoff_from_the_outline_and_faces_the_support(x: float, y: float, standoff: float) -> None:
    pose = stand_pose(TABLE, np.array([x, y]), standoff)
    assert math.isclose(TABLE.distance_m(pose[:2]), standoff, abs_tol=1e-9)
    facing = np.array([math.cos(pose[2]), math.sin(pose[2])])
    towards_centre = np.array(TABLE.center) - pose[:2]
    assert facing @ towards_centre > 0.99 * np.linalg.norm(towards_centre)  # straight at the middle of the side
    # the side chosen is one the robot is outside of (or the nearest, from over the top)
    if TABLE.distance_m((x, y)) > 0:
        assert facing @ (np.array(TABLE.center) - np.array([x, y])) > 0


@given(x=coords, y=coords)
def test_the_outline_distance_is_zero_over_the_top_and_grows_outside(x: float, y: float) -> None:
    d = TABLE.distance_m((x, y))
    inside = abs(x - 0.72) <= 0.30 and abs(y) <= 0.55
    assert (d == 0.0) == inside
    assert d <= math.hypot(x - 0.72, y) + 1e-12


def test_arrival_wraps_the_heading() -> None:
    goal = np.array([0.0, 0.0, math.pi - 0.02])
    assert arrived(np.array([0.03, 0.0, -math.pi + 0.02]), goal, 0.05, 0.1)
    assert not arrived(np.array([0.07, 0.0, goal[2]]), goal, 0.05, 0.1)
    assert not arrived(np.array([0.0, 0.0, 0.0]), goal, 0.05, 0.1)


def test_bad_stand_requests_are_named() -> None:
    with pytest.raises(ExecutionError, match="standoff_m"):
        stand_pose(TABLE, np.zeros(2), 0.0)
    with pytest.raises(ExecutionError, match="robot_xy"):
        stand_pose(TABLE, np.array([math.nan, 0.0]), 0.4)
    with pytest.raises(Exception, match="half extents"):
        SupportSurface("bad", (0.0, 0.0), (0.0, 1.0), 0.7)


def test_soles_of_the_standing_robot_are_its_footstep_start() -> None:
    robot = load_talos()
    q = configuration(robot, (), np.zeros(0), np.array([1.0, -2.0, 1.02]), np.array([0.0, 0.0, math.sin(0.3), math.cos(0.3)]))
    soles, z = planar_soles(robot, q)
    assert set(soles) == {"left", "right"}
    for side in ("left", "right"):
        assert math.isclose(soles[side][2], 0.6, abs_tol=1e-6)  # the base's yaw (half angle 0.3)
    across = soles["left"][:2] - soles["right"][:2]
    assert np.allclose(across / np.linalg.norm(across), [-math.sin(0.6), math.cos(0.6)], atol=1e-6)  # left is left
    assert z < 0.2 and talos.SOLE_FRAMES["left"] == "left_sole_link"


def test_the_walks_successors_keep_to_the_walkers_stride() -> None:
    p = StandWalkParams(max_stride_m=0.2, max_turn_rad=0.15)
    kept = np.array(p.successors())
    assert len(kept) > 0 and np.all(np.abs(kept[:, 0]) <= 0.2 + 1e-9) and np.all(np.abs(kept[:, 2]) <= 0.15 + 1e-9)
    assert len(kept) < len(SuccessorSet.talos_default().offsets)
    SuccessorSet(kept)  # a valid set for the planner


@given(x=coords, y=coords, yaw=st.floats(-math.pi, math.pi), width=st.floats(0.1, 0.4))
def test_the_stand_stance_puts_the_soles_side_by_side_about_the_stand_pose(x: float, y: float, yaw: float,
                                                                           width: float) -> None:
    soles = stance_soles(np.array([x, y, yaw]), width, 0.01)
    left, right = soles["left"], soles["right"]
    assert np.allclose((left[:2, 3] + right[:2, 3]) / 2, [x, y])
    assert math.isclose(float(np.linalg.norm(left[:2, 3] - right[:2, 3])), width, rel_tol=1e-9)
    to_left = np.array([-math.sin(yaw), math.cos(yaw)])
    assert (left[:2, 3] - right[:2, 3]) @ to_left > 0  # the left sole on the left
    for pose in (left, right):
        assert np.allclose(pose[:3, :3] @ pose[:3, :3].T, np.eye(3)) and math.isclose(pose[2, 3], 0.01)
        assert abs(math.remainder(math.atan2(pose[1, 0], pose[0, 0]) - yaw, 2 * math.pi)) < 1e-9
    with pytest.raises(ExecutionError, match="width_m"):
        stance_soles(np.array([x, y, yaw]), 0.0)


@given(tilt=st.floats(0.0, 0.2), dz=st.floats(-0.05, 0.05), yaw=st.floats(-3.0, 3.0))
def test_near_level_soles_are_put_level_and_others_are_left_alone(tilt: float, dz: float, yaw: float) -> None:
    sole = np.eye(4)
    sole[:3, :3] = (Rotation.from_euler("z", yaw) * Rotation.from_euler("x", tilt)).as_matrix()
    sole[:3, 3] = [0.3, -0.1, 0.002 + dz]
    out = levelled(sole, 0.002, 0.05, 0.02)
    if tilt <= 0.05 and abs(dz) <= 0.02:
        assert np.allclose(out[:3, 2], [0.0, 0.0, 1.0]) and math.isclose(out[2, 3], 0.002)
        assert np.allclose(out[:2, 3], [0.3, -0.1])
        assert abs(math.remainder(math.atan2(out[1, 0], out[0, 0]) - math.atan2(sole[1, 0], sole[0, 0]), 2 * math.pi)) < 1e-9
    else:
        assert np.allclose(out, sole)


@given(x=coords, y=coords, yaw=st.floats(-3.0, 3.0), stagger=st.floats(-0.4, 0.4), width=st.floats(0.15, 0.3))
def test_a_staggered_stance_is_squared_up_by_the_rear_foot(x: float, y: float, yaw: float, stagger: float,
                                                           width: float) -> None:
    forward, to_left = np.array([math.cos(yaw), math.sin(yaw)]), np.array([-math.sin(yaw), math.cos(yaw)])
    left_xy = np.array([x, y]) + to_left * width / 2 + forward * stagger  # the left foot `stagger` ahead
    right_xy = np.array([x, y]) - to_left * width / 2
    soles = {"left": np.array([*left_xy, yaw]), "right": np.array([*right_xy, yaw])}
    assert np.allclose(feet_pose(soles), [*(left_xy + right_xy) / 2, yaw])
    step = squared_up(soles, width, 0.0, 0.05)
    if abs(stagger) <= 0.05:
        assert step is None
        return
    assert step is not None
    rear, target, ahead = step
    assert rear == ("right" if stagger > 0 else "left") and math.isclose(abs(ahead), abs(stagger), rel_tol=1e-6)
    front_xy = left_xy if rear == "right" else right_xy
    assert np.allclose((target[:2, 3] - front_xy) @ forward, 0.0, atol=1e-9)  # beside the front foot
    assert math.isclose(float(np.linalg.norm(target[:2, 3] - front_xy)), width, rel_tol=1e-9)
    side = 1.0 if rear == "left" else -1.0
    assert (target[:2, 3] - front_xy) @ to_left * side > 0  # on its own side


@given(dx=st.floats(-0.1, 0.1), dy=st.floats(-0.1, 0.1))
def test_stance_steps_move_the_foot_further_off_first_and_none_at_the_goal(dx: float, dy: float) -> None:
    goal = np.array([-0.05, 0.0, 0.0])
    soles = {"left": np.array([-0.05 + dx, 0.085 + dy, 0.0]), "right": np.array([-0.05, -0.085, 0.0])}
    steps = stance_steps(soles, goal, 0.17, 0.0, 0.012, 0.03)
    if math.hypot(dx, dy) / 2 <= 0.012:
        assert steps == []
        return
    assert [side for side, _ in steps] == ["left", "right"]  # the left foot is the one off
    assert np.allclose(steps[0][1][:2, 3], [-0.05, 0.085]) and np.allclose(steps[1][1][:2, 3], [-0.05, -0.085])
