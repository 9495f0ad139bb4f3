"""Whether a point is in the head camera's image (domain.perception.view.in_view)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from domain.errors import InvalidValue
from domain.perception.view import in_view

HFOV, VFOV = math.radians(58.0), math.radians(45.0)


def camera(rotvec: np.ndarray, position: np.ndarray) -> np.ndarray:
    pose = np.eye(4)
    pose[:3, :3] = Rotation.from_rotvec(rotvec).as_matrix()
    pose[:3, 3] = position
    return pose


poses = st.tuples(st.lists(st.floats(-2, 2), min_size=3, max_size=3), st.lists(st.floats(-3, 3), min_size=3, max_size=3))


@given(pose=poses, yaw=st.floats(-1.5, 1.5), pitch=st.floats(-1.5, 1.5), distance=st.floats(0.2, 5.0))
def test_a_point_is_in_view_exactly_when_its_bearings_are_within_the_half_fields(pose, yaw: float, pitch: float,
                                                                                distance: float) -> None:
    cam = camera(np.array(pose[0]), np.array(pose[1]))
    local = np.array([1.0, math.tan(yaw), math.tan(pitch)]) * distance  # x ahead, tan(bearing) aside and up
    point = cam[:3, :3] @ local + cam[:3, 3]
    inside = abs(yaw) <= HFOV / 2 and abs(pitch) <= VFOV / 2
    if min(abs(abs(yaw) - HFOV / 2), abs(abs(pitch) - VFOV / 2)) > 1e-6:  # not on the edge itself
        assert in_view(cam, point, HFOV, VFOV) == inside
    behind = cam[:3, :3] @ (local * np.array([-1.0, 1.0, 1.0])) + cam[:3, 3]
    assert not in_view(cam, behind, HFOV, VFOV)


def test_a_margin_shrinks_the_view_and_a_negative_one_widens_it() -> None:
    cam = camera(np.zeros(3), np.zeros(3))
    edge = np.array([1.0, 0.0, -math.tan(VFOV / 2 + 0.02)])  # 0.02 rad below the bottom edge
    assert not in_view(cam, edge, HFOV, VFOV)
    assert in_view(cam, edge, HFOV, VFOV, margin_rad=-0.06)
    assert not in_view(cam, np.array([1.0, 0.0, -math.tan(VFOV / 2 - 0.02)]), HFOV, VFOV, margin_rad=0.03)


def test_bad_inputs_are_named() -> None:
    with pytest.raises(InvalidValue, match="4 x 4"):
        in_view(np.eye(3), np.zeros(3), HFOV, VFOV)
    with pytest.raises(InvalidValue, match="fields of view"):
        in_view(np.eye(4), np.ones(3), HFOV, VFOV, margin_rad=1.0)
