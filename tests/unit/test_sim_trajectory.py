"""Properties of trajectory validation and the reference player (pure numpy, no physics)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sim.errors import BadCommand, UnknownName
from sim.world.trajectory import ReferencePlayer, validate_trajectory

NAMES = ("a", "b", "c")
LO = np.array([-1.0, -2.0, 0.0])
HI = np.array([1.0, 2.0, 3.0])

times = st.lists(st.floats(0.01, 2.0), min_size=1, max_size=5).map(lambda d: list(np.cumsum(d)))


@settings(max_examples=60, deadline=None)
@given(ts=times, data=st.data())
def test_player_passes_through_waypoints_and_stays_in_limits(
    ts: list[float], data: st.DataObject
) -> None:
    values = [data.draw(st.floats(LO[1], HI[1])) for _ in ts]
    traj = validate_trajectory(["b"], ts, [[v] for v in values], NAMES, LO, HI)
    player = ReferencePlayer(np.array([0.0, 0.5, 1.0]))
    player.command(10.0, [1], traj)
    for t, v in zip(ts, values, strict=True):
        q, _ = player.sample(10.0 + t)
        assert q[1] == pytest.approx(v, abs=1e-9)
        assert q[0] == 0.0 and q[2] == 1.0  # other joints untouched
    for s in np.linspace(10.0, 10.0 + ts[-1], 50):
        q, _ = player.sample(float(s))
        lo = min([0.5, *values]) - 1e-9
        hi = max([0.5, *values]) + 1e-9
        assert lo <= q[1] <= hi  # cubic ease never overshoots a segment
    assert player.sample(10.0 + ts[-1] + 5.0)[0][1] == pytest.approx(values[-1])


@settings(max_examples=60, deadline=None)
@given(ts=st.lists(st.one_of(st.floats(-1.0, 3.0), st.just(float("nan"))), min_size=1, max_size=4))
def test_validation_accepts_only_positive_strictly_increasing_times(ts: list[float]) -> None:
    arr = np.array(ts)
    ok = np.all(np.isfinite(arr)) and arr[0] > 0 and np.all(np.diff(arr) > 0)
    positions = [[0.0] for _ in ts]
    if ok:
        validate_trajectory(["a"], ts, positions, NAMES, LO, HI)
    else:
        with pytest.raises(BadCommand):
            validate_trajectory(["a"], ts, positions, NAMES, LO, HI)


@given(v=st.floats(allow_nan=True, allow_infinity=True))
def test_validation_rejects_values_outside_limits_or_not_finite(v: float) -> None:
    if np.isfinite(v) and LO[2] - 1e-9 <= v <= HI[2] + 1e-9:  # limits allow rounding slack
        assert validate_trajectory(["c"], [1.0], [[v]], NAMES, LO, HI).positions[0, 0] == v
    else:
        with pytest.raises(BadCommand, match="'c'"):
            validate_trajectory(["c"], [1.0], [[v]], NAMES, LO, HI)


def test_unknown_joint_is_named() -> None:
    with pytest.raises(UnknownName, match="'z'"):
        validate_trajectory(["z"], [1.0], [[0.0]], NAMES, LO, HI)


def test_hold_freezes_midway_and_set_jumps() -> None:
    player = ReferencePlayer(np.zeros(3))
    player.command(0.0, [0], validate_trajectory(["a"], [1.0], [[1.0]], NAMES, LO, HI))
    assert player.active(0.5)[0] and not player.active(1.5)[0]
    player.hold(0.5)
    q = player.sample(0.5)[0][0]
    assert 0.0 < q < 1.0 and player.sample(5.0)[0][0] == q
    player.set(2, 2.5)
    assert player.sample(6.0)[0][2] == 2.5
