"""Values in and out of the planner: plan request, footsteps with SE(3) sole poses, statistics, result."""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping
from dataclasses import asdict, dataclass, field
from enum import StrEnum

import numpy as np

from domain.footstep.errors import InvalidRequest
from domain.footstep.geometry import Side
from domain.footstep.params import PlannerParams


@dataclass(frozen=True)
class Pose2D:
    """A planar pose: x, y [m] and heading theta [rad] in the planning frame."""

    x: float
    y: float
    theta: float

    def __post_init__(self) -> None:
        for name in ("x", "y", "theta"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, numbers.Real) or not math.isfinite(v):
                raise InvalidRequest(f"Pose2D.{name} must be a finite number, got {v!r}")

    def as_tuple(self) -> tuple[float, float, float]:
        """(x, y, theta) [m, m, rad]."""
        return (float(self.x), float(self.y), float(self.theta))

    def foot(self, side: Side, width: float) -> Pose2D:
        """Where the `side` foot stands when this is the stance centre with feet `width` [m] apart."""
        c, s = math.cos(self.theta), math.sin(self.theta)
        o = int(side) * width / 2
        return Pose2D(self.x - s * o, self.y + c * o, self.theta)


@dataclass(frozen=True)
class PlanRequest:
    """Ask for footsteps from the current feet to a goal stance centre.

    start_left, start_right: the 2-D poses of the soles now. goal: the stance centre (mid-point of the
    soles) and heading wanted at the end. first_swing: which foot moves first (None: let the search choose).
    start_z [m]: sole height used when the cloud does not cover the start feet (None: they must be seen).
    params: planner parameters (time budget included).
    """

    start_left: Pose2D
    start_right: Pose2D
    goal: Pose2D
    params: PlannerParams = field(default_factory=PlannerParams)
    first_swing: Side | None = None
    start_z: float | None = None

    def __post_init__(self) -> None:
        for name in ("start_left", "start_right", "goal"):
            if not isinstance(getattr(self, name), Pose2D):
                raise InvalidRequest(f"PlanRequest.{name} must be a Pose2D, got {type(getattr(self, name))}")
        if not isinstance(self.params, PlannerParams):
            raise InvalidRequest(f"PlanRequest.params must be PlannerParams, got {type(self.params)}")
        if self.first_swing is not None and not isinstance(self.first_swing, Side):
            try:
                object.__setattr__(self, "first_swing", Side(self.first_swing))
            except ValueError:
                raise InvalidRequest(f"PlanRequest.first_swing must be a Side, got {self.first_swing!r}") from None
        if self.start_z is not None and not math.isfinite(self.start_z):
            raise InvalidRequest(f"PlanRequest.start_z must be finite, got {self.start_z}")

    @staticmethod
    def from_dict(d: Mapping[str, object], base: PlannerParams | None = None) -> PlanRequest:
        """A request from plain values (as decoded from the bus): start_left, start_right, goal as
        [x, y, theta]; optional first_swing "left"/"right", start_z [m], and params (changes applied
        to `base` with PlannerParams.updated). Missing or malformed fields raise InvalidRequest."""
        if not isinstance(d, Mapping):
            raise InvalidRequest(f"plan request must be a mapping, got {type(d).__name__}")
        unknown = sorted(set(d) - {"start_left", "start_right", "goal", "first_swing", "start_z", "params"})
        if unknown:
            raise InvalidRequest(f"plan request has unknown field(s) {unknown}")

        def pose(name: str) -> Pose2D:
            v = d.get(name)
            if not isinstance(v, list | tuple | np.ndarray) or len(v) != 3:
                raise InvalidRequest(f"plan request field {name} must be [x, y, theta], got {v!r}")
            return Pose2D(*v)

        side = d.get("first_swing")
        if side is not None:
            if side not in ("left", "right"):
                raise InvalidRequest(f"plan request first_swing must be 'left', 'right' or None, got {side!r}")
            side = Side.LEFT if side == "left" else Side.RIGHT
        z = d.get("start_z")
        if z is not None and (isinstance(z, bool) or not isinstance(z, numbers.Real)):
            raise InvalidRequest(f"plan request start_z must be a number, got {z!r}")
        changes = d.get("params") or {}
        if not isinstance(changes, Mapping):
            raise InvalidRequest(f"plan request params must be a mapping, got {changes!r}")
        params = (base or PlannerParams()).updated(changes)
        return PlanRequest(pose("start_left"), pose("start_right"), pose("goal"), params, side,
                           None if z is None else float(z))

    @staticmethod
    def standing(start: Pose2D, goal: Pose2D, params: PlannerParams | None = None, **kw: object) -> PlanRequest:
        """A request from feet standing side by side (nominal width) around the stance centre `start`."""
        p = params or PlannerParams()
        w = p.successors.nominal_width
        return PlanRequest(start.foot(Side.LEFT, w), start.foot(Side.RIGHT, w), goal, p, **kw)  # type: ignore[arg-type]


@dataclass(frozen=True)
class Footstep:
    """One step of a plan: which foot, its planar pose, and the SE(3) pose of its sole [4x4, m] on the surface."""

    side: Side
    x: float
    y: float
    theta: float
    pose: np.ndarray

    @property
    def position(self) -> np.ndarray:
        """Sole centre [m]."""
        return self.pose[:3, 3]

    @property
    def normal(self) -> np.ndarray:
        """Unit normal of the surface under the sole [-]."""
        return self.pose[:3, 2]

    def as_dict(self) -> dict[str, object]:
        """Plain values: side "left"/"right", x, y, theta, pose as a 4x4 nested list."""
        return {"side": self.side.name.lower(), "x": self.x, "y": self.y, "theta": self.theta,
                "pose": self.pose.tolist()}


class PlanStatus(StrEnum):
    """REACHED: the goal is reached within tolerance. PARTIAL: the budget ran out, steps lead to the
    expanded node nearest the goal. NO_PLAN: nothing to walk (see `reason`)."""

    REACHED = "reached"
    PARTIAL = "partial"
    NO_PLAN = "no_plan"


@dataclass(frozen=True)
class PlanStats:
    """What the search cost: t_P perception [s], t_M planning [s] (t_total - t_P), node counts [-]."""

    t_total: float
    t_perception: float
    t_planning: float
    expanded: int
    open_pushed: int
    open_left: int
    closed: int
    rejected: int
    popped: int
    plane_fits: int
    support_checks: int
    refined: int


@dataclass(frozen=True)
class PlanResult:
    """The planner's answer: status, steps (start feet excluded, last two are side by side when REACHED),
    reason (empty when REACHED), and statistics."""

    status: PlanStatus
    steps: tuple[Footstep, ...]
    reason: str
    stats: PlanStats
    start: tuple[Footstep, Footstep] | None = None

    def as_dict(self) -> dict[str, object]:
        """Plain values (str, float, int, lists) for a message: status, reason, steps, start, stats."""
        return {
            "status": self.status.value, "reason": self.reason,
            "steps": [st.as_dict() for st in self.steps],
            "start": [st.as_dict() for st in self.start] if self.start else None,
            "stats": asdict(self.stats),
        }

    @property
    def partial(self) -> bool:
        """True when the budget ran out before the goal was reached."""
        return self.status == PlanStatus.PARTIAL

    @property
    def reached(self) -> bool:
        """True when the plan ends at the goal."""
        return self.status == PlanStatus.REACHED
