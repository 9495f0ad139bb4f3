"""Footstep lists for common motions (straight, turn in place, side-step, stairs), from the feet's poses.

These are what an operator (or `hyoka` by hand) would ask for; the footstep planner makes the
general case. Every list ends with the feet side by side again.
"""

from __future__ import annotations

import math

import numpy as np

from sim.errors import BadCommand
from sim.walking.footstep import Footstep, rotation_rpy

HALF_WIDTH_M = 0.085
"""Half the lateral distance between the feet [m] (TALOS' hip width)."""


def _place(x: float, y: float, yaw: float, side: str, z: float = 0.0) -> Footstep:
    lateral = HALF_WIDTH_M if side == "left" else -HALF_WIDTH_M
    return Footstep.flat(side, x - math.sin(yaw) * lateral, y + math.cos(yaw) * lateral, yaw, z)


def straight(distance_m: float, step_m: float = 0.2, start: tuple[float, float, float] = (0.0, 0.0, 0.0),
             first: str = "right") -> list[Footstep]:
    """Walk `distance_m` [m] forward (negative: backward) from the feet midpoint `start` (x, y,
    yaw); consecutive footsteps are at most `step_m` [m] apart along the walk (each foot moves
    twice that per swing), and the last step closes the feet side by side."""
    if step_m <= 0.0:
        raise BadCommand(f"step length must be > 0 m, got {step_m}")
    x0, y0, yaw = start
    n = max(1, math.ceil(abs(distance_m) / step_m - 1e-9))
    step = distance_m / n
    c, s = math.cos(yaw), math.sin(yaw)
    steps = []
    side = first
    for i in range(1, n + 2):
        d = min(i, n) * step
        steps.append(_place(x0 + c * d, y0 + s * d, yaw, side))
        side = "left" if side == "right" else "right"
    return steps


def turn(angle_rad: float, max_step_rad: float = 0.25, start: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> list[Footstep]:
    """Turn in place by `angle_rad` [rad] about the feet midpoint, at most max_step_rad per step pair."""
    x0, y0, yaw0 = start
    n = max(1, math.ceil(abs(angle_rad) / max_step_rad))
    lead, follow = ("left", "right") if angle_rad > 0 else ("right", "left")
    steps = []
    for i in range(1, n + 1):
        yaw = yaw0 + angle_rad * i / n
        steps.append(_place(x0, y0, yaw, lead))
        steps.append(_place(x0, y0, yaw, follow))
    return steps


def side_step(distance_m: float, max_step_m: float = 0.08, start: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> list[Footstep]:
    """Step sideways `distance_m` [m] (positive: to the left) in steps of at most max_step_m."""
    x0, y0, yaw = start
    n = max(1, math.ceil(abs(distance_m) / max_step_m))
    lead, follow = ("left", "right") if distance_m > 0 else ("right", "left")
    c, s = math.cos(yaw), math.sin(yaw)
    steps = []
    for i in range(1, n + 1):
        d = distance_m * i / n
        steps.append(_place(x0 - s * d, y0 + c * d, yaw, lead))
        steps.append(_place(x0 - s * d, y0 + c * d, yaw, follow))
    return steps


def on_terrain(steps: list[Footstep], height_at, swing_height_m: float | None = None,
               edges: bool = False) -> list[Footstep]:
    """The same steps set onto a terrain: `height_at(x, y)` [m] gives the ground height. Each sole
    gets the tilt of the plane through the ground under its corners, raised so that no part of
    the sole centre line is below the ground. With `edges` (stairs), a sole straddling a height
    jump (more than 1 cm between ground samples 1 cm apart) is kept level on the highest ground."""
    out = []
    for st in steps:
        p, r = st.position, st.rotation
        offsets = [(dx, dy) for dx in (-0.1, 0.1) for dy in (-0.06, 0.06)]
        corners = [p + r @ np.array([dx, dy, 0.0]) for dx, dy in offsets]
        zs = np.array([height_at(c[0], c[1]) for c in corners])
        yaw = math.atan2(r[1, 0], r[0, 0])
        if edges and _straddles_edge(p, r, height_at):
            z = max(float(zs.max()), height_at(p[0], p[1]))
            rot = np.eye(3)
        else:
            slope_x = ((zs[2] + zs[3]) - (zs[0] + zs[1])) / (2 * 0.2)
            slope_y = ((zs[1] + zs[3]) - (zs[0] + zs[2])) / (2 * 0.12)
            z = float(zs.mean())
            for dx in (-0.1, -0.05, 0.0, 0.05, 0.1):  # convex ground under the sole: lift the plane
                q = p + r @ np.array([dx, 0.0, 0.0])
                z = max(z, height_at(q[0], q[1]) - slope_x * dx)
            rot = rotation_rpy(math.atan(slope_y), -math.atan(slope_x), 0.0)
        out.append(Footstep(st.side, np.array([p[0], p[1], z]), rotation_rpy(0.0, 0.0, yaw) @ rot,
                            swing_height_m if swing_height_m is not None else st.swing_height_m, st.duration_s))
    return out


def _straddles_edge(p: np.ndarray, r: np.ndarray, height_at) -> bool:
    """True if the ground under the sole has a step: 1 cm apart samples differing by > 1 cm."""
    for dy in (-0.06, 0.0, 0.06):
        line = [p + r @ np.array([dx, dy, 0.0]) for dx in np.arange(-0.11, 0.111, 0.01)]
        z = np.array([height_at(q[0], q[1]) for q in line])
        if np.abs(np.diff(z)).max() > 0.01:
            return True
    return False
