"""Sensor readings: joint state, IMU, force/torque, and coloured point clouds."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from domain.errors import InvalidValue
from domain.messages.arrays import frozen_array, same_length
from domain.messages.base import message
from domain.messages.stamp import Stamp


@message("JointState")
@dataclass(frozen=True)
class JointState:
    """Joint readings, one entry per name: position [rad], velocity [rad/s], effort [N m]."""

    stamp: Stamp
    names: tuple[str, ...]
    position: np.ndarray
    velocity: np.ndarray
    effort: np.ndarray

    def __post_init__(self) -> None:
        object.__setattr__(self, "names", tuple(self.names))
        n = len(self.names)
        for name in ("position", "velocity", "effort"):
            object.__setattr__(
                self, name, frozen_array(getattr(self, name), np.float64, (n,), f"JointState.{name}")
            )
        if len(set(self.names)) != n:
            raise InvalidValue("JointState.names contains duplicates")


@message("Imu")
@dataclass(frozen=True)
class Imu:
    """Base IMU: orientation quaternion (x, y, z, w) in the world (gravity-aligned) frame,
    angular velocity [rad/s] and linear acceleration [m/s^2] in the IMU frame."""

    stamp: Stamp
    frame: str
    orientation: np.ndarray
    angular_velocity: np.ndarray
    linear_acceleration: np.ndarray

    def __post_init__(self) -> None:
        object.__setattr__(self, "orientation", frozen_array(self.orientation, np.float64, (4,), "Imu.orientation"))
        object.__setattr__(
            self, "angular_velocity", frozen_array(self.angular_velocity, np.float64, (3,), "Imu.angular_velocity")
        )
        object.__setattr__(
            self,
            "linear_acceleration",
            frozen_array(self.linear_acceleration, np.float64, (3,), "Imu.linear_acceleration"),
        )


@message("Wrench")
@dataclass(frozen=True)
class Wrench:
    """6-axis force/torque at a limb's sensor: force [N] (3,), torque [N m] (3,) in `frame`."""

    stamp: Stamp
    limb: str
    frame: str
    force: np.ndarray
    torque: np.ndarray

    def __post_init__(self) -> None:
        object.__setattr__(self, "force", frozen_array(self.force, np.float64, (3,), "Wrench.force"))
        object.__setattr__(self, "torque", frozen_array(self.torque, np.float64, (3,), "Wrench.torque"))


@message("PointCloud")
@dataclass(frozen=True)
class PointCloud:
    """Points [m] (N, 3) float32 in `frame` with colours (N, 3) uint8 RGB, from one `sensor`;
    `origin` [m] (3,) is where the sensor was, in `frame` (None: unknown or many places, e.g. an
    accumulated laser sweep)."""

    stamp: Stamp
    frame: str
    sensor: str
    points: np.ndarray
    colors: np.ndarray
    origin: np.ndarray | None = None

    def __post_init__(self) -> None:
        points = frozen_array(self.points, np.float32, (None, 3), "PointCloud.points")
        colors = frozen_array(self.colors, np.uint8, (None, 3), "PointCloud.colors")
        same_length("PointCloud points/colors", points, colors)
        if not self.frame:
            raise InvalidValue("PointCloud.frame must name a frame")
        object.__setattr__(self, "points", points)
        object.__setattr__(self, "colors", colors)
        if self.origin is not None:
            object.__setattr__(self, "origin", frozen_array(self.origin, np.float64, (3,), "PointCloud.origin"))
