"""Answers of the IK: one solved pose or a trajectory, feasible or infeasible with a reason."""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

import numpy as np


class Infeasibility(StrEnum):
    """Why an IK answer is infeasible."""

    UNREACHABLE = "unreachable"
    TARGET_IN_COLLISION = "target_in_collision"
    SELF_COLLISION = "self_collision"
    OBSTACLE_COLLISION = "obstacle_collision"
    BALANCE = "balance"
    INVALID_INPUT = "invalid_input"
    UNKNOWN_ARM = "unknown_arm"
    UNKNOWN_FRAME = "unknown_frame"
    TIMEOUT = "timeout"


@dataclass(frozen=True)
class IkResult:
    """Outcome of one waypoint.

    feasible: all tasks met within tolerance and every constraint held.
    reason / message: None and "" when feasible, else why not (message is for people).
    q: best full configuration found (free flyer + joints, full-model order) [m, rad]; q_init
        for answers given before iterating, all NaN when q_init itself was malformed.
    position_error_m / rotation_error_rad: hand residual at q [m], [rad].
    feet_error_m: largest sole displacement at q (translation [m] or rotation [rad]).
    com_margin_m: distance of the CoM inside the support polygon, negative outside [m].
    min_distance_m: smallest distance among the considered pairs at q (inf if none) [m].
    closest_pair: geometry names of that pair ("", "") if none.
    iterations: Newton-Raphson iterations spent [-].
    compute_time_s: wall-clock time of the call [s].
    min_obstacle_distance_m / closest_obstacle: smallest robot-obstacle distance computed at q
        (inf if no obstacle, or none near) and the (robot geometry, obstacle) names [m].
    min_held_distance_m / closest_held: smallest distance of a held item to the body or the other
        item at q (inf if nothing is held, or nothing near) and the pair's names [m].
    """

    feasible: bool
    reason: Infeasibility | None
    message: str
    q: np.ndarray
    position_error_m: float
    rotation_error_rad: float
    feet_error_m: float
    com_margin_m: float
    min_distance_m: float
    closest_pair: tuple[str, str]
    iterations: int
    compute_time_s: float
    min_obstacle_distance_m: float = float("inf")
    closest_obstacle: tuple[str, str] = ("", "")
    min_held_distance_m: float = float("inf")
    closest_held: tuple[str, str] = ("", "")


@dataclass(frozen=True)
class TrajectoryResult:
    """Outcome of a trajectory: one IkResult per waypoint that was attempted.

    targets: the waypoint poses as (N, 4, 4) homogeneous matrices [m].
    waypoints: per-waypoint results; stops at the first infeasible waypoint.
    q_trajectory: (n_solved, nq) full configurations of the waypoints solved so far [m, rad].
    segment_clearance_m: per solved waypoint, the smallest distance (considered pairs and
        obstacles) at `segment_checks` joint-space interpolations between the previous
        configuration (q_init for the first) and it [m]; a negative one (penetration) makes the
        trajectory infeasible. Coarser N_traj means larger unchecked gaps (thesis 7.2.1).
    """

    feasible: bool
    reason: Infeasibility | None
    message: str
    targets: np.ndarray
    waypoints: tuple[IkResult, ...]
    q_trajectory: np.ndarray
    compute_time_s: float
    segment_clearance_m: tuple[float, ...] = ()

    @property
    def iterations(self) -> int:
        """Iterations summed over all waypoints [-]."""
        return sum(w.iterations for w in self.waypoints)

    @property
    def min_distance_m(self) -> float:
        """Smallest considered pair distance over the waypoints [m]."""
        return min((w.min_distance_m for w in self.waypoints), default=float("inf"))

    @property
    def max_position_error_m(self) -> float:
        """Largest hand position residual over the waypoints [m]."""
        return max((w.position_error_m for w in self.waypoints), default=float("inf"))
