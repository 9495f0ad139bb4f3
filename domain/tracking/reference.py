"""Reference point-cloud models: from object geometry, or from a cloud cluster seen in a first view."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from domain.tracking.colour import as_unit_rgb
from domain.tracking.errors import InvalidCloud, TinyReference
from domain.tracking.shapes import Shape, sample_surface

MIN_REFERENCE_POINTS = 3


@dataclass(frozen=True)
class ReferenceModel:
    """A coloured cloud in the object's own frame.

    Attributes:
        points: (N, 3) float64 positions in the object frame [m].
        colours: (N, 3) float32 unit RGB.
        name: object name (for messages).
        normals: optional (N, 3) outward unit normals in the object frame; with them, and a
            viewpoint given to `ObjectTracker.update`, points facing away are not matched.
    """

    points: NDArray[np.float64]
    colours: NDArray[np.float32]
    name: str = "object"
    normals: NDArray[np.float64] | None = None

    def __post_init__(self) -> None:
        pts = np.asarray(self.points, dtype=np.float64)
        if pts.ndim != 2 or pts.shape[1] != 3:
            raise InvalidCloud(f"reference {self.name!r}: points must be (N, 3), got {pts.shape}")
        if not np.all(np.isfinite(pts)):
            raise InvalidCloud(f"reference {self.name!r}: points contain NaN or inf")
        if len(pts) < MIN_REFERENCE_POINTS:
            raise TinyReference(
                f"reference {self.name!r} has {len(pts)} points, needs >= {MIN_REFERENCE_POINTS}"
            )
        col = as_unit_rgb(self.colours, len(pts), f"reference {self.name!r} colours")
        if self.normals is not None:
            nrm = np.asarray(self.normals, dtype=np.float64)
            if nrm.shape != pts.shape or not np.all(np.isfinite(nrm)):
                raise InvalidCloud(f"reference {self.name!r}: normals must be finite {pts.shape}")
            length = np.linalg.norm(nrm, axis=1, keepdims=True)
            if np.any(length < 1e-9):
                raise InvalidCloud(f"reference {self.name!r}: normals must be non-zero")
            nrm = nrm / length
            nrm.setflags(write=False)
            object.__setattr__(self, "normals", nrm)
        pts.setflags(write=False)
        col.setflags(write=False)
        object.__setattr__(self, "points", pts)
        object.__setattr__(self, "colours", col)

    @property
    def radius(self) -> float:
        """Largest distance of a point from the object origin [m]."""
        return float(np.linalg.norm(self.points, axis=1).max())


def reference_from_shapes(shapes: list[Shape] | tuple[Shape, ...], spacing: float = 0.004,
                          name: str = "object") -> ReferenceModel:
    """Reference from the object's geometry: its whole surface sampled every `spacing` [m], with
    outward normals. The shapes' poses are in the object frame.
    """
    pts, cols, nrm = sample_surface(shapes, spacing)
    return ReferenceModel(pts, cols, name, nrm)


def reference_from_cloud(
    points: NDArray[np.floating], colours: NDArray, name: str = "object"
) -> tuple[ReferenceModel, NDArray[np.float64]]:
    """Reference from a segmented cluster (cloud frame): object frame at its centroid, axes of the cloud.

    Returns the model and its initial pose (x, y, z, 0, 0, 0) in the cloud frame.
    """
    pts = np.asarray(points, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise InvalidCloud(f"cluster points must be (N, 3), got {pts.shape}")
    keep = np.all(np.isfinite(pts), axis=1)
    pts = pts[keep]
    col = as_unit_rgb(np.asarray(colours)[keep], len(pts), "cluster colours")
    if len(pts) < MIN_REFERENCE_POINTS:
        raise TinyReference(f"cluster for {name!r} has {len(pts)} finite points")
    centre = pts.mean(axis=0)
    pose = np.r_[centre, 0.0, 0.0, 0.0]
    return ReferenceModel(pts - centre, col, name), pose
