"""Whole-cloud plane segmentation for the separative baseline (thesis Table 4.2): normals, then planes.

Two segmenters: multi-plane region growing after Rabbani/PCL [94] (smoothness + curvature criteria),
and Open3D's robust-statistics planar patch detection. Both return per-point plane labels.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np
import open3d as o3d
from scipy.spatial import cKDTree

from domain.footstep.errors import InvalidCloud, InvalidParameter
from domain.footstep.geometry import Plane


@dataclass(frozen=True)
class RegionGrowingParams:
    """Region growing thresholds: k neighbours [-], smoothness angle [rad], curvature [-], min region
    size [points], max RMS distance of a region to its plane [m] for it to count as a plane."""

    k: int = 30
    angle: float = math.radians(5.0)
    curvature: float = 0.02
    min_size: int = 100
    max_rms: float = 0.01

    def __post_init__(self) -> None:
        if self.k < 3 or not (0 < self.angle < math.pi / 2) or self.curvature <= 0 or self.min_size < 3 \
                or self.max_rms <= 0:
            raise InvalidParameter(f"RegionGrowingParams out of range: {self}")


@dataclass(frozen=True)
class Segmentation:
    """Planes found in a cloud: points [n x 3, m], label per point (-1: on no plane), planes by label,
    and the time [s] the two stages took (normal estimation, segmentation) as measured by the caller's clock."""

    points: np.ndarray
    labels: np.ndarray
    planes: tuple[Plane, ...]
    t_normals: float
    t_segment: float


def _finite(points: np.ndarray) -> np.ndarray:
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise InvalidCloud(f"cloud must have shape (n, 3), got {pts.shape}")
    pts = pts[np.isfinite(pts).all(axis=1)]
    if len(pts) < 3:
        raise InvalidCloud("cloud has fewer than 3 finite points")
    return pts


def _fit(pts: np.ndarray) -> tuple[Plane, float]:
    c = pts.mean(axis=0)
    w, v = np.linalg.eigh((pts - c).T @ (pts - c))
    n = v[:, 0]
    plane = Plane.from_normal(n, c)
    rms = math.sqrt(max(w[0], 0.0) / len(pts))
    return plane, rms


def region_growing(points: np.ndarray, params: RegionGrowingParams | None = None, clock=None) -> Segmentation:
    """Segment the whole cloud into smooth regions grown from low-curvature seeds; keep the planar ones.

    Normals and curvature come from Open3D's k-NN covariances, neighbour lists from a scipy kd-tree
    (both C++); the growing itself is PCL's sequential algorithm, vectorised per grown point.
    """
    import time

    clock = clock or time.perf_counter
    p = params or RegionGrowingParams()
    pts = _finite(points)
    t0 = clock()
    k = min(p.k, len(pts))
    pc = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(pts))
    pc.estimate_covariances(o3d.geometry.KDTreeSearchParamKNN(k))
    w, v = np.linalg.eigh(np.asarray(pc.covariances))
    normals = v[:, :, 0]
    curv = w[:, 0] / np.maximum(w.sum(axis=1), 1e-12)
    _, nbr = cKDTree(pts).query(pts, k=k)
    t1 = clock()
    labels = np.full(len(pts), -1, dtype=np.int64)
    cos_t = math.cos(p.angle)
    order = np.argsort(curv, kind="stable")
    smooth_seed = curv < p.curvature
    region = 0
    sizes = []
    for s in order:
        if labels[s] >= 0:
            continue
        labels[s] = region
        queue = deque([s])
        size = 1
        while queue:
            cur = queue.popleft()
            cand = nbr[cur]
            cand = cand[labels[cand] < 0]
            if len(cand) == 0:
                continue
            ok = np.abs(normals[cand] @ normals[cur]) >= cos_t
            grow = cand[ok]
            labels[grow] = region
            size += len(grow)
            queue.extend(grow[smooth_seed[grow]].tolist())
        sizes.append(size)
        region += 1
    planes: list[Plane] = []
    remap = np.full(region, -1, dtype=np.int64)
    counts = np.bincount(labels, minlength=region)
    for r in np.nonzero(counts >= p.min_size)[0]:
        plane, rms = _fit(pts[labels == r])
        if rms <= p.max_rms:
            remap[r] = len(planes)
            planes.append(plane)
    out = remap[labels]
    t2 = clock()
    return Segmentation(pts, out, tuple(planes), t1 - t0, t2 - t1)


def planar_patches(points: np.ndarray, min_points: int = 100, max_rms: float = 0.01, clock=None) -> Segmentation:
    """Open3D's detect_planar_patches; each point gets the label of the first patch box containing it.

    Patches whose points lie farther than `max_rms` [m] (RMS) from the patch plane are dropped, as in
    region growing: a curved surface is not a plane to stand on.
    """
    import time

    clock = clock or time.perf_counter
    pts = _finite(points)
    t0 = clock()
    pc = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(pts))
    pc.estimate_normals(o3d.geometry.KDTreeSearchParamKNN(30))
    t1 = clock()
    boxes = pc.detect_planar_patches(min_num_points=min_points)
    labels = np.full(len(pts), -1, dtype=np.int64)
    planes = []
    for box in boxes:
        idx = np.asarray(box.get_point_indices_within_bounding_box(pc.points), dtype=np.int64)
        idx = idx[labels[idx] < 0]
        if len(idx) < 3:
            continue
        normal = np.asarray(box.R)[:, 2]
        if abs(normal[2]) < 1e-6:
            continue
        plane = Plane.from_normal(normal, np.asarray(box.center))
        dist = pts[idx] @ np.asarray(plane.normal) + plane.offset
        if math.sqrt(float(np.mean(dist**2))) > max_rms:
            continue
        labels[idx] = len(planes)
        planes.append(plane)
    t2 = clock()
    return Segmentation(pts, labels, tuple(planes), t1 - t0, t2 - t1)
