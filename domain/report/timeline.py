"""The perception / planning / execution timeline of a task (the thesis' P/M/E view, Fig. 3.x/7.x):
one row per action with its three phases as consecutive bars, drawn into an RGB image."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from domain.errors import InvalidValue
from domain.report.glyphs import WIDTH, draw_text, text_width

COLOURS = {"P": (66, 133, 244), "M": (251, 188, 5), "E": (52, 168, 83)}
"""Bar colours: perception blue, planning (motion) yellow, execution green."""
FAILED = (219, 68, 55)
"""Outline and label colour of an action that did not succeed."""
LABEL_PX, HEADER_PX, AXIS_PX = 150, 14, 24
"""With labels: the action-name column, the legend row and the time axis [px]."""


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


def _tick_step(span_s: float, pixels: int) -> float:
    """A round tick interval [s] that puts ticks at least 50 px apart."""
    for step in (0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 30.0, 60.0, 120.0, 300.0, 600.0):
        if step * pixels / span_s >= 50:
            return step
    return 1200.0


def render(timings: list[ActionTiming], width: int = 900, row_height: int = 28, margin: int = 8,
           labels: bool = True) -> np.ndarray:
    """An RGB image (H, W, 3) uint8: a white background, one row per action, bars for P, M and E
    along a common time axis (the task's span fills the width), failed actions outlined in red.
    With `labels`: each row's action name (and outcome when not succeeded) on the left, a legend
    above and a time axis [s] below; without, the bars alone, `margin` px from every edge."""
    rows = max(1, len(timings))
    label_px, header_px, axis_px = (LABEL_PX, HEADER_PX, AXIS_PX) if labels else (0, 0, 0)
    height = rows * row_height + 2 * margin + header_px + axis_px
    image = np.full((height, width, 3), 255, np.uint8)
    if labels:
        x = margin + label_px
        for phase, name in (("P", "perception"), ("M", "planning"), ("E", "execution")):
            image[margin:margin + 7, x:x + 7] = COLOURS[phase]
            draw_text(image, name, x + 10, margin)
            x += 10 + text_width(name) + 16
    if not timings:
        return image
    t0 = min(t.start_s for t in timings)
    span = max(max(t.end_s for t in timings) - t0, 1e-6)
    left, right = margin + label_px, width - margin
    scale = (right - left) / span

    def x_of(t: float) -> int:
        return int(round(left + (t - t0) * scale))

    for i, timing in enumerate(timings):
        top = margin + header_px + i * row_height + 4
        bottom = margin + header_px + (i + 1) * row_height - 4
        cursor = timing.start_s
        for phase, duration in (("P", timing.perception_s), ("M", timing.planning_s), ("E", timing.execution_s)):
            a, b = x_of(cursor), max(x_of(cursor + duration), x_of(cursor) + (1 if duration > 0 else 0))
            image[top:bottom, a:b] = COLOURS[phase]
            cursor += duration
        failed = timing.outcome != "succeeded"
        if failed:
            a, b = x_of(timing.start_s), max(x_of(timing.end_s), x_of(timing.start_s) + 2)
            image[top, a:b] = image[bottom - 1, a:b] = FAILED
            image[top:bottom, a] = image[top:bottom, b - 1] = FAILED
        if labels:
            name = timing.action if not failed else f"{timing.action} ({timing.outcome})"
            fits = max(1, (label_px - 6) // (WIDTH + 1))
            draw_text(image, name[:fits], margin, (top + bottom) // 2 - 3, FAILED if failed else (0, 0, 0))
    if labels:
        axis = height - margin - axis_px + 4
        image[axis, left:right] = (0, 0, 0)
        step = _tick_step(span, right - left)
        k = 0
        while k * step <= span + 1e-9:
            x = x_of(t0 + k * step)
            image[axis:axis + 4, x] = (0, 0, 0)
            label = f"{k * step:g}"
            draw_text(image, label, min(x - text_width(label) // 2, right - text_width(label)), axis + 6)
            k += 1
        draw_text(image, "time [s]", margin, axis + 6)
    return image
