"""Small geometry of footsteps: feet sides, planes, sole poses lifted onto planes, sole rectangles."""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import IntEnum

import numpy as np

from domain.robot.talos import SOLE_SIZE_M


class Side(IntEnum):
    """Which foot: LEFT = +1, RIGHT = -1 (the sign of the foot's lateral offset from the stance centre)."""

    LEFT = 1
    RIGHT = -1

    @property
    def other(self) -> Side:
        """The opposite foot."""
        return Side(-int(self))


SOLE_LENGTH_M: float = SOLE_SIZE_M[0]
"""Sole length along the foot's x axis [m]."""
SOLE_WIDTH_M: float = SOLE_SIZE_M[1]
"""Sole width along the foot's y axis [m]."""


@dataclass(frozen=True)
class Plane:
    """A plane n . p + d = 0 with unit normal n pointing up (n_z > 0); n [-], d [m]."""

    normal: tuple[float, float, float]
    offset: float

    @staticmethod
    def horizontal(z: float) -> Plane:
        """The horizontal plane at height z [m]."""
        return Plane((0.0, 0.0, 1.0), -float(z))

    @staticmethod
    def from_normal(normal: np.ndarray, point: np.ndarray) -> Plane:
        """The plane through `point` [m] with normal `normal` (any length, flipped to point up)."""
        n = np.asarray(normal, dtype=float)
        n = n / np.linalg.norm(n)
        if n[2] < 0:
            n = -n
        return Plane((float(n[0]), float(n[1]), float(n[2])), float(-n @ np.asarray(point, float)))

    def height_at(self, x: float, y: float) -> float:
        """Height z [m] of the plane above (x, y) [m]."""
        nx, ny, nz = self.normal
        return -(nx * x + ny * y + self.offset) / nz

    @property
    def tilt(self) -> float:
        """Angle between the normal and the vertical [rad]."""
        return math.acos(min(1.0, max(-1.0, self.normal[2])))


def sole_rotation(theta: float, normal: tuple[float, float, float]) -> np.ndarray:
    """Rotation [3x3] of a sole with yaw theta [rad] lying on a plane with the given unit normal.

    z axis = the normal; x axis = the heading (cos, sin, 0) lifted vertically into the plane, so its
    horizontal projection keeps the heading theta exactly.
    """
    n = np.asarray(normal, dtype=float)
    c, s = math.cos(theta), math.sin(theta)
    x = np.array([c, s, -(n[0] * c + n[1] * s) / n[2]])
    x /= np.linalg.norm(x)
    y = np.cross(n, x)
    return np.column_stack((x, y, n))


def sole_pose(x: float, y: float, theta: float, plane: Plane) -> np.ndarray:
    """SE(3) pose [4x4, m] of the sole centre at (x, y) lifted vertically onto `plane` (thesis proj, Fig. 4.7)."""
    t = np.eye(4)
    t[:3, :3] = sole_rotation(theta, plane.normal)
    t[:3, 3] = (x, y, plane.height_at(x, y))
    return t


SOLE_SAMPLES_LOCAL: np.ndarray = np.array(
    [
        [0.0, 0.0, 0.0],
        [SOLE_LENGTH_M / 2, SOLE_WIDTH_M / 2, 0.0],
        [SOLE_LENGTH_M / 2, -SOLE_WIDTH_M / 2, 0.0],
        [-SOLE_LENGTH_M / 2, SOLE_WIDTH_M / 2, 0.0],
        [-SOLE_LENGTH_M / 2, -SOLE_WIDTH_M / 2, 0.0],
    ]
)
"""Support sample points q_i in the sole frame: centre then the four corners (Fig. 4.10) [m]."""


def wrap_angle(a: float) -> float:
    """Angle wrapped to [-pi, pi) [rad]."""
    return (a + math.pi) % (2 * math.pi) - math.pi


def rectangles_overlap(
    a: tuple[float, float, float], b: tuple[float, float, float], length: float, width: float
) -> bool:
    """Whether two equal rectangles (length x width [m]) centred at poses a, b = (x, y, theta) overlap.

    Separating-axis test on the four edge normals.
    """
    axes = []
    corners = []
    for x, y, th in (a, b):
        c, s = math.cos(th), math.sin(th)
        ux, uy = np.array([c, s]), np.array([-s, c])
        axes += [ux, uy]
        ctr = np.array([x, y])
        corners.append(
            np.array([ctr + sx * length / 2 * ux + sy * width / 2 * uy for sx in (-1, 1) for sy in (-1, 1)])
        )
    for ax in axes:
        pa, pb = corners[0] @ ax, corners[1] @ ax
        if pa.max() < pb.min() or pb.max() < pa.min():
            return False
    return True
