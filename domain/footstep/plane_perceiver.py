"""The separative baseline's perceiver: footsteps are projected onto planes segmented beforehand."""

from __future__ import annotations

import numpy as np

from domain.footstep.geometry import Plane
from domain.footstep.params import PlannerParams
from domain.footstep.perceiver import Footprint, LocalPerceiver
from domain.footstep.segmentation import Segmentation


class PlanePerceiver(LocalPerceiver):
    """Plans on the planes of a whole-cloud segmentation: only points on a plane support a foot, and a
    footstep lies on the plane most of the points under its sole belong to (no local fitting)."""

    def __init__(self, seg: Segmentation, params: PlannerParams | None = None, cell: float = 0.05) -> None:
        on = seg.labels >= 0
        if on.any():
            cloud = np.column_stack((seg.points[on], seg.labels[on].astype(float)))
        else:  # nothing planar: one sentinel point far below, which supports no footstep
            cloud = np.array([[0.0, 0.0, -1e6, -1.0]])
        super().__init__(cloud, params, cell)
        self.planes = seg.planes
        self.planar_points = int(on.sum())
        """How many cloud points lie on a segmented plane [-]."""
        self._lo = seg.points[:, :2].min(axis=0)
        self._hi = seg.points[:, :2].max(axis=0)

    def covers(self, x: float, y: float, margin: float = 0.0) -> bool:
        """Whether (x, y) [m] lies within the whole segmented cloud's xy extent grown by `margin` [m]."""
        return bool(self._lo[0] - margin <= x <= self._hi[0] + margin
                    and self._lo[1] - margin <= y <= self._hi[1] + margin)

    def estimate_plane(self, fp: Footprint) -> Plane | None:
        """The segmented plane under most of the sole, or None."""
        if fp.extra is None or len(fp.points) == 0:
            return None
        lab = fp.extra[fp.inside, 0].astype(np.int64)
        lab = lab[lab >= 0]
        if len(lab) == 0:
            return None
        return self.planes[int(np.bincount(lab).argmax())]
