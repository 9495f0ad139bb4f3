"""Upper-body joint trajectories: speed scale, velocity limits, waypoints reached, bad input."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sim.errors import BadCommand
from sim.walking.arms import MIN_JERK_PEAK, make_trajectory

JOINTS = ("arm_left_1_joint", "arm_left_4_joint")
LIMITS = np.array([2.7, 2.7])


@settings(max_examples=40, deadline=None)
@given(
    scale=st.floats(0.1, 1.0),
    wp=st.lists(st.tuples(st.floats(-1.5, 1.5), st.floats(-1.5, 0.0)), min_size=1, max_size=4),
)
def test_peak_speed_is_scale_times_limit_and_waypoints_are_reached(scale, wp):
    start = np.zeros(2)
    traj = make_trajectory(JOINTS, start, np.array(wp), LIMITS, speed_scale=scale)
    times = np.linspace(0.0, traj.duration, 2001)
    q = np.array([traj.sample(t) for t in times])
    v = np.abs(np.diff(q, axis=0)) / np.diff(times)[:, None]
    assert (v <= LIMITS * scale * 1.01 + 1e-9).all()
    for k, t in enumerate(traj.times[1:]):
        np.testing.assert_allclose(traj.sample(t), np.array(wp[k]), atol=1e-9)
    np.testing.assert_allclose(traj.sample(traj.duration + 1.0), np.array(wp[-1]))


def test_half_speed_takes_twice_as_long():
    wp = np.array([[1.0, -1.0]])
    fast = make_trajectory(JOINTS, np.zeros(2), wp, LIMITS, 1.0)
    slow = make_trajectory(JOINTS, np.zeros(2), wp, LIMITS, 0.5)
    assert slow.duration == pytest.approx(2.0 * fast.duration)
    assert fast.duration == pytest.approx(1.0 / 2.7 * MIN_JERK_PEAK)


def test_explicit_times_are_stretched_by_the_scale():
    traj = make_trajectory(JOINTS, np.zeros(2), np.array([[0.1, 0.0], [0.2, 0.0]]), LIMITS, 0.5, times=np.array([1.0, 2.0]))
    np.testing.assert_allclose(traj.times, [0.0, 2.0, 4.0])


def test_bad_trajectories_are_rejected():
    with pytest.raises(BadCommand, match="upper-body"):
        make_trajectory(("leg_left_1_joint",), np.zeros(1), np.zeros((1, 1)), np.ones(1))
    with pytest.raises(BadCommand, match="speed_scale"):
        make_trajectory(JOINTS, np.zeros(2), np.zeros((1, 2)), LIMITS, 0.0)
    with pytest.raises(BadCommand, match="waypoints"):
        make_trajectory(JOINTS, np.zeros(2), np.zeros((1, 3)), LIMITS)
    with pytest.raises(BadCommand, match="increasing"):
        make_trajectory(JOINTS, np.zeros(2), np.zeros((2, 2)), LIMITS, times=np.array([1.0, 0.5]))


def test_inner_waypoints_are_passed_through_not_stopped_at():
    """Three waypoints along a steady motion: at the inner ones the joints keep moving (each
    segment eased from rest to rest made held items shake loose: sim/control/waypoints.py)."""
    wp = np.array([[0.1, -0.1], [0.2, -0.2], [0.3, -0.3]])
    traj = make_trajectory(JOINTS, np.zeros(2), wp, LIMITS, times=np.array([0.5, 1.0, 1.5]))
    for t in (0.5, 1.0):
        speed = (traj.sample(t + 1e-4) - traj.sample(t - 1e-4)) / 2e-4
        np.testing.assert_allclose(speed, [0.2, -0.2], rtol=1e-3)
    np.testing.assert_allclose(traj.sample(1e-4) - traj.sample(0.0), 0.0, atol=1e-6)  # from rest
