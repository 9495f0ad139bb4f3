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
    rad^2), tracker state (tracking, stable, lost), particles used, and compute time [s]."""

    stamp: Stamp
    name: str
    frame: str
    pose: Pose
    covariance: np.ndarray
    state: str
    particles: int = 0
    compute_time_s: float = 0.0

    def __post_init__(self) -> None:
        if self.state not in TRACK_STATES:
            raise InvalidValue(f"ObjectPose.state must be one of {TRACK_STATES}, got {self.state!r}")
        object.__setattr__(self, "covariance", frozen_array(self.covariance, np.float64, (6, 6), "ObjectPose.covariance"))


@message("TrackRequest")
@dataclass(frozen=True)
class TrackRequest:
    """Start or stop tracking an object by name; `options` carry e.g. an initial pose guess."""

    stamp: Stamp
    name: str
    start: bool = True
    options: dict[str, Any] = field(default_factory=dict)
