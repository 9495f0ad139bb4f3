"""The stepCostDistance heuristic (thesis eq. 4.5-4.9): turn toward the goal, walk, turn to the goal heading."""

from __future__ import annotations

import numpy as np


def step_cost_distance(
    x: np.ndarray, y: np.ndarray, theta: np.ndarray, goal: tuple[float, float, float],
    l_max: float, theta_max: float, w_s: float = 1.0, w_r: float = 1.0, near: float = 1e-6,
) -> np.ndarray:
    """Estimated steps [-] from stance poses (x, y [m], theta [rad], arrays) to the goal (x, y, theta).

    chi = w_s |p - p_g| / l_max + w_r (|dtheta_1| + |dtheta_2|) / theta_max, with dtheta_1 the angle
    between the heading and the direction d to the goal and dtheta_2 between the goal heading and d.
    Closer than one stride l_max the turn blends linearly into the plain heading difference
    (a deviation from the thesis: a sidestep needs no turn, and eq. 4.7-4.8 jump near the goal).
    """
    gx, gy, gth = goal
    dx = gx - np.asarray(x, dtype=float)
    dy = gy - np.asarray(y, dtype=float)
    dl = np.hypot(dx, dy)
    safe = np.where(dl > near, dl, 1.0)
    ux, uy = dx / safe, dy / safe
    c, s = np.cos(theta), np.sin(theta)
    t1 = np.arccos(np.clip(c * ux + s * uy, -1.0, 1.0))
    t2 = np.arccos(np.clip(np.cos(gth) * ux + np.sin(gth) * uy, -1.0, 1.0))
    plain = np.abs((np.asarray(theta, dtype=float) - gth + np.pi) % (2 * np.pi) - np.pi)
    alpha = np.where(dl > near, np.minimum(1.0, dl / l_max), 0.0)
    turn = alpha * (t1 + t2) + (1.0 - alpha) * plain
    return w_s * dl / l_max + w_r * turn / theta_max
