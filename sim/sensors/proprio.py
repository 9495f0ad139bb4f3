"""Proprioception: joint encoders, joint torques, base IMU and the four F/T sensors, with seeded noise."""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import mujoco
import numpy as np

from sim.control.interface import ProprioReading
from sim.robot.build import LIMBS
from sim.robot.index import RobotIndex


@dataclass(frozen=True)
class ProprioNoise:
    """Standard deviations of additive Gaussian noise: joint position [rad], velocity [rad/s],
    torque [N m], gyro [rad/s], accelerometer [m/s^2], orientation [rad], force [N], torque [N m]."""

    q: float = 2e-5
    dq: float = 2e-3
    tau: float = 0.05
    gyro: float = 2e-3
    accel: float = 0.02
    orientation: float = 1e-4
    force: float = 0.3
    torque: float = 0.03


def read_proprio(
    index: RobotIndex, data: mujoco.MjData, rng: np.random.Generator, noise: ProprioNoise
) -> ProprioReading:
    """One noisy reading of the robot's own sensors (never ground truth of the world)."""
    n = len(index.joints)
    sd = data.sensordata
    block = _other_block(index)
    e = rng.standard_normal(3 * n + block.size)
    q = sd[index.sensor_block("jpos")] + noise.q * e[:n]
    dq = sd[index.sensor_block("jvel")] + noise.dq * e[n : 2 * n]
    tau = sd[index.sensor_block("jtau")] + noise.tau * e[2 * n : 3 * n]
    # block: IMU quaternion w x y z (4), gyro (3), accel (3), then force (3) and torque (3) per limb
    other = sd[block] + _other_sigma(noise, len(LIMBS)) * e[3 * n :]
    # the quaternion's slots carry no additive noise; their draws make a small rotation instead
    quat = np.zeros(4)
    small = np.array([1.0, *(noise.orientation / 2.0 * e[3 * n : 3 * n + 3])])
    mujoco.mju_mulQuat(quat, sd[block[:4]], small)
    quat /= np.linalg.norm(quat)
    wrenches = {}
    k = 10
    for limb in LIMBS:
        wrenches[limb] = (other[k : k + 3], other[k + 3 : k + 6])
        k += 6
    return ProprioReading(
        time_s=float(data.time),
        q=q,
        dq=dq,
        tau=tau,
        imu_orientation=np.array([quat[1], quat[2], quat[3], quat[0]]),
        imu_gyro=other[4:7],
        imu_accel=other[7:10],
        wrenches=wrenches,
    )


def _other_block(index: RobotIndex) -> np.ndarray:
    """sensordata addresses of the IMU (quat, gyro, accel) and the F/T sensors, cached on the index."""
    cache = index.__dict__.setdefault("_blocks", {})
    if "_other" not in cache:
        names = ["imu:quat", "imu:gyro", "imu:accel"]
        names += [f"ft:{limb}:{kind}" for limb in LIMBS for kind in ("force", "torque")]
        cache["_other"] = np.concatenate(
            [
                np.arange(index.sensors[m][0], index.sensors[m][0] + index.sensors[m][1])
                for m in names
            ]
        )
    return cache["_other"]


@lru_cache(maxsize=8)
def _other_sigma(noise: ProprioNoise, n_limbs: int) -> np.ndarray:
    """Noise sigma of each entry of the IMU and F/T block (the quaternion gets its own below)."""
    sigma = np.concatenate(
        [
            np.zeros(4),
            np.full(3, noise.gyro),
            np.full(3, noise.accel),
            np.tile(np.r_[np.full(3, noise.force), np.full(3, noise.torque)], n_limbs),
        ]
    )
    sigma.flags.writeable = False
    return sigma
