"""Simulated senses against ground truth: camera and laser clouds of the table, proprioception, health."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sim.scenes.catalog import TABLE_CENTER_M, TABLE_HALF_M, TABLE_TOP_Z_M
from sim.sensors import LaserConfig, assemble
from sim.world import SimWorld

TABLE_RGB = np.array([153, 102, 51], dtype=np.uint8)


def _to_world(points: np.ndarray, transform: np.ndarray) -> np.ndarray:
    return points.astype(float) @ transform[:3, :3].T + transform[:3, 3]


def _table_top_points(points_w: np.ndarray, colors: np.ndarray) -> np.ndarray:
    is_table = np.all(colors == TABLE_RGB, axis=1)
    inside = (np.abs(points_w[:, 0] - TABLE_CENTER_M[0]) < TABLE_HALF_M[0] - 0.02) & (
        np.abs(points_w[:, 1] - TABLE_CENTER_M[1]) < TABLE_HALF_M[1] - 0.02
    )
    return points_w[is_table & inside & (points_w[:, 2] > TABLE_TOP_Z_M - 0.1)]


@pytest.fixture(scope="module")
def looking_at_table() -> SimWorld:
    world = SimWorld("table", seed=3, laser=LaserConfig(spin_rate_rad_s=1.0), laser_on=True)
    world.command_trajectory(["head_1_joint"], [0.5], [[0.7]])
    world.run(1.0)
    return world


def test_camera_cloud_of_the_table_top_lies_on_its_plane(looking_at_table: SimWorld) -> None:
    world = looking_at_table
    image = world.depth_camera()
    truth = world.truth()
    cam_w = truth.frames["head_camera"].matrix()
    points_w = _to_world(image.points, cam_w)
    top = _table_top_points(points_w, image.colors)
    assert len(top) > 1000
    assert np.max(np.abs(top[:, 2] - TABLE_TOP_Z_M)) < 0.01
    # the camera pose it reports (kinematics) matches the truth through the base pose
    base_w = truth.base.matrix()
    assert np.allclose(base_w @ image.camera_in_base, cam_w, atol=1e-6)
    assert image.ranges.shape == (120, 160)
    # colours come from the geoms hit: the bottle (cyan) shows up in the image
    bottle = np.all(image.colors == np.array([51, 204, 230], dtype=np.uint8), axis=1)
    assert bottle.sum() > 20
    near = points_w[bottle]
    assert (
        np.linalg.norm(
            np.median(near[:, :2], axis=0) - truth.objects["plastic_bottle"].position[:2]
        )
        < 0.05
    )


def test_rolling_laser_sweeps_a_cloud_of_the_table_in_a_half_turn(
    looking_at_table: SimWorld,
) -> None:
    world = looking_at_table
    world.laser()  # drop lines from before
    half_turn = world.laser_config.half_turn_s
    assert math.isclose(half_turn, math.pi, rel_tol=1e-9)
    lines, points_w = [], []
    while world.time < half_turn + 1.05:  # each line placed with the base pose of its instant
        world.step(10)
        base_w = world.truth().base.matrix()
        new = world.laser()
        lines += new
        points_w += [_to_world(ln.points, base_w) for ln in new]
    assert abs(len(lines) - half_turn * world.laser_config.line_rate_hz) <= 3
    rolls = np.unwrap([ln.roll_rad for ln in lines])
    assert rolls[-1] - rolls[0] == pytest.approx(math.pi, abs=0.1)
    points_w = np.concatenate(points_w)
    _, colors = assemble(lines)
    top = _table_top_points(points_w, colors)
    assert len(top) > 200
    assert np.max(np.abs(top[:, 2] - TABLE_TOP_Z_M)) < 0.01
    floor = points_w[np.all(colors == np.array([128, 128, 128], dtype=np.uint8), axis=1)]
    assert len(floor) > 1000 and np.max(np.abs(floor[:, 2])) < 0.015


def test_laser_rate_is_configurable_and_sets_cloud_density() -> None:
    counts = {}
    for rate in (0.5, 1.0):
        world = SimWorld("flat", seed=0, laser=LaserConfig(spin_rate_rad_s=rate), laser_on=True)
        world.run(2.0)
        counts[rate] = len(world.laser())
        assert world.laser_config.half_turn_s == pytest.approx(math.pi / rate)
    assert counts[0.5] == counts[1.0]  # same line rate...
    # ...but half as many lines per half turn at the faster spin: a sparser 3-D sweep
    slow = SimWorld("flat", laser=LaserConfig(spin_rate_rad_s=0.5))
    fast = SimWorld("flat", laser=LaserConfig(spin_rate_rad_s=1.0))
    assert slow._laser.lines_per_half_turn == 2 * fast._laser.lines_per_half_turn - 1 or (
        slow._laser.lines_per_half_turn == 2 * fast._laser.lines_per_half_turn
    )


def test_same_seed_same_noise_different_seed_different_noise() -> None:
    a, b, c = (SimWorld("flat", seed=s) for s in (7, 7, 8))
    ia, ib, ic = a.depth_camera(), b.depth_camera(), c.depth_camera()
    assert np.array_equal(ia.points, ib.points)
    assert not np.array_equal(ia.points, ic.points)
    assert np.nanmedian(np.abs(ia.ranges - ic.ranges) / ia.ranges) < 0.01  # noise, not a new scene


def test_proprioception_reads_the_robot_standing() -> None:
    world = SimWorld("flat", seed=1)
    world.run(1.0)
    r = world.proprio()
    n = len(world.index.joints)
    assert r.q.shape == r.dq.shape == r.tau.shape == (n,)
    assert np.allclose(r.q, world.reference(), atol=0.05)
    # upright IMU, gravity on the accelerometer, feet carrying the weight
    assert abs(r.imu_orientation[3]) > 0.999
    assert r.imu_accel[2] == pytest.approx(9.81, abs=0.3)
    total_fz = sum(abs(r.wrenches[f"{s}_ankle"][0][2]) for s in ("left", "right"))
    foot_mass = 2 * (1.597773 + 0.01)
    mass = float(world.model.body_subtreemass[world.index.base_body])
    assert total_fz == pytest.approx((mass - foot_mass) * 9.81, rel=0.05)
    # knees carry torque
    knee = world.index.joint_index("leg_left_4_joint")
    assert abs(r.tau[knee]) > 20.0


def test_health_signals_move_with_load_and_time() -> None:
    world = SimWorld("flat", seed=2)
    h0 = world.health()
    world.run(5.0)
    h1 = world.health()
    knee = world.index.joint_index("leg_left_4_joint")
    head = world.index.joint_index("head_2_joint")
    assert h1.temperatures_c[knee] > h0.temperatures_c[knee] + 0.01  # loaded knee warms
    assert h1.temperatures_c[knee] > h1.temperatures_c[head]
    assert h1.battery_voltage_v < h0.battery_voltage_v
    assert 0.99 < h1.battery_soc < 1.0
    world.drain_battery(0.5)
    assert world.health().battery_voltage_v < h1.battery_voltage_v - 5.0
    # the relative encoder sees the gear wind up under the knee's torque
    tau = world.proprio().tau[knee]
    assert (
        np.sign(h1.encoder_difference[knee]) == -np.sign(tau)
        or abs(h1.encoder_difference[knee]) < 1e-3
    )
    assert abs(h1.encoder_relative[knee] - h1.encoder_absolute[knee]) > 1e-4
