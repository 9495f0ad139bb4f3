"""Batched roll-pitch-yaw (Z-Y-X) rotations: Euler angles to matrices and back, angle wrapping."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


def wrap_angle(a: NDArray[np.floating]) -> NDArray[np.floating]:
    """Wrap angles [rad] to [-pi, pi)."""
    return (a + np.pi) % (2.0 * np.pi) - np.pi


def euler_to_matrix(rpy: NDArray[np.floating]) -> FloatArray:
    """Rotation matrices R = Rz(yaw) Ry(pitch) Rx(roll) for rpy of shape (..., 3) [rad] -> (..., 3, 3)."""
    rpy = np.asarray(rpy, dtype=np.float64)
    cr, cp, cy = np.cos(rpy[..., 0]), np.cos(rpy[..., 1]), np.cos(rpy[..., 2])
    sr, sp, sy = np.sin(rpy[..., 0]), np.sin(rpy[..., 1]), np.sin(rpy[..., 2])
    r = np.empty((*rpy.shape[:-1], 3, 3))
    r[..., 0, 0] = cy * cp
    r[..., 0, 1] = cy * sp * sr - sy * cr
    r[..., 0, 2] = cy * sp * cr + sy * sr
    r[..., 1, 0] = sy * cp
    r[..., 1, 1] = sy * sp * sr + cy * cr
    r[..., 1, 2] = sy * sp * cr - cy * sr
    r[..., 2, 0] = -sp
    r[..., 2, 1] = cp * sr
    r[..., 2, 2] = cp * cr
    return r


def matrix_to_euler(r: NDArray[np.floating]) -> FloatArray:
    """Roll, pitch, yaw [rad] of rotation matrices (..., 3, 3), inverse of `euler_to_matrix`."""
    r = np.asarray(r, dtype=np.float64)
    pitch = -np.arcsin(np.clip(r[..., 2, 0], -1.0, 1.0))
    roll = np.arctan2(r[..., 2, 1], r[..., 2, 2])
    yaw = np.arctan2(r[..., 1, 0], r[..., 0, 0])
    return np.stack([roll, pitch, yaw], axis=-1)


def pose_to_matrix(state: NDArray[np.floating]) -> FloatArray:
    """Homogeneous 4x4 transforms of states (..., 6) = (x, y, z [m], roll, pitch, yaw [rad])."""
    state = np.asarray(state, dtype=np.float64)
    t = np.zeros((*state.shape[:-1], 4, 4))
    t[..., :3, :3] = euler_to_matrix(state[..., 3:6])
    t[..., :3, 3] = state[..., :3]
    t[..., 3, 3] = 1.0
    return t


def matrix_to_pose(t: NDArray[np.floating]) -> FloatArray:
    """States (..., 6) of homogeneous transforms (..., 4, 4), inverse of `pose_to_matrix`."""
    t = np.asarray(t, dtype=np.float64)
    return np.concatenate([t[..., :3, 3], matrix_to_euler(t[..., :3, :3])], axis=-1)


def rotation_angle_between(r_a: NDArray[np.floating], r_b: NDArray[np.floating]) -> FloatArray:
    """Geodesic angle [rad] between rotation matrices (..., 3, 3)."""
    rel = np.einsum("...ji,...jk->...ik", r_a, r_b)
    c = (np.trace(rel, axis1=-2, axis2=-1) - 1.0) / 2.0
    return np.arccos(np.clip(c, -1.0, 1.0))
