"""Motion-planning quality q_M from the number of collision pairs and trajectory waypoints (thesis eq. 7.1)."""

from __future__ import annotations

from domain.motion_quality.errors import MotionQualityInputError


def planning_quality(
    n_collision: int, n_traj: int, n_collision_max: int, n_traj_min: int, n_traj_max: int
) -> float:
    """q_M = (N_collision / N_collision,max) * (N_traj - N_traj,min) / (N_traj,max - N_traj,min), clipped to [0, 1].

    N_collision,min = 0 (thesis). As the thesis notes, q_M = 0 at N_traj = N_traj,min for any
    N_collision; that is kept as printed.
    """
    if n_collision_max <= 0:
        raise MotionQualityInputError(f"n_collision_max must be > 0, got {n_collision_max}")
    if n_traj_max <= n_traj_min:
        raise MotionQualityInputError(f"n_traj_max ({n_traj_max}) must exceed n_traj_min ({n_traj_min})")
    if n_collision < 0 or n_traj < 0:
        raise MotionQualityInputError(f"counts must be >= 0, got n_collision={n_collision}, n_traj={n_traj}")
    c = min(n_collision, n_collision_max) / n_collision_max
    t = (min(max(n_traj, n_traj_min), n_traj_max) - n_traj_min) / (n_traj_max - n_traj_min)
    return float(c * t)
