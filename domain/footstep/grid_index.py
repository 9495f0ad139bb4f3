"""The 2-D index h(i, j) of a point cloud (thesis Fig. 4.9): points sorted by xy cell, fetched by row slices."""

from __future__ import annotations

import math

import numpy as np

from domain.footstep.errors import InvalidCloud, InvalidParameter

MAX_CELLS = 20_000_000
"""Largest grid the index allocates (a 220 x 220 m area at 5 cm) [cells]."""


class GridIndex:
    """Points [m] bucketed into square xy cells of size `cell` [m]; a box query returns its points.

    Columns beyond x, y, z (labels, ...) are carried along with their points.
    Cells are numbered row-major (i along x, j along y), and points are sorted by cell number, so
    the cells of one row of a query box form one contiguous slice of the sorted array.
    """

    def __init__(self, points: np.ndarray, cell: float = 0.05) -> None:
        if not (math.isfinite(cell) and cell > 0):
            raise InvalidParameter(f"GridIndex cell must be > 0, got {cell}")
        pts = np.asarray(points, dtype=float)
        if pts.ndim != 2 or pts.shape[1] < 3:
            raise InvalidCloud(f"cloud must have shape (n, 3) (extra columns allowed), got {pts.shape}")
        finite = np.isfinite(pts[:, 0]) & np.isfinite(pts[:, 1]) & np.isfinite(pts[:, 2])
        self.dropped = int(len(pts) - np.count_nonzero(finite))
        """Number of non-finite points dropped [-]."""
        if self.dropped:
            pts = pts[finite]
        if len(pts) == 0:
            raise InvalidCloud("cloud has no finite point")
        self.cell = float(cell)
        x, y = pts[:, 0], pts[:, 1]
        # 1-D reductions: numpy's axis=0 reductions of an (n, 2) view are several times slower
        self.lo = np.array([x.min(), y.min()])
        self.hi = np.array([x.max(), y.max()])
        i = ((x - self.lo[0]) * (1.0 / cell)).astype(np.int64)
        j = ((y - self.lo[1]) * (1.0 / cell)).astype(np.int64)
        self.nx, self.ny = int(i.max()) + 1, int(j.max()) + 1
        if self.nx * self.ny > MAX_CELLS:
            raise InvalidCloud(
                f"cloud spans {self.hi[0] - self.lo[0]:.1f} x {self.hi[1] - self.lo[1]:.1f} m: more than "
                f"{MAX_CELLS} cells of {cell} m; crop it to the region to plan in")
        lin = i * self.ny + j
        order = np.argsort(lin, kind="stable")
        self.points = pts[order]
        self.starts = np.concatenate(([0], np.cumsum(np.bincount(lin, minlength=self.nx * self.ny))))

    def __len__(self) -> int:
        return len(self.points)

    def box(self, x0: float, y0: float, x1: float, y1: float) -> np.ndarray:
        """Points [k x 3] of every cell overlapping the box [x0, x1] x [y0, y1] (a coarse superset)."""
        c = self.cell
        i0 = max(0, math.floor((x0 - self.lo[0]) / c))
        i1 = min(self.nx - 1, math.floor((x1 - self.lo[0]) / c))
        j0 = max(0, math.floor((y0 - self.lo[1]) / c))
        j1 = min(self.ny - 1, math.floor((y1 - self.lo[1]) / c))
        if i0 > i1 or j0 > j1:
            return self.points[:0]
        st, ny = self.starts, self.ny
        if i0 == i1:
            return self.points[st[i0 * ny + j0]: st[i0 * ny + j1 + 1]]
        parts = [self.points[st[i * ny + j0]: st[i * ny + j1 + 1]] for i in range(i0, i1 + 1)]
        return np.concatenate(parts)

    def contains_xy(self, x: float, y: float, margin: float = 0.0) -> bool:
        """Whether (x, y) [m] lies within the cloud's xy bounding box grown by `margin` [m]."""
        return bool(self.lo[0] - margin <= x <= self.hi[0] + margin and self.lo[1] - margin <= y <= self.hi[1] + margin)
