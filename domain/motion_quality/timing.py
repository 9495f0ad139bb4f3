"""Time-parametrisation of a joint-space waypoint trajectory at a fraction of the actuators' maximum speeds.

Each segment lasts PEAK_RATIO * max_i |dq_i| / (speed_fraction * v_max,i) (the slowest joint at the
given fraction of its limit; PEAK_RATIO = 1.5 is the peak-to-mean velocity ratio of a rest-to-rest
cubic), and the waypoints are joined by a clamped cubic spline in the tangent space at the first
waypoint (zero velocity at both ends), sampled uniformly per segment.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from scipy.interpolate import CubicSpline

from domain.motion_quality.errors import MotionQualityInputError

PEAK_RATIO = 1.5
MIN_SEGMENT_S = 0.01


@dataclass(frozen=True)
class TimedTrajectory:
    """Samples of a timed trajectory: times (K,) [s], q (K, nq) [m, rad], v and a (K, nv) [rad/s, rad/s^2]."""

    times: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray

    @property
    def duration_s(self) -> float:
        """Total duration [s]."""
        return float(self.times[-1])


def segment_durations(
    model: pin.Model, waypoints: np.ndarray, speed_fraction: float, velocity_limit: np.ndarray | None = None
) -> np.ndarray:
    """Duration of each segment [s] at `speed_fraction` (0, 1] of the joints' velocity limits."""
    if not (0 < speed_fraction <= 1):
        raise MotionQualityInputError(f"speed_fraction must be in (0, 1], got {speed_fraction}")
    wp = np.asarray(waypoints, dtype=float)
    if wp.ndim != 2 or wp.shape[1] != model.nq or wp.shape[0] < 2 or not np.isfinite(wp).all():
        raise MotionQualityInputError(f"waypoints must be a finite (N >= 2, {model.nq}) array, got {wp.shape}")
    vmax = np.asarray(model.velocityLimit if velocity_limit is None else velocity_limit, dtype=float)[6:]
    steps = np.array([np.abs(pin.difference(model, wp[k], wp[k + 1])[6:]) for k in range(len(wp) - 1)])
    return np.maximum(PEAK_RATIO * (steps / (speed_fraction * vmax)).max(axis=1), MIN_SEGMENT_S)


def time_trajectory(
    model: pin.Model,
    waypoints: np.ndarray,
    speed_fraction: float,
    samples_per_segment: int = 20,
    velocity_limit: np.ndarray | None = None,
) -> TimedTrajectory:
    """Timed, sampled trajectory through the waypoints at the given speed fraction."""
    wp = np.asarray(waypoints, dtype=float)
    durations = segment_durations(model, wp, speed_fraction, velocity_limit)
    knots = np.concatenate([[0.0], np.cumsum(durations)])
    x = np.array([pin.difference(model, wp[0], w) for w in wp])
    spline = CubicSpline(knots, x, bc_type="clamped", axis=0)
    times = np.concatenate(
        [np.linspace(knots[k], knots[k + 1], samples_per_segment, endpoint=False) for k in range(len(durations))]
        + [knots[-1:]]
    )
    xs, vs, acc = spline(times), spline(times, 1), spline(times, 2)
    qs = np.array([pin.integrate(model, wp[0], xi) for xi in xs])
    return TimedTrajectory(times=times, q=qs, v=vs, a=acc)


def plan_duration(
    model: pin.Model, q_start: np.ndarray, waypoints: np.ndarray, speed_fraction: float
) -> float:
    """Execution time [s] of moving from `q_start` through the waypoints at `speed_fraction` of the joint limits."""
    wp = np.vstack([np.asarray(q_start, dtype=float)[None, :], np.asarray(waypoints, dtype=float)])
    return float(segment_durations(model, wp, speed_fraction).sum())
