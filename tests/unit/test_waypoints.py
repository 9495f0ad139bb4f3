"""The joint reference through waypoints: passes through them, at rest only at both ends, no
overshoot, velocity continuous, no faster than 1.5 times a segment's mean speed."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from sim.control.waypoints import hermite, knot_velocities

paths = st.integers(2, 8).flatmap(lambda k: st.tuples(
    st.lists(st.floats(0.02, 1.0), min_size=k - 1, max_size=k - 1),
    st.lists(st.lists(st.floats(-2.0, 2.0), min_size=2, max_size=2), min_size=k, max_size=k)))


def sampled(times: np.ndarray, q: np.ndarray, v: np.ndarray, k: int, n: int = 41) -> tuple[np.ndarray, np.ndarray]:
    """Positions and velocities along segment k at n fractions."""
    h = float(times[k + 1] - times[k])
    out = [hermite(s, q[k], q[k + 1], v[k], v[k + 1], h) for s in np.linspace(0.0, 1.0, n)]
    return np.array([o[0] for o in out]), np.array([o[1] for o in out])


@settings(max_examples=60, deadline=None)
@given(path=paths)
def test_the_reference_passes_every_waypoint_without_overshoot_or_speeding(path) -> None:
    gaps, points = path
    times = np.concatenate([[0.0], np.cumsum(gaps)])
    q = np.array(points)
    v = knot_velocities(times, q)
    assert np.all(v[0] == 0.0) and np.all(v[-1] == 0.0)
    for k in range(len(times) - 1):
        pos, vel = sampled(times, q, v, k)
        np.testing.assert_allclose(pos[0], q[k], atol=1e-12)
        np.testing.assert_allclose(pos[-1], q[k + 1], atol=1e-12)
        np.testing.assert_allclose(vel[0], v[k], atol=1e-9)  # continuous: each segment starts at the knot's velocity
        np.testing.assert_allclose(vel[-1], v[k + 1], atol=1e-9)
        lo, hi = np.minimum(q[k], q[k + 1]), np.maximum(q[k], q[k + 1])
        assert np.all(pos >= lo - 1e-9) and np.all(pos <= hi + 1e-9)
        mean = np.abs(q[k + 1] - q[k]) / (times[k + 1] - times[k])
        assert np.all(np.abs(vel) <= 1.5 * mean + 1e-9)


def test_a_steady_path_is_passed_through_at_its_speed_not_in_pulses() -> None:
    """Ten waypoints 0.13 s apart along a steady joint motion: between the first and the last
    segment the joint moves at the path's speed throughout (eased from rest to rest at every
    waypoint it stopped ten times)."""
    times = np.arange(11) * 0.13
    q = (np.arange(11) * 0.02)[:, None]
    v = knot_velocities(times, q)
    speed = 0.02 / 0.13
    np.testing.assert_allclose(v[1:-1, 0], speed)
    for k in range(1, 9):
        _, vel = sampled(times, q, v, k)
        np.testing.assert_allclose(vel[:, 0], speed, rtol=1e-9)


def test_a_joint_turning_back_stops_at_the_turn() -> None:
    times = np.array([0.0, 0.5, 1.0])
    q = np.array([[0.0], [1.0], [0.2]])
    assert knot_velocities(times, q)[1, 0] == 0.0
