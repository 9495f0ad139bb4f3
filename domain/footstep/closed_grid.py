"""The grid-cache closed list (thesis 4.3.4, eq. 4.25): O(1) membership of quantised (x, y, theta, side)."""

from __future__ import annotations

import math

import numpy as np

from domain.footstep.errors import InvalidParameter


class GridCache:
    """A set of cells (floor(x/dx), floor(y/dy), floor(theta/dtheta) mod K, side), allocated on demand.

    The thesis allocates local array blocks around expanded nodes; a hash set of packed integer
    keys gives the same O(1) test and allocates only what is touched.
    """

    def __init__(self, dx: float, dy: float, dtheta: float) -> None:
        if not (dx > 0 and dy > 0 and dtheta > 0):
            raise InvalidParameter(f"GridCache quantisation must be > 0, got {dx}, {dy}, {dtheta}")
        self.dx, self.dy = float(dx), float(dy)
        self.k = max(1, round(2 * math.pi / dtheta))
        self.dtheta = 2 * math.pi / self.k
        self.cells: set[int] = set()
        """The closed cells as packed keys (exposed so a hot loop can test membership directly)."""

    _OFF = 1 << 20

    def key(self, x: float, y: float, theta: float, side: int) -> int:
        """Packed integer cell of one pose [m, m, rad] and side (+1/-1)."""
        i = math.floor(x / self.dx) + self._OFF
        j = math.floor(y / self.dy) + self._OFF
        k = math.floor(theta / self.dtheta) % self.k
        return ((((i << 21) | j) * self.k + k) << 1) | (side > 0)

    def keys(self, x: np.ndarray, y: np.ndarray, theta: np.ndarray, side: int) -> list[int]:
        """Packed cells of many poses of one side (vectorised)."""
        i = np.floor(x / self.dx).astype(np.int64) + self._OFF
        j = np.floor(y / self.dy).astype(np.int64) + self._OFF
        k = np.floor(theta / self.dtheta).astype(np.int64) % self.k
        return (((((i << 21) | j) * self.k + k) << 1) | int(side > 0)).tolist()

    def __contains__(self, key: int) -> bool:
        return key in self.cells

    def add(self, key: int) -> None:
        """Mark a cell closed."""
        self.cells.add(key)

    def __len__(self) -> int:
        return len(self.cells)
