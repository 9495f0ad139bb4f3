"""The time stamp every message carries: the robot's clock and the wall clock."""

from __future__ import annotations

import math
from dataclasses import dataclass

from domain.errors import InvalidValue
from domain.messages.base import message


@message("Stamp")
@dataclass(frozen=True, slots=True)
class Stamp:
    """When a message's content was true.

    robot_time_s: robot (simulation) clock [s]; wall_time_s: UNIX wall clock [s].
    """

    robot_time_s: float
    wall_time_s: float

    def __post_init__(self) -> None:
        for name in ("robot_time_s", "wall_time_s"):
            value = getattr(self, name)
            if not isinstance(value, int | float) or not math.isfinite(value):
                raise InvalidValue(f"Stamp.{name} must be a finite number of seconds, got {value!r}")
