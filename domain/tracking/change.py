"""Change detection between clouds (6.5.2): points in voxels that were empty (and not next to occupied ones).

Like PCL's OctreePointCloudChangeDetector, a point is new when its voxel was not occupied in the
comparison cloud; here the comparison's occupancy is dilated by one voxel (26-neighbourhood), so
sensor noise of a few millimetres across voxel faces does not count as change.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from domain.tracking.voxel import pack_keys, voxel_keys

_OFFSETS = np.array(
    [(i, j, k) for i in (-1, 0, 1) for j in (-1, 0, 1) for k in (-1, 0, 1)], dtype=np.int64
)


class ChangeDetector:
    """Voxel-occupancy difference against a comparison cloud set by `set_reference`."""

    def __init__(self, voxel: float) -> None:
        self.voxel = float(voxel)
        self._occupied = np.empty(0, dtype=np.int64)

    def set_reference(self, points: NDArray[np.floating]) -> None:
        """Remember the (dilated) voxel occupancy of points (N, 3) [m]."""
        keys = np.unique(voxel_keys(points, self.voxel), axis=0) if len(points) else np.empty((0, 3), np.int64)
        dil = (keys[:, None, :] + _OFFSETS[None, :, :]).reshape(-1, 3)
        self._occupied = np.unique(pack_keys(dil))

    def changed(self, points: NDArray[np.floating]) -> NDArray[np.bool_]:
        """Mask of points (N, 3) lying in voxels not occupied (after dilation) in the reference."""
        if len(points) == 0:
            return np.zeros(0, dtype=bool)
        if len(self._occupied) == 0:
            return np.ones(len(points), dtype=bool)
        packed = pack_keys(voxel_keys(points, self.voxel))
        pos = np.searchsorted(self._occupied, packed)
        pos = np.minimum(pos, len(self._occupied) - 1)
        return self._occupied[pos] != packed
