"""A planned joint trajectory's duration and fastest joint speed (for the executor's log)."""

from __future__ import annotations

import numpy as np


def plan_speed(times_s: np.ndarray, positions: np.ndarray, start: np.ndarray | None = None) -> dict[str, float]:
    """The duration [s] of waypoints `positions` (K, n) [rad] at `times_s` (K,) [s] and their
    fastest joint speed [rad/s] over the segments, the first from `start` (n,) when given (else
    from the first waypoint); {} for no waypoints."""
    times, q = np.asarray(times_s, dtype=float), np.asarray(positions, dtype=float)
    if len(times) == 0:
        return {}
    first = q[:1] if start is None else np.asarray(start, dtype=float).reshape(1, -1)
    steps = np.abs(np.diff(np.vstack([first, q]), axis=0))
    dt = np.maximum(np.diff(np.concatenate([[0.0], times])), 1e-9)
    return {"duration_s": round(float(times[-1]), 2), "peak_rad_s": round(float(np.max(steps / dt[:, None])), 2)}
