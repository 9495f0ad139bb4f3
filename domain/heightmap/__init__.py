"""Dense environment model for footstep planning (thesis 4.5): heightmap, hole filling, integration, scan matching."""

from domain.heightmap.errors import HeightmapError, InvalidHeightmapValue
from domain.heightmap.fill import fill_holes
from domain.heightmap.grid import TALOS_SHOULDER_HEIGHT_M, GridSpec, Heightmap, build
from domain.heightmap.integrate import integrate, transform_points
from domain.heightmap.model import EnvironmentModel, HeightmapParams, update
from domain.heightmap.scan import Scan, ScanMatch, match_scans, planar_transform, virtual_scan

__all__ = [
    "TALOS_SHOULDER_HEIGHT_M", "EnvironmentModel", "GridSpec", "HeightmapParams", "Heightmap", "HeightmapError", "InvalidHeightmapValue", "Scan",
    "ScanMatch", "build", "fill_holes", "integrate", "match_scans", "planar_transform", "transform_points",
    "update", "virtual_scan",
]
