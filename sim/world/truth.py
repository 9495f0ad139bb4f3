"""Ground truth of the simulated world as plain values (for tests and benchmarks only)."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np


@dataclass(frozen=True)
class BodyPose:
    """A pose in the world frame: position [m] (3,) and quaternion (x, y, z, w)."""

    position: tuple[float, float, float]
    orientation: tuple[float, float, float, float]

    @classmethod
    def of_body(cls, data: mujoco.MjData, body: int) -> BodyPose:
        """World pose of a body."""
        w, x, y, z = data.xquat[body]
        return cls(
            tuple(float(v) for v in data.xpos[body]), (float(x), float(y), float(z), float(w))
        )

    @classmethod
    def of_site(cls, data: mujoco.MjData, site: int) -> BodyPose:
        """World pose of a site."""
        q = np.zeros(4)
        mujoco.mju_mat2Quat(q, data.site_xmat[site])
        return cls(
            tuple(float(v) for v in data.site_xpos[site]),
            (float(q[1]), float(q[2]), float(q[3]), float(q[0])),
        )

    def matrix(self) -> np.ndarray:
        """The 4x4 homogeneous transform world ← this frame."""
        x, y, z, w = self.orientation
        r = np.zeros(9)
        mujoco.mju_quat2Mat(r, np.array([w, x, y, z]))
        t = np.eye(4)
        t[:3, :3] = r.reshape(3, 3)
        t[:3, 3] = self.position
        return t


@dataclass(frozen=True)
class Contact:
    """One active contact: the two bodies' names, position [m], normal force [N] (>= 0)."""

    body1: str
    body2: str
    position: tuple[float, float, float]
    normal_force: float


@dataclass(frozen=True)
class GroundTruth:
    """The world as it really is at `time_s` [s]: robot base pose and velocity (the free joint's:
    linear [m/s] in the world frame, angular [rad/s] in the base frame), named object poses, robot frames (soles, hands, sensors),
    hinge angles [rad] of doors/handles/valves, masses [kg] of movable objects, contacts, and
    whether the robot has fallen (base below 0.6 m or tilted over 45 deg)."""

    time_s: float
    base: BodyPose
    base_velocity: tuple[float, float, float, float, float, float]
    objects: dict[str, BodyPose]
    frames: dict[str, BodyPose]
    hinges: dict[str, float]
    masses: dict[str, float]
    contacts: tuple[Contact, ...]
    cable_on_floor: bool
    fallen: bool
