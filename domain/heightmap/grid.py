"""The 2.5-D heightmap (thesis 4.5.1): the highest point per xy cell, points above shoulder height dropped."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from domain.heightmap.errors import InvalidHeightmapValue

TALOS_SHOULDER_HEIGHT_M: float = 1.35
"""Height of TALOS' shoulder joints above the soles in the half-sitting posture [m] (Pinocchio: 1.34-1.39)."""


@dataclass(frozen=True)
class GridSpec:
    """A square-cell grid: lower corner (x0, y0) [m], cell size [m], nx x ny cells (i along x, j along y)."""

    x0: float
    y0: float
    resolution: float
    nx: int
    ny: int

    def __post_init__(self) -> None:
        for name in ("x0", "y0", "resolution"):
            if not math.isfinite(getattr(self, name)):
                raise InvalidHeightmapValue(f"GridSpec.{name} must be finite, got {getattr(self, name)}")
        if not self.resolution > 0:
            raise InvalidHeightmapValue(f"GridSpec.resolution must be > 0, got {self.resolution}")
        for name in ("nx", "ny"):
            v = getattr(self, name)
            if not isinstance(v, int | np.integer) or v < 1:
                raise InvalidHeightmapValue(f"GridSpec.{name} must be an int >= 1, got {v!r}")

    @staticmethod
    def centred(cx: float, cy: float, half_size: float, resolution: float) -> GridSpec:
        """A grid covering the square of half-size `half_size` [m] around (cx, cy) [m]."""
        if not (half_size > 0 and resolution > 0):
            raise InvalidHeightmapValue(f"half_size and resolution must be > 0, got {half_size}, {resolution}")
        n = max(1, math.ceil(2 * half_size / resolution))
        return GridSpec(cx - half_size, cy - half_size, resolution, n, n)

    def cells(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Cell indices (i, j) of xy points [m] and the mask of those inside the grid."""
        i = np.floor((xy[:, 0] - self.x0) / self.resolution).astype(np.int64)
        j = np.floor((xy[:, 1] - self.y0) / self.resolution).astype(np.int64)
        inside = (i >= 0) & (i < self.nx) & (j >= 0) & (j < self.ny)
        return i, j, inside

    def centres(self) -> tuple[np.ndarray, np.ndarray]:
        """x and y [m] of every cell centre, each of shape (nx, ny)."""
        xs = self.x0 + (np.arange(self.nx) + 0.5) * self.resolution
        ys = self.y0 + (np.arange(self.ny) + 0.5) * self.resolution
        return np.meshgrid(xs, ys, indexing="ij")


@dataclass(frozen=True)
class Heightmap:
    """Heights [m] per cell of `spec` (shape nx x ny, NaN where no point fell), read-only."""

    spec: GridSpec
    heights: np.ndarray

    def __post_init__(self) -> None:
        h = np.array(self.heights, dtype=float, copy=True)
        if h.shape != (self.spec.nx, self.spec.ny):
            raise InvalidHeightmapValue(f"heights shape {h.shape} does not match the grid {(self.spec.nx, self.spec.ny)}")
        h.setflags(write=False)
        object.__setattr__(self, "heights", h)

    @property
    def filled(self) -> np.ndarray:
        """Mask of cells holding a height."""
        return ~np.isnan(self.heights)

    @property
    def coverage(self) -> float:
        """Fraction of cells holding a height [-]."""
        return float(self.filled.mean())

    def to_points(self) -> np.ndarray:
        """One point per filled cell: its centre and height [k x 3, m] (HeightmapToPointCloud)."""
        cx, cy = self.spec.centres()
        m = self.filled
        return np.column_stack((cx[m], cy[m], self.heights[m]))


def _cloud(points: np.ndarray) -> np.ndarray:
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise InvalidHeightmapValue(f"cloud must have shape (n, 3), got {pts.shape}")
    return pts[np.isfinite(pts).all(axis=1)]


def build(points: np.ndarray, spec: GridSpec, max_height: float = TALOS_SHOULDER_HEIGHT_M) -> Heightmap:
    """Heightmap of a cloud [n x 3, m]: max z per cell; points above `max_height` [m] (ceilings) and
    non-finite points are dropped. The cloud is in the frame of the grid, z up from the ground."""
    if math.isnan(max_height):
        raise InvalidHeightmapValue("max_height must be a number (inf: no crop), got nan")
    pts = _cloud(points)
    pts = pts[pts[:, 2] <= max_height]
    i, j, inside = spec.cells(pts[:, :2])
    h = np.full(spec.nx * spec.ny, -np.inf)
    np.maximum.at(h, i[inside] * spec.ny + j[inside], pts[inside, 2])
    h[np.isneginf(h)] = np.nan
    return Heightmap(spec, h.reshape(spec.nx, spec.ny))
