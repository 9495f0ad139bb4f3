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
    nx, ny, nz = normal
    c, s = math.cos(theta), math.sin(theta)
    xz = -(nx * c + ny * s) / nz
    inv = 1.0 / math.sqrt(1.0 + xz * xz)
    x0, x1, x2 = c * inv, s * inv, xz * inv
    # y = n x x
    y0, y1, y2 = ny * x2 - nz * x1, nz * x0 - nx * x2, nx * x1 - ny * x0
    return np.array([[x0, y0, nx], [x1, y1, ny], [x2, y2, nz]])


def sole_pose(x: float, y: float, theta: float, plane: Plane) -> np.ndarray:
    """SE(3) pose [4x4, m] of the sole centre at (x, y) lifted vertically onto `plane` (thesis proj, Fig. 4.7)."""
    t = np.zeros((4, 4))
    t[:3, :3] = sole_rotation(theta, plane.normal)
    t[:3, 3] = (x, y, plane.height_at(x, y))
    t[3, 3] = 1.0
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
    hl, hw = length / 2, width / 2
    dx, dy = b[0] - a[0], b[1] - a[1]
    ca, sa, cb, sb = math.cos(a[2]), math.sin(a[2]), math.cos(b[2]), math.sin(b[2])
    axes = ((ca, sa), (-sa, ca), (cb, sb), (-sb, cb))
    for ux, uy in axes:
        # projection radius of each rectangle on the axis, and the distance of the centres along it
        ra = hl * abs(ca * ux + sa * uy) + hw * abs(-sa * ux + ca * uy)
        rb = hl * abs(cb * ux + sb * uy) + hw * abs(-sb * ux + cb * uy)
        if abs(dx * ux + dy * uy) > ra + rb:
            return False
    return True
