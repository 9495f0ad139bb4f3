"""Addresses of TALOS' joints, actuators, sensors, sites and bodies inside a compiled MjModel."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from domain.robot import talos
from sim.errors import UnknownName
from sim.robot.build import LIMBS


def _id(model: mujoco.MjModel, kind: mujoco.mjtObj, name: str) -> int:
    i = mujoco.mj_name2id(model, kind, name)
    if i < 0:
        raise UnknownName(f"model has no {kind.name[6:].lower()} named {name!r}")
    return int(i)


@dataclass(frozen=True)
class RobotIndex:
    """Where the robot lives in an MjModel; joint arrays follow `talos.ACTUATED_JOINTS`.

    qadr/dadr: qpos/qvel address of each actuated joint; act: actuator id of each; lower/upper:
    joint limits [rad]; base_qadr/base_dadr: the free joint's addresses; sensors: name →
    (address, dimension) in sensordata; robot_bodies: ids of all robot bodies.
    """

    joints: tuple[str, ...]
    qadr: np.ndarray
    dadr: np.ndarray
    act: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    base_body: int
    base_qadr: int
    base_dadr: int
    sensors: dict[str, tuple[int, int]]
    sites: dict[str, int]
    robot_bodies: frozenset[int]

    @classmethod
    def of(cls, model: mujoco.MjModel) -> RobotIndex:
        """Look every robot element up by name; raises UnknownName if the model lacks one."""
        J, A = mujoco.mjtObj.mjOBJ_JOINT, mujoco.mjtObj.mjOBJ_ACTUATOR
        jids = [_id(model, J, j) for j in talos.ACTUATED_JOINTS]
        free = _id(model, J, "base_free")
        sensors: dict[str, tuple[int, int]] = {}
        for i in range(model.nsensor):
            sensors[model.sensor(i).name] = (int(model.sensor_adr[i]), int(model.sensor_dim[i]))
        site_names = ["imu", "head_camera", "laser"] + [f"ft:{limb}" for limb in LIMBS]
        site_names += [f"{k}:{s}" for k in ("hand", "sole") for s in ("left", "right")]
        sites = {n: _id(model, mujoco.mjtObj.mjOBJ_SITE, n) for n in site_names}
        base = _id(model, mujoco.mjtObj.mjOBJ_BODY, talos.BASE_FRAME)
        bodies = frozenset(b for b in range(model.nbody) if model.body_rootid[b] == base)
        return cls(
            joints=talos.ACTUATED_JOINTS,
            qadr=np.array([model.jnt_qposadr[j] for j in jids], dtype=np.int64),
            dadr=np.array([model.jnt_dofadr[j] for j in jids], dtype=np.int64),
            act=np.array([_id(model, A, j) for j in talos.ACTUATED_JOINTS], dtype=np.int64),
            lower=np.array([model.jnt_range[j][0] for j in jids]),
            upper=np.array([model.jnt_range[j][1] for j in jids]),
            base_body=base,
            base_qadr=int(model.jnt_qposadr[free]),
            base_dadr=int(model.jnt_dofadr[free]),
            sensors=sensors,
            sites=sites,
            robot_bodies=bodies,
        )

    def joint_index(self, name: str) -> int:
        """Position of a joint in ACTUATED_JOINTS; raises UnknownName naming the joint."""
        try:
            return self.joints.index(name)
        except ValueError:
            raise UnknownName(
                f"unknown joint {name!r} (not one of the robot's actuated joints)"
            ) from None

    def sensor(self, data: mujoco.MjData, name: str) -> np.ndarray:
        """A copy of one sensor's reading."""
        adr, dim = self.sensors[name]
        return data.sensordata[adr : adr + dim].copy()

    def joint_sensors(self, data: mujoco.MjData, prefix: str) -> np.ndarray:
        """All actuated joints' `jpos`, `jvel` or `jtau` readings, in ACTUATED_JOINTS order."""
        return data.sensordata[self.sensor_block(prefix)]

    def sensor_block(self, prefix: str) -> np.ndarray:
        """sensordata addresses of one per-joint sensor kind (`jpos`, `jvel`, `jtau`), cached."""
        cache = self.__dict__.setdefault("_blocks", {})
        if prefix not in cache:
            cache[prefix] = np.array(
                [self.sensors[f"{prefix}:{j}"][0] for j in self.joints], dtype=np.int64
            )
        return cache[prefix]
