"""Joint-trajectory commands: validation and a per-joint cubic reference player (through the
waypoints, at rest at the first and the last: sim/control/waypoints.py)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from sim.control.waypoints import hermite, knot_velocities
from sim.errors import BadCommand, UnknownName


@dataclass(frozen=True)
class JointTrajectory:
    """A validated trajectory: joint names, waypoint times [s] relative to when it is commanded
    (strictly increasing, > 0) and positions [rad] of shape (len(times), len(joints))."""

    joints: tuple[str, ...]
    times: np.ndarray
    positions: np.ndarray


def validate_trajectory(
    joints: Sequence[str],
    times: Sequence[float],
    positions: Sequence[Sequence[float]] | np.ndarray,
    known: Sequence[str],
    lower: np.ndarray,
    upper: np.ndarray,
) -> JointTrajectory:
    """Check a trajectory against the robot; raises UnknownName or BadCommand naming the fault."""
    joints = tuple(joints)
    if not joints:
        raise BadCommand("trajectory names no joints")
    if len(set(joints)) != len(joints):
        raise BadCommand(
            f"trajectory names a joint twice: {sorted(j for j in set(joints) if joints.count(j) > 1)}"
        )
    index = {name: i for i, name in enumerate(known)}
    for name in joints:
        if name not in index:
            raise UnknownName(f"unknown joint {name!r} in trajectory")
    t = np.asarray(times, dtype=float).reshape(-1)
    if t.size == 0:
        raise BadCommand("trajectory has no waypoints")
    try:
        p = np.asarray(positions, dtype=float)
    except (TypeError, ValueError) as exc:
        raise BadCommand(f"trajectory positions are not a numeric array: {exc}") from None
    if p.shape != (t.size, len(joints)):
        raise BadCommand(
            f"trajectory positions have shape {p.shape}, expected {(t.size, len(joints))} (times x joints)"
        )
    if not np.all(np.isfinite(t)):
        raise BadCommand("trajectory times contain NaN or infinity")
    if t[0] <= 0.0:
        raise BadCommand(f"trajectory first time {t[0]} s must be > 0 (times are relative to now)")
    if np.any(np.diff(t) <= 0.0):
        k = int(np.argmax(np.diff(t) <= 0.0))
        raise BadCommand(
            f"trajectory times must increase strictly: t[{k}]={t[k]} s, t[{k + 1}]={t[k + 1]} s"
        )
    for c, name in enumerate(joints):
        col = p[:, c]
        if not np.all(np.isfinite(col)):
            raise BadCommand(f"trajectory position of {name!r} contains NaN or infinity")
        lo, hi = lower[index[name]], upper[index[name]]
        bad = (col < lo - 1e-9) | (col > hi + 1e-9)
        if np.any(bad):
            v = float(col[np.argmax(bad)])
            raise BadCommand(
                f"trajectory position {v:.4f} rad of {name!r} is outside its limits [{lo:.4f}, {hi:.4f}] rad"
            )
    return JointTrajectory(joints=joints, times=t, positions=p)


@dataclass
class _Segment:
    """One joint from q0 [rad] at t0 [s] to q1 at t1, with velocities v0, v1 [rad/s] there."""

    t0: float
    t1: float
    q0: float
    q1: float
    v0: float = 0.0
    v1: float = 0.0


class ReferencePlayer:
    """The posture reference of every actuated joint: holds a value or plays commanded segments.

    A new trajectory for some joints replaces their pending segments from now on, starting from
    where their reference is now; other joints keep their own trajectories.
    """

    def __init__(self, initial: np.ndarray) -> None:
        self._hold = np.array(initial, dtype=float)
        self._segments: list[list[_Segment]] = [[] for _ in range(len(initial))]
        self._idle_after = -math.inf
        """From this time on every joint holds its last value (then `sample` is a copy)."""

    def command(self, now: float, columns: Sequence[int], traj: JointTrajectory) -> None:
        """Start `traj` (already validated) at time `now` [s] on the given joint columns."""
        q_now, _ = self.sample(now)
        times = np.concatenate([[now], now + np.asarray(traj.times, dtype=float)])
        q = np.vstack([q_now[list(columns)], traj.positions])
        v = knot_velocities(times, q)
        for c, col in enumerate(columns):
            segs = [_Segment(float(times[k]), float(times[k + 1]), float(q[k, c]), float(q[k + 1, c]), float(v[k, c]),
                             float(v[k + 1, c])) for k in range(len(times) - 1)]
            self._hold[col] = q_now[col]
            self._segments[col] = segs
        self._settle()

    def hold(self, now: float, columns: Sequence[int] | None = None) -> None:
        """Stop the given joints (all if None) where their reference is now."""
        q_now, _ = self.sample(now)
        for col in range(len(self._hold)) if columns is None else columns:
            self._hold[col] = q_now[col]
            self._segments[col] = []
        self._settle()

    def set(self, col: int, value: float) -> None:
        """Jump one joint's reference to `value` [rad] and hold it there."""
        self._hold[col] = value
        self._segments[col] = []
        self._settle()

    def _settle(self) -> None:
        """Recompute when the last segment ends; past it, hold every joint at its final value."""
        self._idle_after = self.end_time()

    def active(self, now: float) -> np.ndarray:
        """Mask of joints whose trajectory has not ended at `now`."""
        return np.array([bool(s) and s[-1].t1 > now for s in self._segments])

    def end_time(self) -> float:
        """When the last pending segment ends [s] (-inf if none)."""
        ends = [s[-1].t1 for s in self._segments if s]
        return max(ends) if ends else -math.inf

    def sample(self, now: float) -> tuple[np.ndarray, np.ndarray]:
        """Reference position [rad] and velocity [rad/s] of every joint at `now` [s]."""
        if self._idle_after <= now:
            if any(self._segments):  # every trajectory has ended: fold them into the hold values
                for col, segs in enumerate(self._segments):
                    if segs:
                        self._hold[col] = segs[-1].q1
                        self._segments[col] = []
            return self._hold.copy(), np.zeros_like(self._hold)
        q = self._hold.copy()
        dq = np.zeros_like(q)
        for col, segs in enumerate(self._segments):
            if not segs:
                continue
            if now >= segs[-1].t1:
                q[col] = segs[-1].q1
                continue
            for seg in segs:
                if now < seg.t1:
                    s = max(0.0, (now - seg.t0) / (seg.t1 - seg.t0))
                    value, rate = hermite(s, np.float64(seg.q0), np.float64(seg.q1), np.float64(seg.v0),
                                          np.float64(seg.v1), seg.t1 - seg.t0)
                    q[col], dq[col] = float(value), float(rate)
                    break
        return q, dq
