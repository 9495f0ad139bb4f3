"""Localisation from the cloud (thesis 4.5.4): a virtual horizontal laser scan and 2-D scan matching by ICP."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import open3d as o3d

from domain.heightmap.errors import InvalidHeightmapValue


@dataclass(frozen=True)
class Scan:
    """A planar scan: beam angles [rad], ranges [m] (inf: no return), and its 2-D points [k x 2, m]."""

    angles: np.ndarray
    ranges: np.ndarray

    @property
    def points(self) -> np.ndarray:
        """The returns as xy points in the scanner frame [m]."""
        ok = np.isfinite(self.ranges)
        return np.column_stack((self.ranges[ok] * np.cos(self.angles[ok]), self.ranges[ok] * np.sin(self.angles[ok])))


def virtual_scan(points: np.ndarray, height: float, thickness: float = 0.05, resolution: float = math.radians(0.5),
                 max_range: float = 10.0) -> Scan:
    """Slice the cloud [n x 3, m] (robot frame, z from the ground) at `height` [m] and keep, per beam of
    `resolution` [rad], the nearest point within `max_range` [m]: a 2-D laser independent of body posture."""
    if not (thickness > 0 and resolution > 0 and max_range > 0 and math.isfinite(height)):
        raise InvalidHeightmapValue(
            f"virtual_scan needs finite height and positive thickness/resolution/max_range, got "
            f"{height}, {thickness}, {resolution}, {max_range}")
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise InvalidHeightmapValue(f"cloud must have shape (n, 3), got {pts.shape}")
    pts = pts[np.isfinite(pts).all(axis=1)]
    n_beams = max(1, round(2 * math.pi / resolution))
    angles = -math.pi + (np.arange(n_beams) + 0.5) * (2 * math.pi / n_beams)
    ranges = np.full(n_beams, np.inf)
    sl = pts[np.abs(pts[:, 2] - height) <= thickness / 2]
    r = np.hypot(sl[:, 0], sl[:, 1])
    ok = (r > 1e-6) & (r <= max_range)
    beam = np.floor((np.arctan2(sl[ok, 1], sl[ok, 0]) + math.pi) / (2 * math.pi) * n_beams).astype(np.int64) % n_beams
    np.minimum.at(ranges, beam, r[ok])
    return Scan(angles, ranges)


@dataclass(frozen=True)
class ScanMatch:
    """Result of scan matching: the 2-D motion (x, y [m], theta [rad]) that maps the new scan onto the
    reference, with ICP's fitness [-] (fraction of matched points) and inlier RMSE [m]."""

    x: float
    y: float
    theta: float
    fitness: float
    rmse: float

    def matrix(self) -> np.ndarray:
        """The motion as a 4x4 transform."""
        return planar_transform(self.x, self.y, self.theta)


def planar_transform(x: float, y: float, theta: float) -> np.ndarray:
    """4x4 transform of a planar motion (x, y [m], theta [rad])."""
    c, s = math.cos(theta), math.sin(theta)
    t = np.eye(4)
    t[:2, :2] = [[c, -s], [s, c]]
    t[:2, 3] = (x, y)
    return t


def match_scans(reference: np.ndarray, new: np.ndarray, guess: tuple[float, float, float] = (0.0, 0.0, 0.0),
                max_distance: float = 0.3, iterations: int = 50) -> ScanMatch:
    """Point-to-point ICP (Open3D) of `new` xy points [m] onto `reference` xy points, from the odometry guess.

    The motion returned maps points of the new scan's frame into the reference scan's frame.
    """
    ref, cur = np.asarray(reference, float), np.asarray(new, float)
    if ref.ndim != 2 or ref.shape[1] != 2 or cur.ndim != 2 or cur.shape[1] != 2:
        raise InvalidHeightmapValue(f"scans must have shape (n, 2), got {ref.shape} and {cur.shape}")
    if len(ref) < 3 or len(cur) < 3:
        raise InvalidHeightmapValue(f"scans need at least 3 points each, got {len(ref)} and {len(cur)}")
    if not (max_distance > 0 and iterations >= 1):
        raise InvalidHeightmapValue(f"max_distance must be > 0 and iterations >= 1, got {max_distance}, {iterations}")
    def cloud(xy: np.ndarray) -> o3d.geometry.PointCloud:
        return o3d.geometry.PointCloud(o3d.utility.Vector3dVector(np.column_stack((xy, np.zeros(len(xy))))))

    res = o3d.pipelines.registration.registration_icp(
        cloud(cur), cloud(ref), max_distance, planar_transform(*guess),
        o3d.pipelines.registration.TransformationEstimationPointToPoint(),
        o3d.pipelines.registration.ICPConvergenceCriteria(max_iteration=iterations),
    )
    t = np.asarray(res.transformation)
    return ScanMatch(float(t[0, 3]), float(t[1, 3]), math.atan2(t[1, 0], t[0, 0]), float(res.fitness),
                     float(res.inlier_rmse))
