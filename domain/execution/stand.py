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


def stance_soles(goal: np.ndarray, width_m: float, sole_z_m: float = 0.0) -> dict[str, np.ndarray]:
    """Both soles' poses (4 x 4 [m]) standing side by side `width_m` [m] apart (centre to centre)
    at the planar pose `goal` (x, y, yaw), their soles at height `sole_z_m` [m]: the stance a walk
    to a stand pose ends in."""
    g = np.asarray(goal, dtype=float)
    if g.shape[0] < 3 or not np.all(np.isfinite(g[:3])):
        raise ExecutionError(f"goal must hold 3 finite numbers (x, y, yaw), got {goal!r}")
    if not (math.isfinite(width_m) and width_m > 0) or not math.isfinite(sole_z_m):
        raise ExecutionError(f"width_m must be > 0 and sole_z_m finite, got {width_m}, {sole_z_m}")
    c, s = math.cos(float(g[2])), math.sin(float(g[2]))
    out = {}
    for side, sign in (("left", 1.0), ("right", -1.0)):
        pose = np.eye(4)
        pose[:3, :3] = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        pose[:3, 3] = [g[0] - s * sign * width_m / 2, g[1] + c * sign * width_m / 2, sole_z_m]
        out[side] = pose
    return out


def levelled(sole: np.ndarray, floor_z_m: float, max_tilt_rad: float, max_step_m: float) -> np.ndarray:
    """A planned sole pose (4 x 4 [m]) put level at `floor_z_m` [m], keeping its x, y and yaw, when
    it is within `max_tilt_rad` [rad] of level and `max_step_m` [m] of that height (the heightmap's
    plane fit on a flat floor: a few mm and a fraction of a degree of noise); else unchanged."""
    pose = np.asarray(sole, dtype=float)
    if pose.shape != (4, 4) or not np.all(np.isfinite(pose)):
        raise ExecutionError("sole must be a finite 4 x 4 pose")
    tilt = math.acos(max(-1.0, min(1.0, float(pose[2, 2]))))
    if tilt > max_tilt_rad or abs(float(pose[2, 3]) - floor_z_m) > max_step_m:
        return pose.copy()
    yaw = math.atan2(float(pose[1, 0]), float(pose[0, 0]))
    out = np.eye(4)
    out[:3, :3] = np.array([[math.cos(yaw), -math.sin(yaw), 0.0], [math.sin(yaw), math.cos(yaw), 0.0], [0.0, 0.0, 1.0]])
    out[:3, 3] = [pose[0, 3], pose[1, 3], floor_z_m]
    return out


def feet_pose(soles: dict[str, np.ndarray]) -> np.ndarray:
    """The planar pose (x [m], y [m], yaw [rad]) of a stance: the soles' midpoint and mean heading,
    from planar sole poses (x, y, yaw) keyed "left" and "right"."""
    left, right = (np.asarray(soles[side], dtype=float) for side in ("left", "right"))
    yaw = math.atan2(math.sin(left[2]) + math.sin(right[2]), math.cos(left[2]) + math.cos(right[2]))
    return np.array([(left[0] + right[0]) / 2.0, (left[1] + right[1]) / 2.0, yaw])


def squared_up(soles: dict[str, np.ndarray], width_m: float, sole_z_m: float,
               stagger_m: float) -> tuple[str, np.ndarray, float] | None:
    """For a staggered stance (planar sole poses keyed "left"/"right"; one foot more than
    `stagger_m` [m] ahead of the other along the front foot's heading): the rear side, the pose
    (4 x 4 [m]) that puts the rear foot beside the front one `width_m` [m] apart at `sole_z_m`, and
    how far ahead the front foot was [m]. None when the feet are side by side already."""
    heading = feet_pose(soles)[2]
    forward = np.array([math.cos(heading), math.sin(heading)])
    front = max(("left", "right"), key=lambda side: float(np.asarray(soles[side], dtype=float)[:2] @ forward))
    rear = "left" if front == "right" else "right"
    f, r = np.asarray(soles[front], dtype=float), np.asarray(soles[rear], dtype=float)
    ahead = float((f[:2] - r[:2]) @ np.array([math.cos(f[2]), math.sin(f[2])]))
    if abs(ahead) <= stagger_m:
        return None
    to_rear_side = np.array([-math.sin(f[2]), math.cos(f[2])]) * (1.0 if rear == "left" else -1.0)
    centre = f[:2] + (width_m / 2.0) * to_rear_side
    return rear, stance_soles(np.array([centre[0], centre[1], f[2]]), width_m, sole_z_m)[rear], ahead


def stance_steps(soles: dict[str, np.ndarray], goal: np.ndarray, width_m: float, sole_z_m: float,
                 tolerance_m: float, tolerance_rad: float) -> list[tuple[str, np.ndarray]]:
    """The steps (side, sole pose 4 x 4 [m]) that put feet standing at planar sole poses `soles`
    into the stand stance at `goal` (`stance_soles`), the foot further off first; none when the
    feet's pose (`feet_pose`) is within the tolerances [m], [rad] of the goal already."""
    if arrived(feet_pose(soles), goal, tolerance_m, tolerance_rad):
        return []
    stance = stance_soles(goal, width_m, sole_z_m)
    far = {side: float(np.hypot(*(stance[side][:2, 3] - np.asarray(soles[side], dtype=float)[:2]))) for side in stance}
    return [(side, stance[side]) for side in sorted(stance, key=lambda side: -far[side])]
