"""Points given in the robot's heading: forward and to the left of its base on the ground [m]."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from domain.execution.errors import ExecutionError


def heading_axes(orientation_xyzw: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The base's forward and left unit directions on the ground (x, y) from its orientation
    quaternion (x, y, z, w)."""
    quat = np.asarray(orientation_xyzw, dtype=float)
    if quat.shape != (4,) or not np.all(np.isfinite(quat)) or np.linalg.norm(quat) < 1e-9:
        raise ExecutionError(f"orientation must be a finite quaternion (x, y, z, w), got {orientation_xyzw!r}")
    forward = Rotation.from_quat(quat).as_matrix()[:2, 0]
    norm = float(np.linalg.norm(forward))
    if norm < 1e-6:
        raise ExecutionError("the base points straight up or down: no heading on the ground")
    forward = forward / norm
    return forward, np.array([-forward[1], forward[0]])


def in_heading(base_xy: np.ndarray, orientation_xyzw: np.ndarray, forward_m: float, left_m: float) -> np.ndarray:
    """The ground point (x, y) [m] `forward_m` ahead of and `left_m` to the left of the base."""
    forward, left = heading_axes(orientation_xyzw)
    return np.asarray(base_xy, dtype=float)[:2] + forward_m * forward + left_m * left
