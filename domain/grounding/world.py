"""What the grounding rules know of the world beforehand: support surfaces, item shapes, arms."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from domain.errors import InvalidValue


@dataclass(frozen=True)
class SupportSurface:
    """A horizontal support (e.g. a table top): centre (x, y) [m], half extents (hx, hy) [m] along
    world x and y, and the height of its top [m]."""

    name: str
    center: tuple[float, float]
    half_extents: tuple[float, float]
    top_z: float

    def __post_init__(self) -> None:
        if not all(math.isfinite(v) for v in (*self.center, *self.half_extents, self.top_z)):
            raise InvalidValue(f"SupportSurface {self.name}: values must be finite")
        if min(self.half_extents) <= 0:
            raise InvalidValue(f"SupportSurface {self.name}: half extents must be > 0")

    def distance_m(self, xy: tuple[float, float] | np.ndarray) -> float:
        """Horizontal distance [m] from a point (x, y) [m] to the top's outline (0 over the top)."""
        dx = max(abs(float(xy[0]) - self.center[0]) - self.half_extents[0], 0.0)
        dy = max(abs(float(xy[1]) - self.center[1]) - self.half_extents[1], 0.0)
        return math.hypot(dx, dy)

    def box(self, thickness_m: float = 0.04) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
        """The top as a box `thickness_m` [m] thick: its centre and half extents [m] (an IK obstacle)."""
        half = thickness_m / 2.0
        return (self.center[0], self.center[1], self.top_z - half), (self.half_extents[0], self.half_extents[1], half)


@dataclass(frozen=True)
class ItemShape:
    """An item the robot handles: the height of its pose origin above its bottom [m], its
    radius [m], and its empty weight [N] (for pouring: what is left when it holds nothing)."""

    name: str
    bottom_offset_m: float
    radius_m: float
    empty_weight_n: float = 0.0


@dataclass(frozen=True)
class GroundingWorld:
    """Supports, items, and the PDDL arm names mapped to robot sides ("larm" → "left")."""

    supports: dict[str, SupportSurface]
    items: dict[str, ItemShape]
    arms: dict[str, str] = field(default_factory=lambda: {"larm": "left", "rarm": "right"})


def tea_world() -> GroundingWorld:
    """The tea task's world (sim scene "table"): a 0.60 x 1.10 m table top at 0.72 m, a 0.2 m
    plastic bottle and a 9 cm tall, 6 cm wide cup."""
    g = 9.81
    return GroundingWorld(
        supports={"table": SupportSurface("table", (0.72, 0.0), (0.30, 0.55), 0.72)},
        items={
            "plastic_bottle": ItemShape("plastic_bottle", 0.10, 0.03, empty_weight_n=0.03 * g),
            "cup": ItemShape("cup", 0.045, 0.03, empty_weight_n=0.1 * g),
        },
    )
