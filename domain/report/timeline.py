"""The perception / planning / execution timeline of a task (the thesis' P/M/E view, Fig. 3.x/7.x):
one row per action with its three phases as consecutive bars, drawn into an RGB image."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from domain.errors import InvalidValue

COLOURS = {"P": (66, 133, 244), "M": (251, 188, 5), "E": (52, 168, 83)}
"""Bar colours: perception blue, planning (motion) yellow, execution green."""


@dataclass(frozen=True)
class ActionTiming:
    """One executed action: its name, when it started [s, from the task start], and the time spent
    perceiving, planning and executing [s]."""

    action: str
    start_s: float
    perception_s: float
    planning_s: float
    execution_s: float
    outcome: str = "succeeded"

    def __post_init__(self) -> None:
        for name in ("start_s", "perception_s", "planning_s", "execution_s"):
            value = getattr(self, name)
            if not np.isfinite(value) or value < 0:
                raise InvalidValue(f"ActionTiming.{name} must be a finite time >= 0 [s], got {value}")

    @property
    def end_s(self) -> float:
        return self.start_s + self.perception_s + self.planning_s + self.execution_s


def totals(timings: list[ActionTiming]) -> dict[str, float]:
    """Total P, M and E time and the task's wall span [s]."""
    if not timings:
        return {"P": 0.0, "M": 0.0, "E": 0.0, "span": 0.0}
    return {
        "P": sum(t.perception_s for t in timings),
        "M": sum(t.planning_s for t in timings),
        "E": sum(t.execution_s for t in timings),
        "span": max(t.end_s for t in timings) - min(t.start_s for t in timings),
    }


def render(timings: list[ActionTiming], width: int = 900, row_height: int = 28, margin: int = 8) -> np.ndarray:
    """An RGB image (H, W, 3) uint8: a white background, one row per action, bars for P, M and E
    along a common time axis (the task's span fills the width), failed actions outlined in red."""
    rows = max(1, len(timings))
    image = np.full((rows * row_height + 2 * margin, width, 3), 255, np.uint8)
    if not timings:
        return image
    t0 = min(t.start_s for t in timings)
    span = max(max(t.end_s for t in timings) - t0, 1e-6)
    scale = (width - 2 * margin) / span

    def x(t: float) -> int:
        return int(round(margin + (t - t0) * scale))

    for i, timing in enumerate(timings):
        top = margin + i * row_height + 4
        bottom = margin + (i + 1) * row_height - 4
        cursor = timing.start_s
        for phase, duration in (("P", timing.perception_s), ("M", timing.planning_s), ("E", timing.execution_s)):
            a, b = x(cursor), max(x(cursor + duration), x(cursor) + (1 if duration > 0 else 0))
            image[top:bottom, a:b] = COLOURS[phase]
            cursor += duration
        if timing.outcome != "succeeded":
            a, b = x(timing.start_s), max(x(timing.end_s), x(timing.start_s) + 2)
            image[top, a:b] = image[bottom - 1, a:b] = (219, 68, 55)
            image[top:bottom, a] = image[top:bottom, b - 1] = (219, 68, 55)
    return image
