"""Pacing and stream schedules: properties of the helpers a live sim loop uses."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sim.errors import BadCommand
from sim.world.stream import RealTimePacer, StreamSchedule


@settings(max_examples=50, deadline=None)
@given(speed=st.floats(0.1, 20.0), ticks=st.lists(st.floats(0.0, 0.03), min_size=1, max_size=60))
def test_pacer_keeps_sim_time_at_speed_times_wall_time(speed: float, ticks: list[float]) -> None:
    dt = 0.002
    pacer = RealTimePacer(speed=speed, max_chunk_s=10.0)
    sim, wall = 0.0, 100.0
    pacer.start(sim, wall)
    for tick in ticks:
        wall += tick
        sim += pacer.steps_due(sim, wall, dt) * dt
        assert sim <= speed * (wall - 100.0) + 1e-9  # never ahead
        assert speed * (wall - 100.0) - sim < dt + 1e-9  # at most one step behind


def test_pacer_as_fast_as_possible_takes_whole_chunks() -> None:
    pacer = RealTimePacer(speed=0.0, max_chunk_s=0.05)
    assert pacer.steps_due(0.0, 0.0, 0.002) == 25
    with pytest.raises(BadCommand):
        pacer.set_speed(float("nan"), 0.0, 0.0)


@settings(max_examples=50, deadline=None)
@given(rate=st.floats(1.0, 500.0), dt=st.sampled_from([0.001, 0.002, 0.005]))
def test_streams_fire_at_their_rate(rate: float, dt: float) -> None:
    sched = StreamSchedule({"a": rate, "off": 0.0})
    fired = 0
    n = int(round(2.0 / dt))
    for k in range(n):
        due = sched.due(k * dt)
        assert "off" not in due
        fired += "a" in due
    expected = min(2.0 * rate, n)  # cannot fire more often than it is asked
    assert abs(fired - expected) <= max(2, 0.02 * expected + 2.0 * rate * dt)


def test_late_stream_skips_instead_of_bursting() -> None:
    sched = StreamSchedule({"a": 10.0})
    assert sched.due(0.0) == ["a"]
    assert sched.due(5.0) == ["a"]  # 5 s pause: fires once
    assert sched.due(5.01) == []
    sched.set_rate("a", 100.0)
    assert sched.due(5.02) == ["a"]
