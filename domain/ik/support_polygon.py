"""The support polygon of two flat feet: convex hull of the sole corners, signed distances, projection."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from domain.robot import talos


@dataclass(frozen=True)
class SupportPolygon:
    """Convex polygon on the ground, counter-clockwise vertices (k, 2) in world x, y [m]."""

    vertices: np.ndarray

    def __post_init__(self) -> None:
        v = np.array(self.vertices, dtype=float)
        edges = np.concatenate([v[1:], v[:1]]) - v
        normals = np.stack([-edges[:, 1], edges[:, 0]], axis=1)
        normals /= np.linalg.norm(normals, axis=1, keepdims=True)
        offsets = (normals * v).sum(axis=1)
        for a in (v, normals, offsets):
            a.setflags(write=False)
        object.__setattr__(self, "vertices", v)
        object.__setattr__(self, "_normals", normals)
        object.__setattr__(self, "_offsets", offsets)

    @property
    def inward_normals(self) -> np.ndarray:
        """Unit inward normal (k, 2) of each edge (edge i runs from vertex i to vertex i+1)."""
        return self._normals

    def edge_distances(self, point_xy: np.ndarray) -> np.ndarray:
        """Signed distance (k,) of a point to each edge line, positive on the inside [m]."""
        p = np.asarray(point_xy, dtype=float)[:2]
        return self._normals @ p - self._offsets

    def signed_distance(self, point_xy: np.ndarray) -> float:
        """Distance of a point inside the polygon to its boundary (min over edges), negative outside [m]."""
        p = np.asarray(point_xy, dtype=float)[:2]
        return float((self._normals @ p - self._offsets).min())

    def centroid(self) -> np.ndarray:
        """Area centroid of the polygon [m]."""
        v = self.vertices
        w = np.roll(v, -1, axis=0)
        cross = v[:, 0] * w[:, 1] - w[:, 0] * v[:, 1]
        area = cross.sum() / 2.0
        return ((v + w) * cross[:, None]).sum(axis=0) / (6.0 * area)

    def farthest_vertex_distance(self, point_xy: np.ndarray) -> float:
        """Distance from a point to the farthest vertex (thesis d_max, eq. 7.6) [m]."""
        p = np.asarray(point_xy, dtype=float)[:2]
        return float(np.linalg.norm(self.vertices - p, axis=1).max())


def sole_corners(sole: pin.SE3) -> np.ndarray:
    """The four corners (4, 3) of a box sole placed at `sole` (sole frame at the sole centre) [m]."""
    half_x, half_y = talos.SOLE_SIZE_M[0] / 2.0, talos.SOLE_SIZE_M[1] / 2.0
    local = np.array([[sx * half_x, sy * half_y, 0.0] for sx in (-1, 1) for sy in (-1, 1)])
    return (sole.rotation @ local.T).T + sole.translation


def convex_hull_2d(points: np.ndarray) -> np.ndarray:
    """Counter-clockwise convex hull (Andrew's monotone chain) of (n, 2) points, collinear points dropped."""
    pts = sorted(map(tuple, np.asarray(points, dtype=float)))

    def cross(o: tuple, a: tuple, b: tuple) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[tuple] = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0.0:
            lower.pop()
        lower.append(p)
    upper: list[tuple] = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0.0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


def support_polygon(soles: list[pin.SE3]) -> SupportPolygon:
    """Support polygon of flat soles: convex hull of all corners, projected on the ground."""
    points = np.concatenate([sole_corners(s)[:, :2] for s in soles])
    return SupportPolygon(vertices=convex_hull_2d(points))
