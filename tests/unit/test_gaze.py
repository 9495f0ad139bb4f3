"""The head's gaze (domain.execution.gaze): the camera's optical axis on a point, within limits."""

from __future__ import annotations

import functools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from domain.execution.errors import ExecutionError
from domain.execution.gaze import gaze_at, gazes_along, off_centre_rad
from domain.robot import talos
from domain.robot.model import RobotModel, load_talos


@functools.cache
def robot() -> RobotModel:
    return load_talos()


def standing(torso_yaw: float = 0.0, torso_pitch: float = 0.0, head: tuple[float, float] = (0.78, 0.0)) -> np.ndarray:
    r = robot()
    q = r.neutral()
    q[2] = 1.0
    for name, value in zip((*talos.TORSO_JOINTS, *talos.HEAD_JOINTS), (torso_yaw, torso_pitch, *head), strict=True):
        q[r.q_index(name)] = value
    return q


@settings(max_examples=30, deadline=None)
@given(yaw=st.floats(-0.9, 0.9), pitch=st.floats(0.0, 0.73), x=st.floats(0.45, 0.7), y=st.floats(-0.3, 0.3),
       z=st.floats(0.72, 0.9))
def test_the_head_centres_a_table_point_whatever_the_torso_does(yaw: float, pitch: float, x: float, y: float,
                                                                z: float) -> None:
    r, target = robot(), np.array([x, y, z])
    q = standing(yaw, pitch)
    head = gaze_at(r, q, target)
    low = [r.model.lowerPositionLimit[r.q_index(j)] for j in talos.HEAD_JOINTS]
    high = [r.model.upperPositionLimit[r.q_index(j)] for j in talos.HEAD_JOINTS]
    assert np.all(head >= np.array(low) - 1e-9) and np.all(head <= np.array(high) + 1e-9)
    looked = q.copy()
    for name, value in zip(talos.HEAD_JOINTS, head, strict=True):
        looked[r.q_index(name)] = value
    # never worse than the fixed look; centred (to 0.01 rad) unless a head joint is at its limit
    assert off_centre_rad(r, looked, target) <= off_centre_rad(r, q, target) + 1e-6
    at_limit = np.isclose(head, low, atol=1e-6) | np.isclose(head, high, atol=1e-6)
    if not at_limit.any():
        assert off_centre_rad(r, looked, target) < 0.01


def test_a_bent_torso_looking_ahead_loses_the_cup_and_the_gaze_finds_it() -> None:
    """The cup's reach: the torso bent 0.73 rad and turned; the walk's fixed look (0.78 rad down)
    has the cup outside the 45 deg-high image, the gaze centres it."""
    r, cup = robot(), np.array([0.5, -0.22, 0.765])
    q = standing(-0.8, 0.733)
    assert off_centre_rad(r, q, cup) > np.radians(45.0) / 2
    head = gaze_at(r, q, cup)
    for name, value in zip(talos.HEAD_JOINTS, head, strict=True):
        q[r.q_index(name)] = value
    assert off_centre_rad(r, q, cup) < 0.01


def test_a_gaze_target_must_be_a_point() -> None:
    with pytest.raises(ExecutionError, match="gaze target"):
        gaze_at(robot(), standing(), np.array([np.nan, 0.0, 1.0]))


def test_a_motion_gets_the_gaze_of_each_of_its_waypoints() -> None:
    r, cup = robot(), np.array([0.5, -0.22, 0.765])
    names = talos.TORSO_JOINTS
    rows = np.array([[0.0, 0.0], [-0.8, 0.733]])
    heads = gazes_along(r, standing(), names, rows, cup)
    for row, head in zip(rows, heads, strict=True):
        assert np.allclose(head, gaze_at(r, standing(*row), cup), atol=1e-9)
