"""Support planes for the initial distribution (5.4): segmentation, scores eq. 5.12-5.15, sampling.

Segmentation is region growing on a k-nearest-neighbour graph (neighbours whose normals agree
within `angle` are joined; components are regions), followed by a least-squares plane fit per
region, as the thesis' Region Growing [94] + per-cluster plane fit. Each plane keeps its convex
polygon (in plane coordinates), area and normal. Scores are multiplied (the thesis "superposes").
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import ConvexHull, Delaunay, QhullError, cKDTree

from domain.tracking.errors import InvalidCloud, SegmentationError
from domain.tracking.rotation import matrix_to_euler
from domain.tracking.voxel import voxel_downsample


@dataclass(frozen=True)
class PlanePatch:
    """A bounded plane: unit normal, centroid [m], in-plane basis u, v, convex polygon (K, 2) [m]
    in (u, v) about the centroid, area [m^2], number of supporting points and fit RMS [m]."""

    normal: NDArray[np.float64]
    centroid: NDArray[np.float64]
    u: NDArray[np.float64]
    v: NDArray[np.float64]
    polygon: NDArray[np.float64]
    area: float
    points: int
    rms: float

    def to_plane(self, p: NDArray[np.floating]) -> NDArray[np.float64]:
        """(u, v, height along normal) of points (N, 3)."""
        d = np.atleast_2d(p) - self.centroid
        return np.stack([d @ self.u, d @ self.v, d @ self.normal], axis=1)

    def contains(self, uv: NDArray[np.floating]) -> NDArray[np.bool_]:
        """Whether plane coordinates (N, 2) lie in the polygon."""
        return Delaunay(self.polygon).find_simplex(uv) >= 0

    def closest_point(self, p: NDArray[np.floating]) -> NDArray[np.float64]:
        """The polygon point nearest to point p (3,) [m]."""
        uvh = self.to_plane(p)[0]
        uv = uvh[:2]
        if not self.contains(uv[None])[0]:
            a = self.polygon
            b = np.roll(a, -1, axis=0)
            ab = b - a
            s = np.clip(np.einsum("ij,ij->i", uv - a, ab) / np.einsum("ij,ij->i", ab, ab), 0, 1)
            cand = a + s[:, None] * ab
            uv = cand[np.argmin(np.linalg.norm(cand - uv, axis=1))]
        return self.centroid + uv[0] * self.u + uv[1] * self.v


def _normals(pts: NDArray[np.float64], k: int) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    tree = cKDTree(pts)
    _, nb = tree.query(pts, k=k)
    nbp = pts[nb] - pts[nb].mean(axis=1, keepdims=True)
    cov = np.einsum("nki,nkj->nij", nbp, nbp)
    _, vec = np.linalg.eigh(cov)
    return vec[:, :, 0], nb


def segment_planes(
    xyz: NDArray[np.floating],
    voxel: float = 0.015,
    k: int = 10,
    angle: float = math.radians(8.0),
    min_points: int = 60,
    max_rms: float = 0.008,
    up: NDArray[np.floating] | None = None,
) -> list[PlanePatch]:
    """Planes of a cloud (N, 3) [m], largest first; normals point to the `up` side (default +z)."""
    pts = np.asarray(xyz, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise InvalidCloud(f"cloud must be (N, 3), got {pts.shape}")
    pts = pts[np.all(np.isfinite(pts), axis=1)]
    pts, _ = voxel_downsample(pts, np.zeros((len(pts), 3), np.float32), voxel)
    if len(pts) < max(k, min_points):
        raise SegmentationError(f"cloud has {len(pts)} points after downsampling, too few for planes")
    up_dir = np.array([0.0, 0.0, 1.0]) if up is None else np.asarray(up, float)
    normals, nb = _normals(pts, k)
    rows = np.repeat(np.arange(len(pts)), k)
    cols = nb.ravel()
    agree = np.abs(np.einsum("ij,ij->i", normals[rows], normals[cols])) >= math.cos(angle)
    graph = coo_matrix((np.ones(int(agree.sum())), (rows[agree], cols[agree])), shape=(len(pts),) * 2)
    ncomp, label = connected_components(graph, directed=False)
    planes = []
    for c in np.flatnonzero(np.bincount(label, minlength=ncomp) >= min_points):
        region = pts[label == c]
        centroid = region.mean(axis=0)
        _, s, vt = np.linalg.svd(region - centroid, full_matrices=False)
        n = vt[2] if vt[2] @ up_dir >= 0 else -vt[2]
        rms = float(s[2] / math.sqrt(len(region)))
        if rms > max_rms:
            continue
        u = vt[0]
        v = np.cross(n, u)
        uv = np.stack([(region - centroid) @ u, (region - centroid) @ v], axis=1)
        try:
            hull = ConvexHull(uv)
        except QhullError:
            continue
        planes.append(PlanePatch(n, centroid, u, v, uv[hull.vertices], float(hull.volume), len(region), rms))
    if not planes:
        raise SegmentationError("no planar region found in the cloud")
    return sorted(planes, key=lambda p: -p.area)


def _inverse_square(x: float) -> float:
    return 1.0 / (1.0 + x * x)


def score_orientation(plane: PlanePatch, m: NDArray[np.floating], theta_offset: float = 0.0) -> float:
    """Eq. 5.12: theta = angle between direction m and the plane normal [rad]."""
    m = np.asarray(m, float) / np.linalg.norm(m)
    theta = math.acos(float(np.clip(m @ plane.normal, -1.0, 1.0)))
    return _inverse_square(theta - theta_offset)


def score_distance(plane: PlanePatch, p: NDArray[np.floating], d_offset: float = 0.0) -> float:
    """Eq. 5.13: d = distance from point p to the nearest polygon point [m]."""
    d = float(np.linalg.norm(plane.closest_point(np.asarray(p, float)) - p))
    return _inverse_square(d - d_offset)


def score_area(plane: PlanePatch, area: float) -> float:
    """Eq. 5.14: the expected area [m^2] against the plane's area."""
    return _inverse_square(area - plane.area)


def score_direction(
    plane: PlanePatch, p: NDArray[np.floating], d: NDArray[np.floating], theta_offset: float = 0.0
) -> float:
    """Eq. 5.15: theta = 0 if the ray p + s d (s > 0) hits the polygon, else the smallest angle
    between d and the line from p to a polygon point (the polygon point angularly nearest the ray)."""
    p = np.asarray(p, float)
    d = np.asarray(d, float) / np.linalg.norm(d)
    denom = float(d @ plane.normal)
    if abs(denom) > 1e-9:
        s = float((plane.centroid - p) @ plane.normal) / denom
        if s > 0:
            hit = p + s * d
            if plane.contains(plane.to_plane(hit)[:, :2])[0]:
                return _inverse_square(0.0 - theta_offset)
    a = plane.polygon
    b = np.roll(a, -1, axis=0)
    t = np.linspace(0.0, 1.0, 16, endpoint=False)
    uv = (a[:, None, :] + t[None, :, None] * (b - a)[:, None, :]).reshape(-1, 2)
    q = plane.centroid + uv[:, :1] * plane.u + uv[:, 1:] * plane.v
    rays = q - p
    cosang = rays @ d / np.linalg.norm(rays, axis=1)
    theta = math.acos(float(np.clip(cosang.max(), -1.0, 1.0)))
    return _inverse_square(theta - theta_offset)


@dataclass(frozen=True)
class PlaneQuery:
    """What the task knows about the supporting plane; every given term is scored and multiplied.

    Attributes: direction m and theta_offset [rad] (eq. 5.12); point and d_offset [m] (5.13);
    area [m^2] (5.14); ray_origin, ray_direction and ray_offset [rad] (5.15).
    """

    direction: tuple[float, float, float] | None = (0.0, 0.0, 1.0)
    theta_offset: float = 0.0
    point: tuple[float, float, float] | None = None
    d_offset: float = 0.0
    area: float | None = None
    ray_origin: tuple[float, float, float] | None = None
    ray_direction: tuple[float, float, float] | None = None
    ray_offset: float = 0.0

    def score(self, plane: PlanePatch) -> float:
        """Product of the scores of the given terms (1 when none is given)."""
        s = 1.0
        if self.direction is not None:
            s *= score_orientation(plane, np.array(self.direction), self.theta_offset)
        if self.point is not None:
            s *= score_distance(plane, np.array(self.point), self.d_offset)
        if self.area is not None:
            s *= score_area(plane, self.area)
        if self.ray_origin is not None and self.ray_direction is not None:
            s *= score_direction(plane, np.array(self.ray_origin), np.array(self.ray_direction), self.ray_offset)
        return s


def choose_plane(planes: list[PlanePatch], query: PlaneQuery) -> PlanePatch:
    """The plane with the highest score under query."""
    if not planes:
        raise SegmentationError("no planes to choose from")
    return max(planes, key=query.score)


def sample_on_plane(
    plane: PlanePatch,
    n: int,
    rng: np.random.Generator,
    height: tuple[float, float] = (0.0, 0.0),
    yaw: tuple[float, float] = (-math.pi, math.pi),
    tilt: float = 0.0,
    max_tries: int = 100,
) -> NDArray[np.float64]:
    """n particles (x, y, z, roll, pitch, yaw) spread over the plane polygon (Figs. 5.7-5.8).

    (u, v) uniform in the polygon's bounding box, rejected outside the polygon; height [m] uniform
    along the normal; the object's z axis along the normal, tilted by N(0, tilt) [rad] about the
    plane axes, and turned about it uniformly within yaw [rad].
    """
    lo, hi = plane.polygon.min(axis=0), plane.polygon.max(axis=0)
    uv = np.empty((0, 2))
    for _ in range(max_tries):
        c = rng.uniform(lo, hi, size=(2 * n, 2))
        uv = np.concatenate([uv, c[plane.contains(c)]])
        if len(uv) >= n:
            break
    if len(uv) < n:
        raise SegmentationError("could not sample inside the plane polygon")
    uv = uv[:n]
    h = rng.uniform(height[0], height[1], size=n)
    pos = plane.centroid + uv[:, :1] * plane.u + uv[:, 1:] * plane.v + h[:, None] * plane.normal
    # plane frame: columns u, v, n; an object frame is R_plane @ Rx(a) Ry(b) Rz(yaw)
    base = np.stack([plane.u, plane.v, plane.normal], axis=1)
    if np.linalg.det(base) < 0:
        base[:, 0] = -base[:, 0]
    a, b = rng.normal(0, tilt, n), rng.normal(0, tilt, n)
    y = rng.uniform(yaw[0], yaw[1], n)
    ca, sa, cb, sb, cy, sy = np.cos(a), np.sin(a), np.cos(b), np.sin(b), np.cos(y), np.sin(y)
    rx = np.zeros((n, 3, 3))
    rx[:, 0, 0] = 1
    rx[:, 1, 1], rx[:, 1, 2], rx[:, 2, 1], rx[:, 2, 2] = ca, -sa, sa, ca
    ry = np.zeros((n, 3, 3))
    ry[:, 1, 1] = 1
    ry[:, 0, 0], ry[:, 0, 2], ry[:, 2, 0], ry[:, 2, 2] = cb, sb, -sb, cb
    rz = np.zeros((n, 3, 3))
    rz[:, 2, 2] = 1
    rz[:, 0, 0], rz[:, 0, 1], rz[:, 1, 0], rz[:, 1, 1] = cy, -sy, sy, cy
    rot = base[None] @ rx @ ry @ rz
    return np.concatenate([pos, matrix_to_euler(rot)], axis=1)
