"""Stand-location planning and grasp generation for bottle, cup, door handle and valve."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from ik_support import POS_TOL_M, ROT_TOL_RAD, check_solution, pose_error, tool_pose_full

from domain.ik import IkParams, ReachProblem, door_opening_path, solve_reach
from domain.robot import talos
from domain.robot.model import load_talos
from domain.stance import (
    Bottle,
    Cup,
    DoorHandle,
    Footprint,
    StanceInputError,
    StanceSearch,
    StandPose,
    Valve,
    candidate_stands,
    grasp_candidates,
    plan_stand_location,
    standing_configuration,
)

DOOR_AXES = np.column_stack([[0, 1, 0], [0, 0, -1], [-1, 0, 0]]).astype(float)
"""Lever along +y, door normal (pull side) -x: a door at x = 2 facing a robot at the origin."""


def is_rotation(r: np.ndarray) -> bool:
    return np.allclose(r.T @ r, np.eye(3), atol=1e-9) and np.linalg.det(r) > 0


@settings(max_examples=40, deadline=None)
@given(x=st.floats(0.5, 3), y=st.floats(-2, 2), yaw=st.floats(-math.pi, math.pi))
def test_standing_configuration_puts_soles_on_the_ground(x: float, y: float, yaw: float) -> None:
    robot = load_talos()
    q = standing_configuration(StandPose(x, y, yaw), ground_z=0.1)
    data = robot.model.createData()
    pin.framesForwardKinematics(robot.model, data, q)
    soles = [data.oMf[robot.frame_id(talos.SOLE_FRAMES[s])] for s in ("left", "right")]
    for s in soles:
        assert abs(s.translation[2] - 0.1) < 1e-9 and abs(s.rotation[2, 2] - 1) < 1e-9
    mid = 0.5 * (soles[0].translation + soles[1].translation)
    assert np.allclose(mid[:2], [x, y], atol=1e-9)
    heading = soles[0].rotation[:, 0]
    assert abs(math.atan2(heading[1], heading[0]) - yaw) % (2 * math.pi) < 1e-9 or abs(abs(math.atan2(heading[1], heading[0]) - yaw) - 2 * math.pi) < 1e-9


@settings(max_examples=30, deadline=None)
@given(bx=st.floats(0.5, 2), by=st.floats(-1, 1), kind=st.sampled_from(["bottle", "cup"]))
def test_side_grasps_approach_the_axis_horizontally(bx: float, by: float, kind: str) -> None:
    pose = pin.SE3(np.eye(3), np.array([bx, by, 0.8]))
    obj = Bottle(pose) if kind == "bottle" else Cup(pose)
    grasps = grasp_candidates(obj, np.zeros(2), count=5)
    assert len(grasps) == 5
    direct = np.array([bx, by]) / np.hypot(bx, by)
    for k, g in enumerate(grasps):
        r = g.tool.rotation
        assert is_rotation(r)
        approach = -r[:, 2]
        assert abs(approach[2]) < 1e-9 and abs(r[2, 1]) < 1e-9  # horizontal approach and closing
        assert np.allclose(g.tool.translation[:2], [bx, by])  # centred on the axis
        assert 0.8 < g.tool.translation[2] < 0.8 + obj.height_m
        assert np.allclose(g.pregrasp.translation - g.tool.translation, -approach * 0.10)
        if k == 0:
            assert approach[:2] @ direct > 0.999  # first candidate faces the robot
    alignment = [(-g.tool.rotation[:2, 2]) @ direct for g in grasps]
    assert all(b <= a + 1e-9 for a, b in zip(alignment, alignment[1:], strict=False))


def test_door_handle_and_valve_grasps() -> None:
    handle = DoorHandle(pin.SE3(DOOR_AXES, np.array([2.0, 0.3, 1.0])))
    for g in grasp_candidates(handle, np.zeros(2)):
        assert is_rotation(g.tool.rotation)
        assert np.allclose(-g.tool.rotation[:, 2], [1, 0, 0])  # approach into the door
        assert np.allclose(g.tool.rotation[:, 1], [0, 0, 1])  # fingers close vertically
        along = g.tool.translation - handle.pose.translation
        assert 0.0 < along[1] <= handle.length_m and abs(along[0]) < 1e-12 and abs(along[2]) < 1e-12
    assert np.allclose(handle.hinge_point, [2.0, -0.45, 1.0])
    valve = Valve(pin.SE3(DOOR_AXES, np.array([2.0, 0.0, 1.1])), radius_m=0.15)
    grasps = grasp_candidates(valve, np.zeros(2), count=8)
    heights = [g.tool.translation[2] for g in grasps]
    assert heights == sorted(heights, reverse=True)
    for g in grasps:
        assert abs(np.linalg.norm(g.tool.translation - valve.pose.translation) - 0.15) < 1e-9
        assert is_rotation(g.tool.rotation)


def test_bad_objects_raise() -> None:
    with pytest.raises(StanceInputError, match="radius_m"):
        Bottle(pin.SE3.Identity(), radius_m=0.0)
    with pytest.raises(StanceInputError, match="pose"):
        Cup(pin.SE3(np.eye(3), np.array([np.nan, 0, 0])))
    with pytest.raises(StanceInputError):
        grasp_candidates(Bottle(pin.SE3.Identity()), np.array([np.nan, 0.0]))
    with pytest.raises(StanceInputError):
        StanceSearch(distances_m=())


def test_candidate_stands_ring_the_target_and_face_it() -> None:
    search = StanceSearch(yaw_offsets_rad=(0.0,))
    target = np.array([2.0, 1.0])
    stands = candidate_stands(target, np.zeros(2), search)
    assert len(stands) == len(search.distances_m) * search.bearings
    for s in stands:
        d = math.hypot(s.x - target[0], s.y - target[1])
        assert min(abs(d - r) for r in search.distances_m) < 1e-9
        facing = np.array([math.cos(s.yaw), math.sin(s.yaw)])
        assert facing @ ((target - [s.x, s.y]) / d) > 0.999
        assert (np.array([s.x, s.y]) - target) @ (-target / np.linalg.norm(target)) > 0  # robot's side


@pytest.fixture(scope="module")
def bottle_plan():
    bottle = Bottle(pin.SE3(np.eye(3), np.array([1.5, 0.4, 0.75])))
    grasps = grasp_candidates(bottle, np.zeros(2))
    return grasps, plan_stand_location("left", [g.tool for g in grasps], np.zeros(2), current=StandPose(0, 0, 0))


def test_stand_location_for_a_bottle_makes_the_reach_feasible(bottle_plan) -> None:
    grasps, plan = bottle_plan
    assert plan.feasible and plan.stand is not None and plan.best is not None
    assert all(plan.best.score >= c.score for c in plan.candidates)
    q0 = standing_configuration(plan.stand)
    target = grasps[plan.best.grasp_index].tool
    params = IkParams(n_collision=30)
    r = solve_reach(ReachProblem("left", target, q0), params)
    assert r.feasible, r.message
    pe, re = pose_error(tool_pose_full(r.q, "left"), target)
    assert pe <= POS_TOL_M and re <= ROT_TOL_RAD
    check_solution(r.q, q0, params)
    assert math.hypot(plan.stand.x - 1.5, plan.stand.y - 0.4) <= 0.6 + 1e-9


def test_walking_cost_prefers_the_nearest_feasible_stand() -> None:
    bottle = Bottle(pin.SE3(np.eye(3), np.array([1.5, 0.4, 0.75])))
    grasps = [g.tool for g in grasp_candidates(bottle, np.zeros(2))]
    search = StanceSearch(distances_m=(0.45, 0.55), bearings=3, yaw_offsets_rad=(0.0,), w_walk=10.0)
    current = StandPose(1.0, 0.6, 0.0)
    plan = plan_stand_location("left", grasps, np.zeros(2), current=current, search=search)
    feasible = [c for c in plan.candidates if c.feasible]
    assert plan.feasible and len(feasible) >= 2
    nearest = min(feasible, key=lambda c: math.hypot(c.stand.x - current.x, c.stand.y - current.y))
    assert plan.best == nearest


def test_stand_location_for_the_door_path() -> None:
    handle = DoorHandle(pin.SE3(DOOR_AXES, np.array([2.0, 0.3, 1.0])))
    grasp = grasp_candidates(handle, np.zeros(2))[0]
    path = door_opening_path(grasp.tool, handle.pose.translation, handle.door_normal, handle.hinge_point)
    plan = plan_stand_location("left", [grasp.tool], np.zeros(2), path=path, search=StanceSearch(bearings=3))
    assert plan.feasible and plan.stand.x < 2.0  # in front of the door


def test_unreachable_target_gives_no_stand() -> None:
    high = pin.SE3(np.eye(3), np.array([1.5, 0.0, 2.6]))
    plan = plan_stand_location("left", [high], np.zeros(2), search=StanceSearch(bearings=3, yaw_offsets_rad=(0.0,)))
    assert not plan.feasible and plan.stand is None and "none of" in plan.message
    assert all(c.reason for c in plan.candidates)


def test_stand_location_for_a_push_door_like_the_sim_scene() -> None:
    """The sim's door: wall 1.5 m ahead, hinge on the left edge, lever at y = -0.35, opening away."""
    handle = DoorHandle(pin.SE3(DOOR_AXES, np.array([1.45, -0.35, 1.0])), length_m=0.13, hinge_offset_m=0.8)
    grasp = grasp_candidates(handle, np.zeros(2))[0]
    path = door_opening_path(grasp.tool, handle.pose.translation, handle.door_normal, handle.hinge_point, push=True)
    plan = plan_stand_location("right", [grasp.tool], np.zeros(2), path=path, search=StanceSearch(bearings=3))
    assert plan.feasible and plan.stand.x < 1.45  # in front of the door (the wall itself is not modelled)


@settings(max_examples=100, deadline=None)
@given(x=st.floats(-2, 2), y=st.floats(-2, 2), yaw=st.floats(-3, 3))
def test_footprint_distance(x: float, y: float, yaw: float) -> None:
    box = Footprint(0.5, -0.2, 0.3, 0.1, yaw)
    d = box.distance(x, y)
    c, s = math.cos(yaw), math.sin(yaw)
    lx, ly = c * (x - 0.5) + s * (y + 0.2), -s * (x - 0.5) + c * (y + 0.2)
    inside = abs(lx) <= 0.3 and abs(ly) <= 0.1
    assert (d <= 0) == inside or abs(d) < 1e-12
    assert d >= -0.1 - 1e-12  # never deeper than the half width
    assert abs(d - box.distance(2 * 0.5 - x + 0.0, -0.4 - y)) < 1e-9  # symmetric about the centre


def test_stand_location_keeps_off_the_table() -> None:
    """The sim's tea table: top centred at (0.72, 0), half sizes 0.30 x 0.55; bottle at (0.5, 0.22)."""
    table = Footprint(0.72, 0.0, 0.30, 0.55)
    bottle = Bottle(pin.SE3(np.eye(3), np.array([0.5, 0.22, 0.72])), radius_m=0.03, height_m=0.2)
    grasps = [g.tool for g in grasp_candidates(bottle, np.array([-0.5, 0.0]))]
    search = StanceSearch(obstacles=(table,), bearings=3)
    plan = plan_stand_location("left", grasps, np.array([-0.5, 0.0]), search=search)
    assert plan.feasible
    assert table.distance(plan.stand.x, plan.stand.y) >= search.robot_radius_m
    assert any(c.reason == "stand pose overlaps an obstacle" for c in plan.candidates)


def test_stand_location_with_the_table_as_a_box_keeps_the_approach_off_it() -> None:
    from domain.ik import BoxObstacle, TrajectoryProblem, frame_pose, reach_path, solve_trajectory

    table = Footprint(0.72, 0.0, 0.30, 0.55)
    top = BoxObstacle(pin.SE3(np.eye(3), np.array([0.72, 0.0, 0.70])), (0.30, 0.55, 0.02), "table")
    bottle = Bottle(pin.SE3(np.eye(3), np.array([0.5, 0.22, 0.72])), radius_m=0.03, height_m=0.2)
    grasps = grasp_candidates(bottle, np.zeros(2), arm="left")
    search = StanceSearch(obstacles=(table,), boxes=(top,), bearings=3)
    plan = plan_stand_location("left", [g.tool for g in grasps], np.zeros(2), search=search)
    assert plan.feasible
    q0 = standing_configuration(plan.stand)
    approach = reach_path(frame_pose(q0, "left"), grasps[plan.best.grasp_index].tool, search.approach_m)
    params = IkParams(n_traj=search.path_waypoints)
    r = solve_trajectory(TrajectoryProblem("left", approach, q0, obstacles=(top,)), params)
    assert r.feasible
    assert min(w.min_obstacle_distance_m for w in r.waypoints) >= params.margin_m
