"""Voxel-grid downsampling (5.6.3): one centroid point and mean colour per occupied cell of size d_voxel."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray


def voxel_keys(points: NDArray[np.floating], size: float) -> NDArray[np.int64]:
    """Integer cell coordinates (N, 3) of points (N, 3) [m] in a grid of cell size [m] anchored at 0."""
    return np.floor(np.asarray(points, dtype=np.float64) / size).astype(np.int64)


def pack_keys(keys: NDArray[np.int64]) -> NDArray[np.int64]:
    """One int64 per cell key row (21 bits per axis, offset so +-1e6 cells fit)."""
    k = keys + (1 << 20)
    return (k[:, 0] << 42) | (k[:, 1] << 21) | k[:, 2]


def voxel_downsample(
    points: NDArray[np.floating], colours: NDArray[np.floating], size: float
) -> tuple[NDArray[np.float64], NDArray[np.float32]]:
    """Centroids and mean colours of the occupied cells of size [m]; size 0 returns the input."""
    pts = np.asarray(points, dtype=np.float64)
    col = np.asarray(colours, dtype=np.float32)
    if size <= 0.0 or len(pts) == 0:
        return pts.copy(), col.copy()
    packed = pack_keys(voxel_keys(pts, size))
    _, inverse, counts = np.unique(packed, return_inverse=True, return_counts=True)
    inverse = inverse.ravel()
    m = len(counts)
    out_p = np.zeros((m, 3))
    out_c = np.zeros((m, 3))
    for axis in range(3):
        out_p[:, axis] = np.bincount(inverse, weights=pts[:, axis], minlength=m) / counts
        out_c[:, axis] = np.bincount(inverse, weights=col[:, axis], minlength=m) / counts
    return out_p, out_c.astype(np.float32)
