"""Temporal integration of heightmaps (thesis Alg. 7): holes of the newest map filled from older points."""

from __future__ import annotations

import numpy as np

from domain.heightmap.errors import InvalidHeightmapValue
from domain.heightmap.grid import Heightmap, build


def transform_points(points: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Apply a rigid transform [4x4] to points [n x 3, m]."""
    t = np.asarray(t, dtype=float)
    if t.shape != (4, 4) or not np.isfinite(t).all():
        raise InvalidHeightmapValue(f"transform must be a finite 4x4 matrix, got shape {t.shape}")
    r = t[:3, :3]
    if not np.allclose(r @ r.T, np.eye(3), atol=1e-6):
        raise InvalidHeightmapValue("transform rotation part is not orthonormal")
    return np.asarray(points, dtype=float) @ r.T + t[:3, 3]


def integrate(newest: Heightmap, older_points: np.ndarray, motion: np.ndarray,
              max_height: float = float("inf")) -> Heightmap:
    """Alg. 7: the newest map (robot frame k), its empty cells taken from the older points.

    older_points [n x 3, m] are in robot frame k-1; motion [4x4] maps frame k-1 into frame k
    (^{R_k}_{R_{k-1}}T, from localisation). New cells always win over old ones.
    """
    old = build(transform_points(older_points, motion), newest.spec, max_height)
    h = newest.heights
    out = np.where(np.isnan(h), old.heights, h)
    return Heightmap(newest.spec, out)
