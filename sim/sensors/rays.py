"""Ray casting against the world's geoms with mj_multiRay: hit distances, hit colours, range noise."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from sim.robot.params import COLLISION


@dataclass(frozen=True)
class RangeNoise:
    """Range noise, Gaussian truncated at `clip` sigmas: sigma = a + b r^2 [m] for range r [m]."""

    a: float = 0.001
    b: float = 0.001
    clip: float = 3.0

    def sample(self, r: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """Noisy ranges [m]."""
        sigma = self.a + self.b * r * r
        e = np.clip(rng.standard_normal(r.shape), -self.clip, self.clip)
        return r + sigma * e


def world_only_groups(include_robot: bool = False) -> np.ndarray:
    """Geom-group mask for mj_multiRay: the world's group, and the robot's only if asked."""
    mask = np.ones(6, dtype=np.uint8)
    if not include_robot:
        mask[COLLISION.robot_group] = 0
    return mask


def cast(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    origin: np.ndarray,
    directions: np.ndarray,
    max_range: float,
    groups: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Cast unit `directions` (N, 3, world frame) from `origin`; returns distances [m] (NaN: no
    hit within max_range) and hit geom ids (-1: none)."""
    n = directions.shape[0]
    dist = np.empty(n)
    geomid = np.empty(n, dtype=np.int32)
    vec = np.ascontiguousarray(directions, dtype=np.float64).reshape(-1)
    mujoco.mj_multiRay(
        model,
        data,
        np.asarray(origin, dtype=np.float64),
        vec,
        groups,
        1,
        -1,
        geomid,
        dist,
        None,
        n,
        max_range,
    )
    miss = (geomid < 0) | (dist < 0) | (dist > max_range)
    dist[miss] = np.nan
    geomid[miss] = -1
    return dist, geomid


def hit_colors(model: mujoco.MjModel, geomid: np.ndarray) -> np.ndarray:
    """RGB uint8 colour of each hit geom (N, 3)."""
    return (np.clip(model.geom_rgba[geomid, :3], 0.0, 1.0) * 255.0 + 0.5).astype(np.uint8)


def site_frame(data: mujoco.MjData, site: int) -> tuple[np.ndarray, np.ndarray]:
    """World position (3,) and rotation matrix (3, 3) of a site."""
    return data.site_xpos[site].copy(), data.site_xmat[site].reshape(3, 3).copy()


def in_base(data: mujoco.MjData, base_body: int, pos: np.ndarray, rot: np.ndarray) -> np.ndarray:
    """4x4 transform base ← frame, from the kinematic chain (joint angles, not world truth)."""
    rb = data.xmat[base_body].reshape(3, 3)
    pb = data.xpos[base_body]
    t = np.eye(4)
    t[:3, :3] = rb.T @ rot
    t[:3, 3] = rb.T @ (pos - pb)
    return t
