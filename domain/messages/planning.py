"""Planner requests and answers: footstep plans and arm (IK) motions."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from domain.messages.arrays import frozen_array
from domain.messages.base import message
from domain.messages.geometry import Pose
from domain.messages.robot import StepTarget
from domain.messages.stamp import Stamp


@message("FootstepPlanRequest")
@dataclass(frozen=True)
class FootstepPlanRequest:
    """Plan steps from the current soles to a goal stance: planar poses (x, y, theta) [m, m, rad]
    in the world/odometry frame, a time budget [s], and parameter overrides for this request."""

    stamp: Stamp
    start_left: np.ndarray
    start_right: np.ndarray
    goal: np.ndarray
    time_budget_s: float = 1.0
    params: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        for name in ("start_left", "start_right", "goal"):
            object.__setattr__(self, name, frozen_array(getattr(self, name), np.float64, (3,), f"FootstepPlanRequest.{name}"))


@message("FootstepPlan")
@dataclass(frozen=True)
class FootstepPlan:
    """A footstep plan: status (reached, partial, no_plan), reason, steps with SE(3) sole poses,
    and statistics (t_total, t_perception, t_planning [s], expanded, open, closed counts)."""

    stamp: Stamp
    status: str
    reason: str
    steps: tuple[StepTarget, ...]
    stats: dict[str, float] = field(default_factory=dict)


@message("HeldItemShape")
@dataclass(frozen=True)
class HeldItemShape:
    """An item a hand holds, for the IK's collision checks: the holding arm (left, right), the
    item's name, a cylinder (radius, half height [m]) and its centre pose in the arm's tool frame
    (the cylinder's axis is the pose's z axis) as the grasp measured it."""

    arm: str
    name: str
    radius_m: float
    half_height_m: float
    in_tool: Pose


@message("BoxShape")
@dataclass(frozen=True)
class BoxShape:
    """A static box obstacle for the IK (a table top): its name, centre pose and half extents (3,) [m]."""

    name: str
    pose: Pose
    half_extents: np.ndarray

    def __post_init__(self) -> None:
        object.__setattr__(self, "half_extents", frozen_array(self.half_extents, np.float64, (3,), "BoxShape.half_extents"))


@message("ArmMotionRequest")
@dataclass(frozen=True)
class ArmMotionRequest:
    """Plan an arm motion: `kind` "reach" (to `target`) or a named path ("line", "approach", "pour"), for
    `arm` (left, right), target hand pose in `frame`, parameter overrides (n_collision, n_traj,
    speed, ...; docs/ik.md), the items the hands hold (kept clear of the body and each other) and
    static obstacles (kept clear of the body and the held items)."""

    stamp: Stamp
    arm: str
    kind: str
    target: Pose
    frame: str = "world"
    params: dict[str, Any] = field(default_factory=dict)
    held: tuple[HeldItemShape, ...] = ()
    obstacles: tuple[BoxShape, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "held", tuple(self.held))
        object.__setattr__(self, "obstacles", tuple(self.obstacles))


@message("ArmMotionPlan")
@dataclass(frozen=True)
class ArmMotionPlan:
    """An arm motion: feasible or not (reason, best residual), joint trajectory (names, times [s],
    positions K x N [rad]), residuals [m, rad], minimum link distance [m], iterations, compute
    time [s], predicted quality [-] and duration [s]."""

    stamp: Stamp
    feasible: bool
    reason: str
    names: tuple[str, ...]
    times_s: np.ndarray
    positions: np.ndarray
    residual_m: float
    residual_rad: float
    min_distance_m: float
    iterations: int
    compute_time_s: float
    quality: float = 0.0
    duration_s: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "names", tuple(self.names))
        times = frozen_array(self.times_s, np.float64, (None,), "ArmMotionPlan.times_s")
        object.__setattr__(self, "times_s", times)
        object.__setattr__(self, "positions", frozen_array(self.positions, np.float64, (len(times), len(self.names)),
                                                           "ArmMotionPlan.positions"))
