"""The robot-centric environment model the footstep actor keeps: integrate each cloud, fill holes, serve points."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields, replace

import numpy as np

from domain.heightmap.errors import InvalidHeightmapValue
from domain.heightmap.fill import fill_holes
from domain.heightmap.grid import TALOS_SHOULDER_HEIGHT_M, GridSpec, Heightmap, build
from domain.heightmap.integrate import integrate


@dataclass(frozen=True)
class HeightmapParams:
    """Heightmap knobs: cell size [m], half size of the square map around the robot [m], crop height above
    the ground [m] (shoulders, 4.5.1), hole-filling kernel radius n [cells] (eq. 4.29; the thesis chose 2)."""

    resolution: float = 0.02
    half_size: float = 4.0
    max_height: float = TALOS_SHOULDER_HEIGHT_M
    kernel: int = 2

    def __post_init__(self) -> None:
        for name in ("resolution", "half_size", "max_height"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise InvalidHeightmapValue(f"HeightmapParams.{name} must be finite and > 0, got {v}")
        if not isinstance(self.kernel, int) or isinstance(self.kernel, bool) or self.kernel < 0:
            raise InvalidHeightmapValue(f"HeightmapParams.kernel must be an int >= 0, got {self.kernel!r}")
        if self.half_size / self.resolution > 2000:
            raise InvalidHeightmapValue("HeightmapParams: more than 4000 x 4000 cells; raise the resolution")

    def updated(self, changes: Mapping[str, object]) -> HeightmapParams:
        """A validated copy with some fields changed (unknown names raise InvalidHeightmapValue)."""
        names = {f.name for f in fields(self)}
        unknown = sorted(set(changes) - names)
        if unknown:
            raise InvalidHeightmapValue(f"HeightmapParams has no field(s) {unknown}; known: {sorted(names)}")
        return replace(self, **changes)  # type: ignore[arg-type]


@dataclass(frozen=True)
class EnvironmentModel:
    """The integrated heightmap in the current robot frame (raw: measured cells only) and its filled copy."""

    params: HeightmapParams
    raw: Heightmap
    filled: Heightmap

    def points(self) -> np.ndarray:
        """The filled heightmap as a cloud [k x 3, m] for the footstep planner."""
        return self.filled.to_points()


def update(model: EnvironmentModel | None, cloud: np.ndarray, motion: np.ndarray | None,
           params: HeightmapParams | None = None) -> EnvironmentModel:
    """Add one cloud [n x 3, m] given in the current robot frame (z up from the ground).

    `motion` [4x4] maps the previous robot frame into the current one (from localisation); the previous
    raw map's points are carried over into the holes of the new one (Alg. 7), then holes are filled.
    """
    p = params or (model.params if model is not None else HeightmapParams())
    spec = GridSpec.centred(0.0, 0.0, p.half_size, p.resolution)
    newest = build(cloud, spec, p.max_height)
    if model is not None:
        if motion is None:
            raise InvalidHeightmapValue("update: a previous model needs the motion since it was built")
        newest = integrate(newest, model.raw.to_points(), motion, p.max_height)
    return EnvironmentModel(p, newest, fill_holes(newest, p.kernel))
