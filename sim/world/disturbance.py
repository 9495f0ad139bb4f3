"""Disturbances of the world as values: what a person or the environment does to objects and robot."""

from __future__ import annotations

from dataclasses import dataclass

DISTURBANCE_KINDS: tuple[str, ...] = ("slide", "lift", "cable", "push", "drop")
"""slide(object, dx, dy); lift(object, height, duration); cable(action place|remove, x, y, yaw);
push(force (fx, fy, fz), duration, body); drop(side)."""


@dataclass(frozen=True)
class DisturbanceAck:
    """Acknowledges an applied disturbance: kind, target, sim time it took effect [s], and the
    time its effect ends [s] (equal to `time_s` for instantaneous ones), plus a readable summary."""

    kind: str
    target: str
    time_s: float
    until_s: float
    summary: str
