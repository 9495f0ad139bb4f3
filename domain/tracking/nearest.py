"""Nearest-neighbour search in the sensor cloud (eq. 5.22-5.24): an approximate voxel grid or a k-d tree.

`VoxelNearest` (default) puts the cropped sensor points into a dense grid of cell `cell` [m] over
the region of interest, keeps one representative point per occupied cell, and fills every empty
cell with its nearest occupied cell by scipy's exact Euclidean distance transform. A query is then
one array gather; its distance is exact to the returned point, which is the nearest point up to
about one cell (the role of PCL's approximate octree search, 5.6.2). `KDTreeNearest` is the exact
scipy cKDTree search, kept for comparison (bench/tracker.py measures both).
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
from numpy.typing import NDArray
from scipy import ndimage
from scipy.spatial import cKDTree


class NearestIndex(Protocol):
    """Nearest sensor point of each query point."""

    def query(self, q: NDArray[np.floating]) -> tuple[NDArray[np.float32], NDArray[np.int64]]:
        """Squared distances [m^2] and indices of the nearest points of queries (K, 3); -1 if none."""
        ...

    def query_soa(
        self, x: NDArray[np.float32], y: NDArray[np.float32], z: NDArray[np.float32]
    ) -> tuple[NDArray[np.float32], NDArray[np.int64]]:
        """The same for queries given as coordinate arrays of any equal shape."""
        ...


class EmptyNearest:
    """Index over no points: every query has no neighbour (infinite distance, index -1)."""

    def query(self, q: NDArray[np.floating]) -> tuple[NDArray[np.float32], NDArray[np.int64]]:
        """Infinite squared distances and -1 indices."""
        n = len(q)
        return np.full(n, np.inf, np.float32), np.full(n, -1, np.int64)

    def query_soa(self, x: NDArray, y: NDArray, z: NDArray) -> tuple[NDArray[np.float32], NDArray[np.int64]]:
        """Infinite squared distances and -1 indices, shaped like x."""
        return np.full(x.shape, np.inf, np.float32), np.full(x.shape, -1, np.int64)


class KDTreeNearest:
    """Exact nearest neighbours by scipy's cKDTree, built once per frame."""

    def __init__(self, points: NDArray[np.floating], workers: int = 1, upper: float = np.inf) -> None:
        self._tree = cKDTree(np.asarray(points, dtype=np.float64))
        self._workers = workers
        self._upper = upper

    def query(self, q: NDArray[np.floating]) -> tuple[NDArray[np.float32], NDArray[np.int64]]:
        """Squared distances and indices (-1 beyond the upper bound)."""
        d, i = self._tree.query(q, k=1, distance_upper_bound=self._upper, workers=self._workers)
        i = np.where(np.isfinite(d), i, -1).astype(np.int64)
        return (d * d).astype(np.float32), i

    def query_soa(self, x: NDArray, y: NDArray, z: NDArray) -> tuple[NDArray[np.float32], NDArray[np.int64]]:
        """Squared distances and indices, shaped like x."""
        d2, i = self.query(np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1))
        return d2.reshape(x.shape), i.reshape(x.shape)


class VoxelNearest:
    """Approximate nearest neighbours through a dense grid and its distance transform."""

    def __init__(
        self,
        points: NDArray[np.floating],
        lo: NDArray[np.floating],
        hi: NDArray[np.floating],
        cell: float,
        max_cells: int = 400_000,
    ) -> None:
        pts = np.asarray(points, dtype=np.float32)
        lo = np.asarray(lo, dtype=np.float64)
        hi = np.asarray(hi, dtype=np.float64)
        extent = np.maximum(hi - lo, cell)
        ncell = float(np.prod(np.ceil(extent / cell) + 1))
        if ncell > max_cells:
            cell = cell * (ncell / max_cells) ** (1.0 / 3.0)
        self.cell = float(cell)
        self._lo = lo.astype(np.float32)
        shape = (np.ceil(extent / cell).astype(np.int64) + 1).clip(1)
        self._shape = shape
        self._points = pts
        self._px, self._py, self._pz = (np.ascontiguousarray(pts[:, a]) for a in range(3))
        ijk = np.floor((pts - self._lo) / np.float32(cell)).astype(np.int64)
        ijk = np.clip(ijk, 0, shape - 1)
        lin = (ijk[:, 0] * shape[1] + ijk[:, 1]) * shape[2] + ijk[:, 2]
        rep = np.full(int(np.prod(shape)), -1, np.int64)
        rep[lin] = np.arange(len(pts))
        empty = (rep < 0).reshape(tuple(shape))
        if len(pts) == 0:
            self._nearest = rep
            return
        if empty.any():
            ind = ndimage.distance_transform_edt(empty, return_distances=False, return_indices=True)
            src = (ind[0] * shape[1] + ind[1]) * shape[2] + ind[2]
            self._nearest = rep[src.ravel()]
        else:
            self._nearest = rep

    def query(self, q: NDArray[np.floating]) -> tuple[NDArray[np.float32], NDArray[np.int64]]:
        """Squared distance to, and index of, the representative of the nearest occupied cell."""
        q = np.asarray(q, dtype=np.float32)
        if len(self._points) == 0:
            return EmptyNearest().query(q)
        s = self._shape
        ijk = np.floor((q - self._lo) / np.float32(self.cell)).astype(np.int64)
        np.clip(ijk, 0, s - 1, out=ijk)
        lin = (ijk[:, 0] * s[1] + ijk[:, 1]) * s[2] + ijk[:, 2]
        idx = self._nearest[lin]
        diff = q - self._points[idx]
        d2 = np.einsum("ij,ij->i", diff, diff)
        return d2, idx

    def query_soa(
        self, x: NDArray[np.float32], y: NDArray[np.float32], z: NDArray[np.float32]
    ) -> tuple[NDArray[np.float32], NDArray[np.int64]]:
        """Squared distances and indices for coordinate arrays (any equal shape), float32 math.

        Meant for queries inside the grid box; a query outside it still gets the exact distance
        to some real point (never a nearer one than the true nearest), so it can only lose weight.
        """
        if len(self._points) == 0:
            return EmptyNearest().query_soa(x, y, z)
        s = self._shape
        inv = np.float32(1.0 / self.cell)
        lin = None
        for axis, c in enumerate((x, y, z)):
            f = c - self._lo[axis]
            f *= inv
            i = f.astype(np.int32)
            if lin is None:
                lin = i
            else:
                lin *= np.int32(s[axis])
                lin += i
        size = len(self._nearest)
        if lin.min() < 0 or lin.max() >= size:
            np.clip(lin, 0, size - 1, out=lin)
        idx = self._nearest[lin]
        d2 = x - self._px[idx]
        d2 *= d2
        for c, p in ((y, self._py), (z, self._pz)):
            d = c - p[idx]
            d *= d
            d2 += d
        return d2, idx
