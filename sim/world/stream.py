"""Pacing and stream schedules for running a SimWorld live: real-time pacing with a speed factor,
and sensor streams due at their own rates in robot time (what the sim actor needs)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from sim.errors import BadCommand


@dataclass
class RealTimePacer:
    """How far the simulation should be at a wall-clock instant: sim time advances `speed` times
    as fast as the wall clock (speed <= 0: as fast as possible, bounded by `max_chunk_s`).

    max_chunk_s [s] of robot time is stepped per call at most: a command (a stop) waits for the
    chunk in progress, so it bounds the command latency (50 ms chunks held stops up to 118 ms)."""

    speed: float = 1.0
    max_chunk_s: float = 0.02
    _sim0: float = 0.0
    _wall0: float | None = None

    def start(self, sim_time: float, wall_time: float) -> None:
        """Anchor sim time `sim_time` [s] to wall time `wall_time` [s]."""
        self._sim0, self._wall0 = sim_time, wall_time

    def set_speed(self, speed: float, sim_time: float, wall_time: float) -> None:
        """Change the speed factor without a jump."""
        if not math.isfinite(speed):
            raise BadCommand(f"speed factor must be finite, got {speed!r}")
        self.speed = speed
        self.start(sim_time, wall_time)

    def steps_due(self, sim_time: float, wall_time: float, timestep: float) -> int:
        """Number of physics steps to take now to catch up (at most one chunk)."""
        if self._wall0 is None:
            self.start(sim_time, wall_time)
        max_steps = max(1, int(self.max_chunk_s / timestep))
        if self.speed <= 0:
            return max_steps
        target = self._sim0 + self.speed * (wall_time - self._wall0)
        return max(0, min(max_steps, int((target - sim_time) / timestep + 1e-9)))

    def lag_s(self, sim_time: float, wall_time: float) -> float:
        """How far sim time is behind its target [s] (0 when running as fast as possible)."""
        if self._wall0 is None or self.speed <= 0:
            return 0.0
        return self._sim0 + self.speed * (wall_time - self._wall0) - sim_time


@dataclass
class StreamSchedule:
    """Named streams, each due every 1/rate seconds of robot time (rate <= 0: off)."""

    rates_hz: dict[str, float] = field(default_factory=dict)
    _next: dict[str, float] = field(default_factory=dict)

    def set_rate(self, name: str, rate_hz: float) -> None:
        """Add or change a stream's rate [Hz]."""
        if not math.isfinite(rate_hz):
            raise BadCommand(f"rate of stream {name!r} must be finite, got {rate_hz!r}")
        self.rates_hz[name] = rate_hz
        self._next.pop(name, None)

    def due(self, time_s: float) -> list[str]:
        """Streams due at robot time `time_s` [s]; each is then scheduled one period later
        (no bursts after a pause: a stream late by more than a period skips ahead)."""
        out = []
        for name, rate in self.rates_hz.items():
            if rate <= 0:
                continue
            period = 1.0 / rate
            nxt = self._next.get(name, time_s)
            if time_s + 1e-12 >= nxt:
                out.append(name)
                nxt += period
                if nxt <= time_s:
                    nxt = time_s + period
                self._next[name] = nxt
        return out
