"""LiveSim: paced stepping and the sim actor's streams at their rates (no bus: the shell's core)."""

from __future__ import annotations

import pytest

from sim.errors import UnknownName
from sim.world import SimWorld
from sim.world.live import LiveSim
from sim.world.stream import RealTimePacer


def test_streams_come_at_their_rates_in_robot_time() -> None:
    live = LiveSim(SimWorld("table", seed=0), pacer=RealTimePacer(speed=2.0, max_chunk_s=10.0))
    live.pacer.start(0.0, 1000.0)
    counts: dict[str, int] = {}
    for k in range(1, 11):  # 10 wall ticks of 0.1 s at speed 2: 2 s of robot time
        for topic, _msg in live.advance(1000.0 + 0.1 * k):
            counts[topic] = counts.get(topic, 0) + 1
    assert live.world.time == pytest.approx(2.0, abs=0.003)
    assert counts["sensor/joint_state"] == pytest.approx(200, abs=2)
    assert counts["sensor/imu"] == pytest.approx(400, abs=2)
    assert counts["sensor/wrench/left_ankle"] == pytest.approx(200, abs=2)
    assert counts["sensor/raw/head_camera"] == pytest.approx(10, abs=1)
    assert counts["sensor/raw/laser"] == pytest.approx(20, abs=1)
    assert counts["sim/truth/base"] == pytest.approx(40, abs=1)
    assert counts["sim/truth/object/plastic_bottle"] == counts["sim/truth/base"]


def test_rates_change_and_unknown_streams_are_named() -> None:
    live = LiveSim(SimWorld("flat", seed=0), pacer=RealTimePacer(speed=0.0, max_chunk_s=0.5))
    live.set_rate("camera", 0.0)
    live.set_rate("laser", 0.0)
    assert not live.world.laser_on
    topics = {t for t, _ in live.advance(0.0)}
    assert "sensor/raw/head_camera" not in topics and "sensor/raw/laser" not in topics
    assert live.world.time == pytest.approx(0.5)
    with pytest.raises(UnknownName, match="unknown stream 'sonar'"):
        live.set_rate("sonar", 1.0)
