"""A smooth joint reference through waypoints: a monotone cubic, at rest only at both ends.

Waypoints planned along a path (the IK's motions: ten waypoints ~0.13 s apart) are passed
through, not stopped at. Easing every segment from rest to rest moved the arms in pulses at
~7.5 Hz; the lightly damped arm servos rang at each stop, the hand kept still beside the turning
torso shook by ~1 cm, and a held bottle slid out of the fingers during the pour's cup move
(tests/scenario/test_sim_tea_motions.py, the spots 4 cm nearer the body).

Each joint's velocity at an inner waypoint is the smaller of its two neighbouring segment
slopes when they have the same sign, else zero (the "minmod" choice of a monotone cubic Hermite
spline): no joint overshoots a waypoint's value, and none moves faster than 1.5 times a segment's
mean speed (an eased segment from rest to rest peaks at 1.5 or 1.875 times it).
"""

from __future__ import annotations

import numpy as np


def knot_velocities(times: np.ndarray, positions: np.ndarray) -> np.ndarray:
    """Velocities (K, n) [rad/s] at the K waypoints `positions` (K, n) [rad] reached at `times`
    (K,) [s] (strictly increasing): zero at the first and the last."""
    t = np.asarray(times, dtype=float)
    q = np.asarray(positions, dtype=float)
    v = np.zeros_like(q)
    if len(t) < 3:
        return v
    slopes = np.diff(q, axis=0) / np.diff(t)[:, None]
    before, after = slopes[:-1], slopes[1:]
    same = before * after > 0.0
    v[1:-1] = np.where(same, np.sign(before) * np.minimum(np.abs(before), np.abs(after)), 0.0)
    return v


def hermite(s: float, q0: np.ndarray, q1: np.ndarray, v0: np.ndarray, v1: np.ndarray,
            duration_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Position and velocity of the cubic from (q0, v0) to (q1, v1) over `duration_s` [s] at the
    fraction `s` in [0, 1] of it."""
    s2, s3 = s * s, s * s * s
    h00, h10, h01, h11 = 2 * s3 - 3 * s2 + 1, s3 - 2 * s2 + s, -2 * s3 + 3 * s2, s3 - s2
    d00, d10, d01, d11 = 6 * s2 - 6 * s, 3 * s2 - 4 * s + 1, -6 * s2 + 6 * s, 3 * s2 - 2 * s
    h = duration_s
    q = h00 * q0 + h10 * h * v0 + h01 * q1 + h11 * h * v1
    dq = (d00 * q0 + d01 * q1) / h + d10 * v0 + d11 * v1
    return q, dq
