"""Reference from a first view: the Euclidean cluster of points standing on a support plane."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from domain.tracking.colour import as_unit_rgb
from domain.tracking.errors import InvalidCloud, SegmentationError
from domain.tracking.planes import PlanePatch
from domain.tracking.reference import ReferenceModel, reference_from_cloud


def clusters_on_plane(
    xyz: NDArray[np.floating],
    plane: PlanePatch,
    min_height: float = 0.008,
    max_height: float = 0.5,
    tolerance: float = 0.02,
    min_points: int = 20,
) -> list[NDArray[np.int64]]:
    """Index arrays of Euclidean clusters (link distance tolerance [m]) of the points above the
    plane polygon by min_height..max_height [m], largest first."""
    pts = np.asarray(xyz, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise InvalidCloud(f"cloud must be (N, 3), got {pts.shape}")
    finite = np.all(np.isfinite(pts), axis=1)
    uvh = plane.to_plane(np.where(finite[:, None], pts, 0.0))
    above = finite & (uvh[:, 2] > min_height) & (uvh[:, 2] < max_height)
    above[above] = plane.contains(uvh[above, :2])
    idx = np.flatnonzero(above)
    if len(idx) < min_points:
        return []
    pairs = cKDTree(pts[idx]).query_pairs(tolerance, output_type="ndarray")
    g = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(len(idx),) * 2)
    _, label = connected_components(g, directed=False)
    counts = np.bincount(label)
    order = np.argsort(-counts)
    return [idx[label == c] for c in order if counts[c] >= min_points]


def reference_from_first_view(
    xyz: NDArray[np.floating],
    rgb: NDArray,
    plane: PlanePatch,
    near: NDArray[np.floating] | None = None,
    name: str = "object",
    taken: Sequence[NDArray[np.floating]] = (),
    taken_within_m: float = 0.05,
    height_m: tuple[float, float] | None = None,
    **cluster_args: float,
) -> tuple[ReferenceModel, NDArray[np.float64]]:
    """Reference model and initial pose from the cluster on `plane` nearest to `near` (else the
    largest); the object frame is at the cluster centroid with the cloud's axes.

    A cluster whose centroid lies within `taken_within_m` [m] (horizontally) of a `taken` position
    [m] (another track's object) is not this object, nor one whose top stands outside `height_m`
    (lo, hi) [m] above the plane (the object's model says how tall it is): with the cup gone, the
    cluster nearest where it stood was the bottle. SegmentationError names what was left out.
    """
    clusters = clusters_on_plane(xyz, plane, **cluster_args)  # type: ignore[arg-type]
    if not clusters:
        raise SegmentationError(f"no cluster on the plane for {name!r}")
    pts = np.asarray(xyz, dtype=np.float64)
    others = [np.asarray(t, dtype=np.float64)[:2] for t in taken]
    left_out: list[str] = []

    def eligible(c: NDArray[np.int64]) -> bool:
        centre = pts[c].mean(axis=0)
        if any(float(np.linalg.norm(centre[:2] - o)) <= taken_within_m for o in others):
            left_out.append(f"one at {np.round(centre, 3).tolist()} another track holds")
            return False
        if height_m is not None:
            top = float(plane.to_plane(pts[c])[:, 2].max())
            if not height_m[0] <= top <= height_m[1]:
                left_out.append(f"one at {np.round(centre, 3).tolist()} {top:.3f} m tall (not {height_m[0]:.3f}-"
                                f"{height_m[1]:.3f})")
                return False
        return True

    candidates = [c for c in clusters if eligible(c)]
    if not candidates:
        raise SegmentationError(f"no cluster on the plane is {name!r}: {'; '.join(left_out)}")
    if near is not None:
        near = np.asarray(near, float)
        best = min(candidates, key=lambda c: float(np.linalg.norm(pts[c].mean(axis=0) - near)))
    else:
        best = candidates[0]
    col = as_unit_rgb(rgb, len(pts), "cloud colours")
    return reference_from_cloud(pts[best], col[best], name)
