"""The discrete successor set of TALOS' feet (thesis 4.3.1, eq. 4.11-4.19) and its continuous bounds."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from domain.footstep.errors import InvalidParameter
from domain.footstep.geometry import (
    SOLE_LENGTH_M,
    SOLE_WIDTH_M,
    Side,
    rectangles_overlap,
    wrap_angle,
)


@dataclass(frozen=True)
class StepBounds:
    """The continuous region where a LEFT swing foot may land, in the frame of the RIGHT support foot.

    Mirrored (y -> -y, theta -> -theta) for a right swing foot (eq. 4.14). Units: x, y [m], theta [rad],
    step_height [m]; feet_margin [m] is the least gap kept between the two soles.
    """

    x_min: float = -0.12
    x_max: float = 0.32
    y_min: float = 0.15
    y_max: float = 0.32
    theta_min: float = -0.2
    theta_max: float = 0.4
    step_height: float = 0.2
    feet_margin: float = 0.01

    def __post_init__(self) -> None:
        for name in ("x_min", "x_max", "y_min", "y_max", "theta_min", "theta_max", "step_height", "feet_margin"):
            v = getattr(self, name)
            if not math.isfinite(v):
                raise InvalidParameter(f"StepBounds.{name} must be finite, got {v}")
        if self.x_min >= self.x_max or self.y_min >= self.y_max or self.theta_min >= self.theta_max:
            raise InvalidParameter(f"StepBounds: every min must be below its max, got {self}")
        if self.y_min <= 0:
            raise InvalidParameter(f"StepBounds.y_min must be > 0 (the swing foot lands beside), got {self.y_min}")
        if self.step_height <= 0 or self.feet_margin < 0:
            raise InvalidParameter(
                f"StepBounds.step_height must be > 0 and feet_margin >= 0, got {self.step_height}, {self.feet_margin}"
            )

    def relative(self, support: tuple[float, float, float], support_side: Side,
                 swing: tuple[float, float, float]) -> tuple[float, float, float]:
        """Pose of `swing` in the support foot's frame, mirrored to the left-swing convention."""
        sx, sy, sth = support
        c, s = math.cos(sth), math.sin(sth)
        dx, dy = swing[0] - sx, swing[1] - sy
        rx, ry = c * dx + s * dy, -s * dx + c * dy
        rth = wrap_angle(swing[2] - sth)
        if support_side == Side.LEFT:  # swing is the right foot: mirror
            ry, rth = -ry, -rth
        return rx, ry, rth

    def admits(self, support: tuple[float, float, float], support_side: Side,
               swing: tuple[float, float, float], tol: float = 1e-9) -> bool:
        """Whether the 2-D swing pose lies within the bounds relative to the support foot (no foot collision)."""
        rx, ry, rth = self.relative(support, support_side, swing)
        if not (self.x_min - tol <= rx <= self.x_max + tol and self.y_min - tol <= ry <= self.y_max + tol
                and self.theta_min - tol <= rth <= self.theta_max + tol):
            return False
        m = self.feet_margin
        return not rectangles_overlap((0.0, 0.0, 0.0), (rx, ry, rth), SOLE_LENGTH_M + m, SOLE_WIDTH_M + m)


@dataclass(frozen=True)
class SuccessorSet:
    """A finite set of landing offsets (x_i, y_i, theta_i) for a LEFT swing foot relative to the RIGHT support.

    `offsets` is read-only, shape (k, 3) in [m, m, rad]; the right-foot set is its mirror (eq. 4.14).
    `nominal_width` [m] is the lateral centre distance of the feet standing side by side.
    """

    offsets: np.ndarray
    bounds: StepBounds = field(default_factory=StepBounds)
    nominal_width: float = 0.2

    def __post_init__(self) -> None:
        off = np.array(self.offsets, dtype=float, copy=True)
        if off.ndim != 2 or off.shape[1] != 3 or len(off) == 0:
            raise InvalidParameter(f"SuccessorSet.offsets must have shape (k>0, 3), got {off.shape}")
        if not np.isfinite(off).all():
            raise InvalidParameter("SuccessorSet.offsets must be finite")
        for row in off:
            if not self.bounds.admits((0.0, 0.0, 0.0), Side.RIGHT, tuple(row)):
                raise InvalidParameter(f"SuccessorSet offset {tuple(row)} lies outside {self.bounds}")
        if not self.bounds.admits((0.0, 0.0, 0.0), Side.RIGHT, (0.0, self.nominal_width, 0.0)):
            raise InvalidParameter(
                f"SuccessorSet.nominal_width {self.nominal_width}: standing side by side is outside the bounds"
            )
        off.setflags(write=False)
        object.__setattr__(self, "offsets", off)
        mirrored = off * np.array([1.0, -1.0, -1.0])
        mirrored.setflags(write=False)
        object.__setattr__(self, "_mirrored", mirrored)

    def for_swing(self, swing: Side) -> np.ndarray:
        """Offsets [k x 3] for the given swing foot, in the support foot's frame."""
        return self.offsets if swing == Side.LEFT else self._mirrored  # type: ignore[attr-defined]

    @property
    def max_translation(self) -> float:
        """l_max: the largest translation in the set, measured as forward/backward stride [m] (eq. 4.4)."""
        return float(np.max(np.abs(self.offsets[:, 0])))

    @property
    def max_rotation(self) -> float:
        """theta_max: the largest rotation in the set [rad] (eq. 4.5)."""
        return float(np.max(np.abs(self.offsets[:, 2])))

    @staticmethod
    def grid(xs: tuple[float, ...], ys: tuple[float, ...], thetas: tuple[float, ...],
             bounds: StepBounds | None = None, nominal_width: float = 0.2) -> SuccessorSet:
        """All combinations of xs x ys x thetas that the bounds admit (colliding ones dropped)."""
        b = bounds or StepBounds()
        rows = [(x, y, t) for x in xs for y in ys for t in thetas if b.admits((0.0, 0.0, 0.0), Side.RIGHT, (x, y, t))]
        if not rows:
            raise InvalidParameter("SuccessorSet.grid: no combination lies within the bounds")
        return SuccessorSet(np.array(rows), b, nominal_width)

    @staticmethod
    def talos_default() -> SuccessorSet:
        """The default set for TALOS (0.21 x 0.13 m soles): strides up to 0.30 m, turns up to 0.3 rad."""
        return SuccessorSet.grid(
            xs=(-0.10, 0.0, 0.05, 0.10, 0.15, 0.20, 0.25, 0.30),
            ys=(0.20, 0.26),
            thetas=(-0.15, 0.0, 0.15, 0.30),
        )
