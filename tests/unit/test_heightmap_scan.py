"""Tests of the virtual horizontal laser scan and ICP scan matching that corrects walking odometry drift."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from domain.heightmap import InvalidHeightmapValue, match_scans, planar_transform, virtual_scan


def room(seed: int = 0) -> np.ndarray:
    """A 6 x 4 m room with walls 2 m tall, two pillars, and a floor (world frame)."""
    rng = np.random.default_rng(seed)
    s = np.linspace(0, 1, 400)
    z = np.linspace(0, 2, 81)
    walls = []
    for (x0, y0), (x1, y1) in [((-3, -2), (3, -2)), ((3, -2), (3, 2)), ((3, 2), (-3, 2)), ((-3, 2), (-3, -2))]:
        xs, zs = np.meshgrid(s, z)
        walls.append(np.column_stack((x0 + (x1 - x0) * xs.ravel(), y0 + (y1 - y0) * xs.ravel(), zs.ravel())))
    for cx, cy in ((1.0, 0.8), (-1.2, -0.6)):
        a = np.linspace(0, 2 * np.pi, 120)
        aa, zz = np.meshgrid(a, z)
        walls.append(np.column_stack((cx + 0.15 * np.cos(aa.ravel()), cy + 0.15 * np.sin(aa.ravel()), zz.ravel())))
    floor = np.column_stack((rng.uniform(-3, 3, (5000, 2)), np.zeros(5000)))
    return np.concatenate(walls + [floor])


def to_frame(points: np.ndarray, pose: np.ndarray) -> np.ndarray:
    inv = np.linalg.inv(pose)
    return points @ inv[:3, :3].T + inv[:3, 3]


def test_virtual_scan_sees_the_walls_and_not_the_floor() -> None:
    scan = virtual_scan(room(), height=1.0)
    r = scan.ranges
    assert np.isfinite(r).mean() > 0.95
    ahead = np.argmin(np.abs(scan.angles))
    assert r[ahead] == pytest.approx(3.0, abs=0.02)
    assert virtual_scan(room(), height=3.0).points.shape == (0, 2)  # above the walls: nothing


@given(dx=st.floats(-0.3, 0.3), dy=st.floats(-0.3, 0.3), dth=st.floats(-0.2, 0.2))
@settings(max_examples=20, deadline=None)
def test_icp_recovers_a_motion_from_a_rough_guess(dx, dy, dth) -> None:
    world = room()
    ref = virtual_scan(world, 1.0).points
    pose = planar_transform(dx, dy, dth)
    new = virtual_scan(to_frame(world, pose), 1.0).points
    m = match_scans(ref, new, guess=(dx * 0.6, dy * 0.6, dth * 0.6))
    assert m.x == pytest.approx(dx, abs=0.02) and m.y == pytest.approx(dy, abs=0.02)
    assert m.theta == pytest.approx(dth, abs=0.01)
    assert m.fitness > 0.8


def test_scan_matching_removes_most_of_the_odometry_drift_of_a_walk() -> None:
    world = room()
    rng = np.random.default_rng(42)
    true_pose = np.eye(4)
    odo_pose = np.eye(4)
    slam_pose = np.eye(4)
    ref = virtual_scan(world, 1.0).points
    for _ in range(12):
        step = planar_transform(0.15, 0.02, 0.05)
        true_pose = true_pose @ step
        noisy = planar_transform(0.15 + rng.normal(0.02, 0.03), 0.02 + rng.normal(0, 0.03), 0.05 + rng.normal(0, 0.02))
        odo_pose = odo_pose @ noisy
        new = virtual_scan(to_frame(world, true_pose), 1.0).points
        guess = slam_pose @ noisy  # predicted pose in the first scan's frame
        m = match_scans(ref, new, guess=(guess[0, 3], guess[1, 3], math.atan2(guess[1, 0], guess[0, 0])))
        slam_pose = m.matrix()
    odo_err = np.hypot(*(odo_pose[:2, 3] - true_pose[:2, 3]))
    slam_err = np.hypot(*(slam_pose[:2, 3] - true_pose[:2, 3]))
    print(f"odometry drift {odo_err:.3f} m, scan-matched {slam_err:.3f} m")
    assert slam_err < 0.04
    assert slam_err < odo_err / 3


def test_scan_inputs_are_validated() -> None:
    with pytest.raises(InvalidHeightmapValue):
        virtual_scan(np.zeros((3, 3)), height=1.0, thickness=0.0)
    with pytest.raises(InvalidHeightmapValue):
        match_scans(np.zeros((2, 2)), np.zeros((10, 2)))
    with pytest.raises(InvalidHeightmapValue):
        match_scans(np.zeros((10, 3)), np.zeros((10, 2)))
