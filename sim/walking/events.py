"""What the walking controller reports: phase changes (breakpoints) and landed steps, as values."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PhaseEvent:
    """The walk entered a phase at time_s [s] (robot clock): kind "double", "single" or
    "standing"; step_index: footstep being swung (single) or just landed (double/standing), -1
    before the first; walk_id: the footstep list; support: the loaded foot in single support;
    breakpoint: True in double support and standing (a stop would take effect at once)."""

    time_s: float
    kind: str
    step_index: int
    walk_id: int
    support: str | None
    breakpoint: bool


@dataclass(frozen=True)
class LandedStep:
    """A footstep after landing: planned and actual sole poses in the odometry frame (position
    [m] (3,) of the sole's contact surface, as footsteps name it; rotation (3, 3)); actual from
    encoders + IMU (kinematics) once the foot carries load (force sensing): normal_error_rad = acos(n_actual . n_planned) (thesis eq. 6.4),
    load_n [N] the foot's vertical load and cop [m] (2,) its centre of pressure in the sole frame."""

    time_s: float
    walk_id: int
    step_index: int
    side: str
    planned_position: np.ndarray
    planned_rotation: np.ndarray
    actual_position: np.ndarray
    actual_rotation: np.ndarray
    normal_error_rad: float
    load_n: float
    cop: np.ndarray

    @property
    def position_error_m(self) -> np.ndarray:
        """actual - planned position [m] (3,)."""
        return self.actual_position - self.planned_position
