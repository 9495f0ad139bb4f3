"""Head depth camera by ray casting: a pinhole grid of rays from the head camera site, coloured by geom.

Camera frame (site `head_camera` on rgbd_link): x forward (optical axis), y left, z up.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import mujoco
import numpy as np

from sim.robot.index import RobotIndex
from sim.sensors.rays import RangeNoise, cast, hit_colors, in_base, site_frame, world_only_groups


@dataclass(frozen=True)
class CameraConfig:
    """Image size [px], fields of view [rad], range limits [m], noise, and whether the robot's own
    body is visible (default: no, as if self-filtered)."""

    width: int = 160
    height: int = 120
    hfov_rad: float = math.radians(58.0)
    vfov_rad: float = math.radians(45.0)
    min_range_m: float = 0.2
    max_range_m: float = 6.0
    noise: RangeNoise = field(default_factory=RangeNoise)
    include_robot: bool = False


@dataclass(frozen=True)
class DepthImage:
    """One capture at time_s [s]: range image [m] (height, width; NaN where nothing was hit),
    the valid points [m] (N, 3) float32 in the camera frame with colours (N, 3) uint8 RGB, and
    the camera pose in base_link (4x4, from joint kinematics)."""

    time_s: float
    frame: str
    ranges: np.ndarray
    points: np.ndarray
    colors: np.ndarray
    camera_in_base: np.ndarray


class DepthCamera:
    """Renders DepthImages from a compiled world; directions are precomputed once."""

    def __init__(self, config: CameraConfig) -> None:
        self.config = config
        c = config
        u = np.tan(np.linspace(-c.hfov_rad / 2, c.hfov_rad / 2, c.width))
        v = np.tan(np.linspace(-c.vfov_rad / 2, c.vfov_rad / 2, c.height))
        uu, vv = np.meshgrid(u, v)  # row 0: top of image
        d = np.stack([np.ones_like(uu), -uu, -vv], axis=-1).reshape(-1, 3)
        self._dirs = d / np.linalg.norm(d, axis=1, keepdims=True)
        self._groups = world_only_groups(c.include_robot)

    def capture(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        index: RobotIndex,
        rng: np.random.Generator,
    ) -> DepthImage:
        """Cast every pixel's ray now."""
        c = self.config
        pos, rot = site_frame(data, index.sites["head_camera"])
        dist, geomid = cast(model, data, pos, self._dirs @ rot.T, c.max_range_m, self._groups)
        ok = np.isfinite(dist) & (dist >= c.min_range_m)
        r = np.full(dist.shape, np.nan)
        r[ok] = c.noise.sample(dist[ok], rng)
        points = (self._dirs[ok] * r[ok, None]).astype(np.float32)
        return DepthImage(
            time_s=float(data.time),
            frame="head_camera",
            ranges=r.reshape(c.height, c.width).astype(np.float32),
            points=points,
            colors=hit_colors(model, geomid[ok]),
            camera_in_base=in_base(data, index.base_body, pos, rot),
        )
