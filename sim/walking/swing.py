"""Swing-foot trajectories: min-jerk travel, a lift-apex-land height profile, and slerped sole tilt."""

from __future__ import annotations

import math

import numpy as np

LIFT_FRACTION = 0.15
"""Fraction of the swing at each end during which the foot moves (almost) only vertically [-]."""


def min_jerk(s: float) -> float:
    """Quintic 0→1 with zero velocity and acceleration at both ends, s clipped to [0, 1]."""
    s = min(1.0, max(0.0, s))
    return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)


def rotation_log(r: np.ndarray) -> np.ndarray:
    """Rotation vector (axis * angle) [rad] of a rotation matrix."""
    cos = max(-1.0, min(1.0, (float(np.trace(r)) - 1.0) / 2.0))
    angle = math.acos(cos)
    w = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    if angle < 1e-9:
        return 0.5 * w
    if math.pi - angle < 1e-6:  # half-turn: axis from the symmetric part
        axis = np.sqrt(np.maximum((np.diag(r) + 1.0) / 2.0, 0.0))
        k = int(np.argmax(axis))
        axis = (r[:, k] + np.eye(3)[k]) / (2.0 * axis[k]) if axis[k] > 0 else axis
        return angle * axis / np.linalg.norm(axis)
    return angle / (2.0 * math.sin(angle)) * w


def rotation_exp(w: np.ndarray) -> np.ndarray:
    """Rotation matrix of a rotation vector [rad] (Rodrigues)."""
    angle = float(np.linalg.norm(w))
    if angle < 1e-12:
        return np.eye(3)
    k = np.asarray(w, dtype=float) / angle
    kx = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + math.sin(angle) * kx + (1.0 - math.cos(angle)) * (kx @ kx)


def slerp(r0: np.ndarray, r1: np.ndarray, s: float) -> np.ndarray:
    """Geodesic interpolation between two rotations, s in [0, 1]."""
    return r0 @ rotation_exp(s * rotation_log(r0.T @ r1))


def swing_pose(
    p0: np.ndarray, r0: np.ndarray, p1: np.ndarray, r1: np.ndarray, height: float, s: float
) -> tuple[np.ndarray, np.ndarray]:
    """Sole pose at swing phase s in [0, 1] going from (p0, r0) to (p1, r1) [m].

    Horizontal travel and rotation follow a min-jerk profile between LIFT_FRACTION and
    1 - LIFT_FRACTION; the height rises (min-jerk) to max(z0, z1) + height at mid-swing and
    descends to z1, so the foot lifts before moving and lands vertically.
    """
    s = min(1.0, max(0.0, s))
    travel = min_jerk((s - LIFT_FRACTION) / (1.0 - 2.0 * LIFT_FRACTION))
    position = p0 + travel * (p1 - p0)
    apex = max(float(p0[2]), float(p1[2])) + height
    if s <= 0.5:
        z = float(p0[2]) + (apex - float(p0[2])) * min_jerk(2.0 * s)
    else:
        z = apex + (float(p1[2]) - apex) * min_jerk(2.0 * s - 1.0)
    position = np.array([position[0], position[1], z])
    return position, slerp(r0, r1, travel)
