"""Motion quality: q_M (eq. 7.1), monotone frontier, tables as data, ZMP, timing and q_E (eq. 7.2-7.11)."""

from __future__ import annotations

import json

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from ik_support import standing_q
from test_ik_trajectory import door_path

from domain.ik import IkParams, TrajectoryProblem, solve_trajectory
from domain.motion_quality.errors import MotionQualityInputError
from domain.motion_quality.execution_quality import execution_table, hand_mass, speed_samples
from domain.motion_quality.measure import measure_planning, planning_table
from domain.motion_quality.planning_quality import planning_quality
from domain.motion_quality.table import QualityTimeEntry, QualityTimeTable, monotone_frontier
from domain.motion_quality.timing import time_trajectory
from domain.motion_quality.zmp import GRAVITY, zmp
from domain.robot.model import load_talos


@settings(max_examples=200, deadline=None)
@given(c=st.integers(0, 900), t=st.integers(0, 40), dc=st.integers(0, 50), dt=st.integers(0, 5))
def test_planning_quality_is_bounded_and_monotone(c: int, t: int, dc: int, dt: int) -> None:
    q = planning_quality(c, t, 883, 5, 20)
    assert 0.0 <= q <= 1.0
    assert planning_quality(c + dc, t + dt, 883, 5, 20) >= q


def test_planning_quality_end_points() -> None:
    assert planning_quality(883, 20, 883, 5, 20) == 1.0
    assert planning_quality(883, 5, 883, 5, 20) == 0.0
    assert planning_quality(0, 20, 883, 5, 20) == 0.0
    assert planning_quality(441, 10, 882, 3, 10) == pytest.approx(0.5)
    with pytest.raises(MotionQualityInputError):
        planning_quality(1, 5, 10, 5, 5)


entries = st.lists(
    st.builds(
        QualityTimeEntry,
        params=st.fixed_dictionaries({"n": st.integers(0, 9)}),
        time_s=st.floats(0, 10),
        quality=st.floats(0, 1),
        feasible=st.booleans(),
    ),
    max_size=30,
)


@settings(max_examples=100, deadline=None)
@given(es=entries)
def test_frontier_is_the_monotone_chain(es: list[QualityTimeEntry]) -> None:
    front = monotone_frontier(es)
    times = [e.time_s for e in front]
    quals = [e.quality for e in front]
    assert times == sorted(times)
    assert all(b > a for a, b in zip(quals, quals[1:], strict=False))
    for e in es:  # anything left out is matched by something at least as fast and as good
        if e.feasible and e not in front:
            assert any(f.time_s <= e.time_s and f.quality >= e.quality for f in front)


@settings(max_examples=50, deadline=None)
@given(es=entries)
def test_table_round_trips_through_json_and_csv(es: list[QualityTimeEntry]) -> None:
    table = QualityTimeTable("M:test", tuple(es), notes="n")
    back = QualityTimeTable.from_dict(json.loads(json.dumps(table.to_dict())))
    assert back.to_dict() == table.to_dict()
    lines = table.to_csv().strip().split("\n")
    assert len(lines) == 1 + len(es)
    assert lines[0].split(",")[-4:] == ["time_s", "quality", "feasible", "on_frontier"]


def test_bad_table_data() -> None:
    with pytest.raises(MotionQualityInputError):
        QualityTimeTable.from_dict({"element": "x"})
    with pytest.raises(MotionQualityInputError):
        QualityTimeEntry({}, time_s=-1.0, quality=0.5)
    with pytest.raises(MotionQualityInputError):
        QualityTimeEntry({}, time_s=1.0, quality=1.5)


def test_static_zmp_is_the_com_projection() -> None:
    robot = load_talos()
    q = standing_q()
    data = robot.model.createData()
    v = np.zeros(robot.model.nv)
    p, com = zmp(robot.model, data, q, v, v, 0.0)
    assert np.allclose(p, com[:2], atol=1e-9)


@pytest.mark.parametrize("seed", range(5))
def test_zmp_matches_inverse_dynamics(seed: int) -> None:
    """Independent check: the ZMP of the total contact wrench given by RNEA on the free flyer."""
    robot = load_talos()
    model = robot.model
    rng = np.random.default_rng(seed)
    q = standing_q()
    q[7:] += rng.uniform(-0.2, 0.2, model.nq - 7)
    q[7:] = np.clip(q[7:], model.lowerPositionLimit[7:], model.upperPositionLimit[7:])
    v = rng.uniform(-1, 1, model.nv)
    a = rng.uniform(-3, 3, model.nv)
    data = model.createData()
    p, _ = zmp(model, data, q, v, a, 0.0)
    m2 = model.copy()
    m2.gravity.linear = np.array([0, 0, -GRAVITY])
    d2 = m2.createData()
    tau = pin.rnea(m2, d2, q, v, a)
    pin.forwardKinematics(m2, d2, q)  # rnea does not fill oMi
    wrench = d2.oMi[1].act(pin.Force(tau[:6]))  # world frame, about the world origin
    f, t = wrench.linear, wrench.angular
    expected = np.array([-t[1] / f[2], t[0] / f[2]])
    np.testing.assert_allclose(p, expected, atol=1e-6)


@pytest.fixture(scope="module")
def door_waypoints() -> np.ndarray:
    # the thesis's test motion for q_E holds the CoM still (7.2.2)
    r = solve_trajectory(TrajectoryProblem("left", door_path(), standing_q()), IkParams(n_traj=8, com_mode="hold"))
    assert r.feasible
    return r.q_trajectory


def test_timing_scales_with_speed_and_rests_at_the_ends(door_waypoints: np.ndarray) -> None:
    model = load_talos().model
    slow = time_trajectory(model, door_waypoints, 0.2)
    fast = time_trajectory(model, door_waypoints, 0.8)
    assert slow.duration_s == pytest.approx(4 * fast.duration_s)
    assert np.allclose(fast.v[0], 0) and np.allclose(fast.v[-1], 0)
    assert np.allclose(fast.q[-1], door_waypoints[-1], atol=1e-9)
    vmax = model.velocityLimit[6:]
    assert np.all(np.abs(fast.v[:, 6:]) <= 0.8 * vmax * 1.25)


def test_execution_quality_falls_with_speed(door_waypoints: np.ndarray) -> None:
    samples = speed_samples(door_waypoints, "left")
    speeds = [s.speed_fraction for s in samples]
    assert speeds[0] == pytest.approx(0.1) and speeds[-1] == pytest.approx(1.0)
    q = [s.quality for s in samples]
    assert q[0] == pytest.approx(1.0) and q[-1] == pytest.approx(0.0)
    assert all(b <= a + 1e-9 for a, b in zip(q, q[1:], strict=False))
    d = [s.d_zmp_m for s in samples]
    assert all(b >= a - 1e-9 for a, b in zip(d, d[1:], strict=False))
    durations = [s.duration_s for s in samples]
    assert all(b < a for a, b in zip(durations, durations[1:], strict=False))
    table = execution_table("E:door", samples)
    assert len(table.frontier) >= 5  # slower = more time, more quality: a monotone chain
    assert 1.0 < hand_mass("left") < 3.0


def test_execution_quality_rejects_bad_speeds(door_waypoints: np.ndarray) -> None:
    with pytest.raises(MotionQualityInputError):
        speed_samples(door_waypoints, "left", speeds=[0.05, 1.0])
    with pytest.raises(MotionQualityInputError):
        speed_samples(door_waypoints, "tail")


def test_measured_planning_table() -> None:
    problem = TrajectoryProblem("left", door_path(), standing_q())
    ms = measure_planning(problem, [0, 10], [5, 6], n_traj_min=5, n_traj_max=20, repeats=1)
    assert len(ms) == 4 and all(m.feasible for m in ms)
    assert all(m.time_s > 0 and len(m.waypoint_times_s) == m.n_traj for m in ms)
    table = planning_table("M:door", ms)
    q = {(m.n_collision, m.n_traj): m.quality for m in ms}
    assert q[(0, 5)] == 0.0 and q[(10, 6)] == pytest.approx(10 / 883 / 15, rel=1e-6)
    assert len(table.frontier) >= 1


def test_plan_duration_adds_the_approach_segment(door_waypoints: np.ndarray) -> None:
    from domain.motion_quality.timing import plan_duration, segment_durations

    model = load_talos().model
    q0 = standing_q()
    total = plan_duration(model, q0, door_waypoints, 0.5)
    path_only = segment_durations(model, door_waypoints, 0.5).sum()
    assert total > path_only
    assert plan_duration(model, q0, door_waypoints, 0.25) == pytest.approx(2 * total)
