"""LiveSim: a SimWorld run against the wall clock, producing the bus traffic of the sim actor.

The sim actor is a thin shell around this: it calls `advance(wall_time)` from a timer (in one
worker thread, the only one touching the world), publishes the returned (topic, message) pairs,
and forwards commands (`world.command_trajectory`, `world.gripper`, `world.stop`,
`world.disturb`) between two advances. Topics are relative to `hyoka/<robot>/`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from sim.errors import UnknownName
from sim.world import messages as M
from sim.world.stream import RealTimePacer, StreamSchedule
from sim.world.world import SimWorld

DEFAULT_RATES_HZ: dict[str, float] = {
    "joint_state": 100.0,
    "imu": 200.0,
    "wrench": 100.0,
    "camera": 5.0,
    "laser": 10.0,
    "truth": 20.0,
}
"""Publication rates of each stream in robot time [Hz]; 0 turns a stream off. "laser" is the rate
at which batches of scan lines are sent (the lines themselves come at the laser's line rate)."""

TOPICS: dict[str, str] = {
    "joint_state": "sensor/joint_state",
    "imu": "sensor/imu",
    "wrench": "sensor/wrench/{limb}",
    "camera": "sensor/raw/head_camera",
    "laser": "sensor/raw/laser",
    "truth_base": "sim/truth/base",
    "truth_object": "sim/truth/object/{name}",
}


@dataclass
class LiveSim:
    """A world, a pacer (speed factor: 1 = real time, 0 = as fast as possible) and a schedule."""

    world: SimWorld
    pacer: RealTimePacer = field(default_factory=RealTimePacer)
    schedule: StreamSchedule = field(default_factory=lambda: StreamSchedule(dict(DEFAULT_RATES_HZ)))

    def __post_init__(self) -> None:
        if self.schedule.rates_hz.get("laser", 0.0) > 0:
            self.world.laser_on = True

    def set_rate(self, stream: str, rate_hz: float) -> None:
        """Change a stream's rate [Hz] (0: off); the laser only spins while its stream is on."""
        if stream not in DEFAULT_RATES_HZ:
            raise UnknownName(f"unknown stream {stream!r}; streams: {', '.join(DEFAULT_RATES_HZ)}")
        self.schedule.set_rate(stream, rate_hz)
        if stream == "laser":
            self.world.laser_on = rate_hz > 0

    def advance(self, wall_time: float) -> list[tuple[str, object]]:
        """Step the world up to where the pacer wants it now, emitting due streams on the way."""
        w = self.world
        out: list[tuple[str, object]] = []
        steps = self.pacer.steps_due(w.time, wall_time, w.timestep)
        chunk = max(
            1, int(round(0.005 / w.timestep))
        )  # look at the schedule every 5 ms of robot time
        while steps > 0:
            n = min(chunk, steps)
            w.step(n)
            steps -= n
            out.extend(self._emit(self.schedule.due(w.time)))
        return out

    def _emit(self, due: list[str]) -> list[tuple[str, object]]:
        if not due:
            return []
        w = self.world
        out: list[tuple[str, object]] = []
        reading = w.proprio() if {"joint_state", "imu", "wrench"} & set(due) else None
        for stream in due:
            if stream == "joint_state" and reading is not None:
                out.append((TOPICS["joint_state"], M.joint_state(reading)))
            elif stream == "imu" and reading is not None:
                out.append((TOPICS["imu"], M.imu(reading)))
            elif stream == "wrench" and reading is not None:
                out.extend(
                    (TOPICS["wrench"].format(limb=msg.limb), msg) for msg in M.wrenches(reading)
                )
            elif stream == "camera":
                out.append((TOPICS["camera"], M.camera_cloud(w.depth_camera())))
            elif stream == "laser":
                cloud = M.laser_cloud(w.laser())
                if cloud is not None:
                    out.append((TOPICS["laser"], cloud))
            elif stream == "truth":
                truth = w.truth()
                out.append((TOPICS["truth_base"], M.truth_base_pose(truth)))
                out.extend(
                    (TOPICS["truth_object"].format(name=p.child), p)
                    for p in M.truth_object_poses(truth)
                )
        return out
