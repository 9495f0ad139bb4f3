"""What perception reports: tracked object poses, and requests to start/stop tracking."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from domain.errors import InvalidValue
from domain.messages.arrays import frozen_array
from domain.messages.base import message
from domain.messages.geometry import Pose
from domain.messages.stamp import Stamp

TRACK_STATES = ("tracking", "stable", "lost")


@message("ObjectPose")
@dataclass(frozen=True)
class ObjectPose:
    """A tracked object's pose in `frame`, its 6 x 6 covariance (x, y, z, roll, pitch, yaw; m^2,
    rad^2), tracker state (tracking, stable, lost), particles used, compute time [s], and support
    [0-1]: the share of the object model's points with a sensor point near them at the pose when
    last tracked (what of the object the estimate explains)."""

    stamp: Stamp
    name: str
    frame: str
    pose: Pose
    covariance: np.ndarray
    state: str
    particles: int = 0
    compute_time_s: float = 0.0
    support: float = 1.0

    def __post_init__(self) -> None:
        if self.state not in TRACK_STATES:
            raise InvalidValue(f"ObjectPose.state must be one of {TRACK_STATES}, got {self.state!r}")
        if not 0.0 <= self.support <= 1.0:
            raise InvalidValue(f"ObjectPose.support must be within [0, 1], got {self.support!r}")
        object.__setattr__(self, "covariance", frozen_array(self.covariance, np.float64, (6, 6), "ObjectPose.covariance"))


@message("TrackRequest")
@dataclass(frozen=True)
class TrackRequest:
    """Start or stop tracking an object by name; `options` carry e.g. an initial pose guess."""

    stamp: Stamp
    name: str
    start: bool = True
    options: dict[str, Any] = field(default_factory=dict)
