"""Where the robot stands to work at a support: in front of the middle of the support's side
nearest to it, facing the support (a footstep plan's goal for `walk_to`)."""

from __future__ import annotations

import math

import numpy as np

from domain.execution.errors import ExecutionError
from domain.grounding.world import SupportSurface


def stand_pose(support: SupportSurface, robot_xy: np.ndarray, standoff_m: float) -> np.ndarray:
    """The planar base pose (x [m], y [m], yaw [rad]) `standoff_m` [m] out from the middle of the
    side of `support`'s outline nearest to `robot_xy` [m], facing the support."""
    if not (math.isfinite(standoff_m) and standoff_m > 0):
        raise ExecutionError(f"standoff_m must be a finite distance > 0, got {standoff_m}")
    xy = np.asarray(robot_xy, dtype=float)
    if xy.shape[0] < 2 or not np.all(np.isfinite(xy[:2])):
        raise ExecutionError(f"robot_xy must hold 2 finite numbers, got {robot_xy!r}")
    (cx, cy), (hx, hy) = support.center, support.half_extents
    # the side whose outward half-plane the robot is furthest into (scaled by the half extents,
    # so a robot at a corner picks the side it faces more)
    sides = {(1.0, 0.0): (xy[0] - cx) / hx, (-1.0, 0.0): (cx - xy[0]) / hx,
             (0.0, 1.0): (xy[1] - cy) / hy, (0.0, -1.0): (cy - xy[1]) / hy}
    nx, ny = max(sides, key=lambda n: sides[n])
    x = cx + nx * (hx + standoff_m)
    y = cy + ny * (hy + standoff_m)
    return np.array([x, y, math.atan2(-ny, -nx)])


def arrived(base: np.ndarray, goal: np.ndarray, tolerance_m: float, tolerance_rad: float) -> bool:
    """The planar base pose (x, y, yaw) is within the tolerances [m], [rad] of the goal pose."""
    b, g = np.asarray(base, dtype=float), np.asarray(goal, dtype=float)
    turn = (float(b[2]) - float(g[2]) + math.pi) % (2 * math.pi) - math.pi
    return bool(np.hypot(*(b[:2] - g[:2])) <= tolerance_m and abs(turn) <= tolerance_rad)
