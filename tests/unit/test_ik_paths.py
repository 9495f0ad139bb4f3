"""End-effector paths: ends, arcs, sequences and the door path's geometry (properties)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from domain.ik import ArcPath, IkInputError, LinePath, PathSequence, door_opening_path, sample_path

vec = st.lists(st.floats(-1, 1), min_size=3, max_size=3).map(np.array)


def se3(t: np.ndarray, w: np.ndarray) -> pin.SE3:
    return pin.SE3(pin.exp3(w), t)


@settings(max_examples=50, deadline=None)
@given(t0=vec, t1=vec, w0=vec, w1=vec, n=st.integers(2, 30))
def test_line_path_samples_start_and_goal(t0, t1, w0, w1, n) -> None:
    a, b = se3(t0, w0), se3(t1, w1)
    poses = sample_path(LinePath(a, b), n)
    assert len(poses) == n
    assert np.allclose(poses[0].homogeneous, a.homogeneous, atol=1e-9)
    assert np.allclose(poses[-1].homogeneous, b.homogeneous, atol=1e-7)
    steps = [np.linalg.norm(poses[k + 1].translation - poses[k].translation) for k in range(n - 1)]
    assert np.ptp(steps) < 1e-9  # uniform in translation


@settings(max_examples=50, deadline=None)
@given(t0=vec, pivot=vec, axis=vec.filter(lambda a: np.linalg.norm(a) > 0.1), angle=st.floats(-3, 3))
def test_arc_keeps_distance_to_pivot_and_rotates_rigidly(t0, pivot, axis, angle) -> None:
    start = se3(t0, np.zeros(3))
    arc = ArcPath(start, pivot, axis, angle)
    for s in np.linspace(0, 1, 7):
        p = arc.pose(s)
        assert abs(np.linalg.norm(p.translation - pivot) - np.linalg.norm(t0 - pivot)) < 1e-9
        rel = p * start.inverse()  # a rotation about the axis through the pivot
        assert np.allclose(rel.act(pivot), pivot, atol=1e-9)


def test_sequence_is_continuous_and_hits_part_ends() -> None:
    a = pin.SE3(np.eye(3), np.zeros(3))
    b = pin.SE3(np.eye(3), np.array([0.3, 0.0, 0.0]))
    c = pin.SE3(pin.exp3(np.array([0, 0, 1.0])), np.array([0.3, 0.2, 0.0]))
    seq = PathSequence((LinePath(a, b), LinePath(b, c)))
    poses = sample_path(seq, 41)
    assert np.allclose(poses[-1].homogeneous, c.homogeneous)
    jumps = [np.linalg.norm(poses[k + 1].translation - poses[k].translation) for k in range(40)]
    assert max(jumps) < 0.03


def test_door_path_turns_lever_down_then_pulls_towards_robot() -> None:
    grasp = pin.SE3(np.eye(3), np.array([0.5, 0.3, 1.0]))
    path = door_opening_path(grasp, np.array([0.5, 0.38, 1.0]), np.array([-1.0, 0, 0]), np.array([0.5, -0.45, 1.0]))
    lowest = min(path.pose(s).translation[2] for s in np.linspace(0, 0.3, 10))
    assert lowest < 1.0 - 0.02
    end = path.pose(1.0).translation
    assert end[0] < 0.5 - 0.1  # pulled towards the robot (-x)
    assert abs(np.linalg.norm(end[:2] - [0.5, -0.45]) - 0.75) < 1e-9


def test_push_door_moves_the_handle_away() -> None:
    grasp = pin.SE3(np.eye(3), np.array([1.5, -0.35, 1.0]))
    path = door_opening_path(
        grasp, np.array([1.5, -0.35, 1.0]), np.array([-1.0, 0, 0]), np.array([1.5, 0.45, 1.0]), push=True
    )
    end = path.pose(1.0).translation
    assert end[0] > 1.5 + 0.1  # pushed away from the robot (+x)
    assert abs(np.linalg.norm(end[:2] - [1.5, 0.45]) - 0.8) < 1e-9


def test_bad_paths_raise() -> None:
    good = pin.SE3.Identity()
    with pytest.raises(IkInputError):
        ArcPath(good, np.zeros(3), np.zeros(3), 1.0)
    with pytest.raises(IkInputError):
        LinePath(good, pin.SE3(np.eye(3), np.array([np.nan, 0, 0])))
    with pytest.raises(IkInputError):
        sample_path(LinePath(good, good), 1)
    with pytest.raises(IkInputError):
        PathSequence(())
