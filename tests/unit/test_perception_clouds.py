"""Cloud placement helpers: pose matrices, the ground frame, crops, pose history, sweep window."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from domain.perception.clouds import (
    SweepAccumulator,
    TimedHistory,
    crop_above,
    ground_frame,
    pose_matrix,
    transform,
)
from domain.task.atoms import Atom, parse_atom

coords = st.floats(-10, 10)
angles = st.floats(-3.1, 3.1)


def quat(roll: float, pitch: float, yaw: float) -> np.ndarray:
    from scipy.spatial.transform import Rotation

    return Rotation.from_euler("xyz", [roll, pitch, yaw]).as_quat()


@given(x=coords, y=coords, z=coords, roll=angles, pitch=angles, yaw=angles)
def test_pose_matrix_is_the_rigid_transform_of_the_quaternion(x, y, z, roll, pitch, yaw) -> None:  # type: ignore[no-untyped-def]
    from scipy.spatial.transform import Rotation

    t = pose_matrix(np.array([x, y, z]), quat(roll, pitch, yaw))
    assert np.allclose(t[:3, :3], Rotation.from_euler("xyz", [roll, pitch, yaw]).as_matrix(), atol=1e-9)
    assert np.allclose(t[:3, 3], [x, y, z])


@given(x=coords, y=coords, z=st.floats(0.5, 1.5), yaw=angles, tilt=st.floats(-0.2, 0.2))
def test_ground_frame_keeps_x_y_yaw_and_sits_on_the_floor(x, y, z, yaw, tilt) -> None:  # type: ignore[no-untyped-def]
    t = ground_frame(np.array([x, y, z]), quat(tilt, -tilt, yaw))
    assert t[2, 3] == 0.0 and np.allclose(t[:3, 2], [0, 0, 1])
    assert np.allclose(t[:2, 3], [x, y])
    heading = math.atan2(t[1, 0], t[0, 0])
    assert abs(math.remainder(heading - yaw, 2 * math.pi)) < 0.25  # tilt perturbs the yaw a little


def test_transform_and_crop() -> None:
    pts = np.array([[0, 0, 0.5], [0, 0, 1.8]], np.float32)
    moved = transform(pts, pose_matrix(np.array([1.0, 0, 0]), np.array([0, 0, 0, 1.0])))
    kept, colors = crop_above(moved, np.zeros((2, 3), np.uint8), 1.4)
    assert kept.tolist() == [[1.0, 0.0, 0.5]] and len(colors) == 1


@given(times=st.lists(st.floats(0, 100), min_size=1, max_size=30), query=st.floats(-5, 110))
def test_pose_history_returns_the_pose_nearest_in_time(times: list[float], query: float) -> None:
    history = TimedHistory(horizon_s=1000.0)
    for t in sorted(times):
        history.add(t, np.full((4, 4), t))
    chosen = history.at(query)[0, 0]
    assert abs(chosen - query) <= min(abs(t - query) for t in times) + 1e-9


def test_sweep_window_drops_old_batches_and_restarts_when_time_goes_back() -> None:
    sweep = SweepAccumulator(window_s=3.0)
    for t in range(6):
        sweep.add(float(t), np.full((2, 3), t, np.float32), np.zeros((2, 3), np.uint8))
    points, _ = sweep.cloud()
    assert sorted(set(points[:, 0].tolist())) == [2.0, 3.0, 4.0, 5.0]
    sweep.add(0.5, np.zeros((1, 3), np.float32), np.zeros((1, 3), np.uint8))
    assert len(sweep.cloud()[0]) == 1


@given(name=st.sampled_from(["on", "grasp", "poured"]), args=st.lists(st.sampled_from(["cup", "larm", "table"]), max_size=3))
def test_parse_atom_inverts_str(name: str, args: list[str]) -> None:
    atom = Atom(name, tuple(args))
    assert parse_atom(str(atom)) == atom
