"""Spatial completion of a heightmap (thesis 4.5.2, eq. 4.29): mean of the non-empty cells in the kernel."""

from __future__ import annotations

import numpy as np
from scipy.ndimage import uniform_filter

from domain.heightmap.errors import InvalidHeightmapValue
from domain.heightmap.grid import Heightmap


def fill_holes(hm: Heightmap, n: int = 2) -> Heightmap:
    """Fill each empty cell with the mean of the filled cells within `n` cells of it ((2n+1)^2 window).

    Filled cells keep their height; empty cells with no filled neighbour stay empty. n is read as the
    kernel radius (the thesis' n = 2 gives a 5 x 5 window).
    """
    if not isinstance(n, int | np.integer) or isinstance(n, bool) or n < 0:
        raise InvalidHeightmapValue(f"kernel radius n must be an int >= 0, got {n!r}")
    if n == 0:
        return hm
    h = hm.heights
    m = ~np.isnan(h)
    size = 2 * n + 1
    vals = uniform_filter(np.where(m, h, 0.0), size=size, mode="constant", cval=0.0)
    cnt = uniform_filter(m.astype(float), size=size, mode="constant", cval=0.0)
    out = h.copy()
    fill = ~m & (cnt > 0.5 / size**2)
    out[fill] = vals[fill] / cnt[fill]
    return Heightmap(hm.spec, out)
