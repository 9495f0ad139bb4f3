"""Joint-space trajectories for the upper body (torso, arms, head) with a speed scale, and grippers.

A trajectory is a list of waypoints for some named joints. One waypoint is reached by a min-jerk
segment; several are passed through by a monotone cubic, at rest only at the first and the last
(sim/control/waypoints.py: easing each segment from rest to rest shook held items loose). Without
explicit times a segment lasts so long that the fastest joint peaks at (at most) `speed_scale`
times its actuator's velocity limit, as in the thesis' speed knob (7.2.2: every joint
proportional to its maximum velocity, 0.1 to 1).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from domain.robot import talos
from sim.control.waypoints import hermite, knot_velocities
from sim.errors import BadCommand
from sim.walking.swing import min_jerk

MIN_JERK_PEAK = 1.875
"""Peak velocity of a min-jerk segment relative to its mean velocity [-]."""

UPPER_BODY: tuple[str, ...] = tuple(
    j for j in talos.ACTUATED_JOINTS if not j.startswith("leg_") and j not in talos.GRIPPER_JOINTS.values()
)
"""Joints an upper-body trajectory may drive (not legs, not grippers)."""


@dataclass(frozen=True)
class JointTrajectory:
    """Waypoints (K, n) [rad] for `joints` at `times` (K,) [s] relative to the start (first 0),
    after dividing by the speed scale."""

    joints: tuple[str, ...]
    times: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray = field(init=False, repr=False)
    """At the waypoints [rad/s] (sim/control/waypoints.py)."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "velocities", knot_velocities(self.times, self.positions))

    @property
    def duration(self) -> float:
        """[s]"""
        return float(self.times[-1])

    def sample(self, t: float) -> np.ndarray:
        """Positions (n,) [rad] at time t [s] since the start (held after the end)."""
        if t <= 0.0:
            return self.positions[0].copy()
        if t >= self.duration:
            return self.positions[-1].copy()
        k = int(np.searchsorted(self.times, t, side="right")) - 1
        t0, t1 = self.times[k], self.times[k + 1]
        if len(self.times) == 2:  # one waypoint: min-jerk from rest to rest
            s = min_jerk((t - t0) / (t1 - t0))
            return self.positions[k] + s * (self.positions[k + 1] - self.positions[k])
        q, _ = hermite((t - t0) / (t1 - t0), self.positions[k], self.positions[k + 1], self.velocities[k],
                       self.velocities[k + 1], float(t1 - t0))
        return q


def make_trajectory(
    joints: tuple[str, ...] | list[str],
    start: np.ndarray,
    waypoints: np.ndarray,
    velocity_limits: np.ndarray,
    speed_scale: float = 1.0,
    times: np.ndarray | None = None,
) -> JointTrajectory:
    """A trajectory from the current positions `start` (n,) through `waypoints` (K, n) [rad].

    times (K,) [s] are the nominal arrival times (stretched by 1 / speed_scale); without them
    each segment is timed from velocity_limits (n,) [rad/s] so that the peak joint speed is
    speed_scale times the limit.
    """
    joints = tuple(joints)
    unknown = [j for j in joints if j not in UPPER_BODY]
    if unknown:
        raise BadCommand(f"not upper-body joints: {unknown}")
    if len(set(joints)) != len(joints):
        raise BadCommand("duplicate joint names in trajectory")
    if not 0.05 <= speed_scale <= 1.0:
        raise BadCommand(f"speed_scale must be in [0.05, 1], got {speed_scale}")
    wp = np.atleast_2d(np.asarray(waypoints, dtype=float))
    if wp.shape[1] != len(joints) or not np.isfinite(wp).all():
        raise BadCommand(f"waypoints must be finite (K, {len(joints)}), got shape {wp.shape}")
    positions = np.vstack([np.asarray(start, dtype=float).reshape(1, -1), wp])
    if times is None:
        v = np.asarray(velocity_limits, dtype=float) * speed_scale
        seg = np.abs(np.diff(positions, axis=0)) / v * MIN_JERK_PEAK
        durations = np.maximum(seg.max(axis=1), 0.05)
        t = np.concatenate([[0.0], np.cumsum(durations)])
    else:
        given = np.asarray(times, dtype=float).reshape(-1)
        if given.shape != (len(wp),) or not np.all(np.diff(np.concatenate([[0.0], given])) > 0):
            raise BadCommand("times must be increasing, positive and one per waypoint")
        t = np.concatenate([[0.0], given]) / speed_scale
    return JointTrajectory(joints=joints, times=t, positions=positions)
