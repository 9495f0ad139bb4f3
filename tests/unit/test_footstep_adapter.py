"""Tests of the conversion between bus messages and the planner's request and result."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from domain.footstep import terrain
from domain.footstep.adapter import plan_to_message, request_from_message
from domain.footstep.errors import InvalidParameter, InvalidRequest
from domain.footstep.geometry import Side
from domain.footstep.perceiver import LocalPerceiver
from domain.footstep.planner import plan
from domain.heightmap import planar_transform
from domain.messages import FootstepPlanRequest
from domain.messages.stamp import Stamp

STAMP = Stamp(1.0, 2.0)


def message(x: float, y: float, yaw: float, **params: object) -> FootstepPlanRequest:
    """A request in a world frame where the robot stands at (x, y, yaw), goal 1.5 m ahead of it."""
    c, s = math.cos(yaw), math.sin(yaw)

    def at(fx: float, fy: float) -> np.ndarray:
        return np.array([x + c * fx - s * fy, y + s * fx + c * fy, yaw])

    return FootstepPlanRequest(STAMP, at(0, 0.1), at(0, -0.1), at(1.5, 0.0), time_budget_s=20.0, params=params)


@given(x=st.floats(-5, 5), y=st.floats(-5, 5), yaw=st.floats(-math.pi, math.pi))
@settings(max_examples=10, deadline=None)
def test_a_plan_made_in_the_cloud_frame_comes_back_in_the_world_frame(x, y, yaw) -> None:
    t = terrain.flat(seed=0)  # the cloud frame: robot at the origin facing +x
    robot_in_world = planar_transform(x, y, yaw)
    world_to_cloud = np.linalg.inv(robot_in_world)
    req = request_from_message(message(x, y, yaw, dx=0.06), world_to_cloud=world_to_cloud)
    assert req.goal.x == pytest.approx(1.5, abs=1e-9) and req.goal.y == pytest.approx(0.0, abs=1e-9)
    assert req.params.dx == 0.06 and req.params.time_budget == 20.0
    result = plan(req, LocalPerceiver(t.points))
    out = plan_to_message(result, STAMP, world_to_cloud)
    assert out.status == "reached" and out.reason == ""
    assert len(out.steps) == len(result.steps) and out.steps[0].side == result.steps[0].side.name.lower()
    for st_msg, st_plan in zip(out.steps, result.steps, strict=True):
        assert np.allclose(st_msg.pose, robot_in_world @ st_plan.pose)
    last = out.steps[-1].pose[:3, 3]
    goal_world = robot_in_world @ np.array([1.5, 0, 0, 1])
    assert np.hypot(*(out.steps[-1].pose[:2, 3] + out.steps[-2].pose[:2, 3] - 2 * goal_world[:2])) / 2 <= 0.1
    assert last[2] == pytest.approx(0.0, abs=0.03)
    assert out.stats["expanded"] == result.stats.expanded


def test_message_extras_and_bad_values() -> None:
    req = request_from_message(message(0, 0, 0, first_swing="left", start_z=0.0))
    assert req.first_swing == Side.LEFT and req.start_z == 0.0
    with pytest.raises(InvalidParameter, match="dtheta"):
        request_from_message(message(0, 0, 0, dtheta=0.0))
    with pytest.raises(InvalidParameter, match="no field"):
        request_from_message(message(0, 0, 0, quantum=0.1))
    with pytest.raises(InvalidRequest, match="rigid"):
        request_from_message(message(0, 0, 0), world_to_cloud=np.diag([2.0, 1, 1, 1]))
    with pytest.raises(InvalidRequest, match="first_swing"):
        request_from_message(message(0, 0, 0, first_swing="both"))
