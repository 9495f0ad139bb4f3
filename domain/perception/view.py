"""Whether a point is inside the head camera's image: a track of an item the camera cannot see is
not evidence of where the item is (out of view, the tracker's particles drift: a bottle's track
rose 7 cm while the head looked at the cup, and the grounding took the bottle off the table)."""

from __future__ import annotations

import math

import numpy as np

from domain.errors import InvalidValue


def in_view(camera: np.ndarray, point: np.ndarray, hfov_rad: float, vfov_rad: float, margin_rad: float = 0.0) -> bool:
    """`point` [m] (world) lies within the image of a camera at pose `camera` (4 x 4, world; it
    looks along +x, +y to the image's left, +z up, as the sim's depth camera casts its rays), its
    fields of view [rad] shrunk by `margin_rad` [rad] on every side."""
    pose = np.asarray(camera, dtype=float)
    p = np.asarray(point, dtype=float)
    if pose.shape != (4, 4) or p.shape != (3,) or not (np.all(np.isfinite(pose)) and np.all(np.isfinite(p))):
        raise InvalidValue("in_view needs a finite 4 x 4 camera pose and a finite 3-vector point")
    half_h, half_v = hfov_rad / 2 - margin_rad, vfov_rad / 2 - margin_rad
    if not (0 < half_h < math.pi / 2 and 0 < half_v < math.pi / 2):
        raise InvalidValue(f"half fields of view less the margin must be within (0, pi/2), got {hfov_rad}, {vfov_rad} "
                           f"[rad] less {margin_rad}")
    d = pose[:3, :3].T @ (p - pose[:3, 3])
    if d[0] <= 0:
        return False
    return abs(float(d[1])) <= d[0] * math.tan(half_h) and abs(float(d[2])) <= d[0] * math.tan(half_v)
