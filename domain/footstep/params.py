"""Validated planner parameters: quantisation, successor set, perception thresholds, time budget."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, fields, replace
from enum import StrEnum

import numpy as np

from domain.footstep.errors import InvalidParameter
from domain.footstep.successors import SuccessorSet


class PerceptionMode(StrEnum):
    """How the planner asks the perceiver about a popped node.

    OPTIMISTIC: Alg. 6, check support on the parent's plane first (environment-plane approximation),
    fit a local plane only if that fails. LAZY: Alg. 5, always fit a local plane after pop.
    """

    OPTIMISTIC = "optimistic"
    LAZY = "lazy"


@dataclass(frozen=True)
class PlannerParams:
    """Every knob of the planner, validated on construction (InvalidParameter names the bad field).

    Quantisation dx, dy [m], dtheta [rad] (grid-cache closed list, eq. 4.25); heuristic weights
    w_g, w_s, w_r [-] (eq. 4.3, 4.5); support radius dr [m] (eq. 4.26); goal tolerance [m, rad];
    time budget [s]; RANSAC threshold [m] and iterations; clearance [m] of points above the sole;
    surface_tolerance [m]: largest mean distance of the points near the sole to its plane;
    swing_clearance [m]: how far the terrain may rise above both soles along the swing foot's path.
    """

    dx: float = 0.04
    dy: float = 0.04
    dtheta: float = 0.1
    successors: SuccessorSet = field(default_factory=SuccessorSet.talos_default)
    mode: PerceptionMode = PerceptionMode.OPTIMISTIC
    local_refinement: bool = True
    refine_steps: tuple[float, ...] = (0.03, 0.06, 0.09)
    w_g: float = 2.0
    w_s: float = 1.0
    w_r: float = 0.5
    support_radius: float = 0.03
    sole_clearance: float = 0.025
    surface_tolerance: float = 0.01
    swing_clearance: float = 0.2
    obstacle_height: float = 1.5
    max_slope: float = 0.35
    ransac_threshold: float = 0.01
    ransac_iterations: int = 24
    min_plane_points: int = 8
    goal_tolerance: float = 0.1
    goal_angle_tolerance: float = 0.3
    time_budget: float = 1.0
    max_expansions: int = 200_000
    seed: int = 0

    def __post_init__(self) -> None:
        positive = ("dx", "dy", "dtheta", "support_radius", "sole_clearance", "surface_tolerance", "swing_clearance", "obstacle_height", "max_slope",
                    "ransac_threshold", "goal_tolerance", "goal_angle_tolerance", "time_budget", "w_s")
        nonneg = ("w_g", "w_r")
        for f in fields(self):
            v = getattr(self, f.name)
            if isinstance(v, float | int) and not isinstance(v, bool) and not math.isfinite(v):
                raise InvalidParameter(f"PlannerParams.{f.name} must be finite, got {v}")
        for name in positive:
            if not getattr(self, name) > 0:
                raise InvalidParameter(f"PlannerParams.{name} must be > 0, got {getattr(self, name)}")
        for name in nonneg:
            if getattr(self, name) < 0:
                raise InvalidParameter(f"PlannerParams.{name} must be >= 0, got {getattr(self, name)}")
        if self.dtheta > math.pi:
            raise InvalidParameter(f"PlannerParams.dtheta must be <= pi, got {self.dtheta}")
        if self.max_slope >= math.pi / 2:
            raise InvalidParameter(f"PlannerParams.max_slope must be < pi/2, got {self.max_slope}")
        for name in ("ransac_iterations", "min_plane_points", "max_expansions"):
            v = getattr(self, name)
            if not isinstance(v, int) or isinstance(v, bool) or v < 1:
                raise InvalidParameter(f"PlannerParams.{name} must be an int >= 1, got {v!r}")
        if self.min_plane_points < 3:
            raise InvalidParameter(f"PlannerParams.min_plane_points must be >= 3, got {self.min_plane_points}")
        if not isinstance(self.successors, SuccessorSet):
            raise InvalidParameter(f"PlannerParams.successors must be a SuccessorSet, got {type(self.successors)}")
        if not isinstance(self.mode, PerceptionMode):
            try:
                object.__setattr__(self, "mode", PerceptionMode(self.mode))
            except ValueError:
                raise InvalidParameter(f"PlannerParams.mode must be one of {[m.value for m in PerceptionMode]}, "
                                       f"got {self.mode!r}") from None
        steps = tuple(float(s) for s in self.refine_steps)
        if any(not (math.isfinite(s) and s > 0) for s in steps):
            raise InvalidParameter(f"PlannerParams.refine_steps must be positive, got {self.refine_steps}")
        object.__setattr__(self, "refine_steps", steps)
        if self.sole_clearance >= self.obstacle_height:
            raise InvalidParameter("PlannerParams.sole_clearance must be below obstacle_height")

    def updated(self, changes: Mapping[str, object]) -> PlannerParams:
        """A copy with some fields changed from plain values (as they arrive on a parameter key).

        Unknown names raise InvalidParameter; `successors` may be a list of (x, y, theta) offsets
        [m, m, rad] kept within the current bounds; `mode` may be its string value. The copy is
        validated like any new PlannerParams.
        """
        names = {f.name for f in fields(self)}
        unknown = sorted(set(changes) - names)
        if unknown:
            raise InvalidParameter(f"PlannerParams has no field(s) {unknown}; known: {sorted(names)}")
        kw = dict(changes)
        if "successors" in kw and not isinstance(kw["successors"], SuccessorSet):
            kw["successors"] = SuccessorSet(np.asarray(kw["successors"], dtype=float), self.successors.bounds,
                                            self.successors.nominal_width)
        if "refine_steps" in kw:
            kw["refine_steps"] = tuple(kw["refine_steps"])  # type: ignore[arg-type]
        return replace(self, **kw)  # type: ignore[arg-type]
