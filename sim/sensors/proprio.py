"""Proprioception: joint encoders, joint torques, base IMU and the four F/T sensors, with seeded noise."""

from __future__ import annotations

from dataclasses import dataclass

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
    e = rng.standard_normal(3 * n + 3 + 3 + 3 + 6 * len(LIMBS))
    q = sd[index.sensor_block("jpos")] + noise.q * e[:n]
    dq = sd[index.sensor_block("jvel")] + noise.dq * e[n : 2 * n]
    tau = sd[index.sensor_block("jtau")] + noise.tau * e[2 * n : 3 * n]
    k = 3 * n
    w, x, y, z = index.sensor(data, "imu:quat")
    dquat = np.array([1.0, *(noise.orientation / 2.0 * e[k : k + 3])])
    quat = np.zeros(4)
    mujoco.mju_mulQuat(quat, np.array([w, x, y, z]), dquat)
    quat /= np.linalg.norm(quat)
    gyro = index.sensor(data, "imu:gyro") + noise.gyro * e[k + 3 : k + 6]
    accel = index.sensor(data, "imu:accel") + noise.accel * e[k + 6 : k + 9]
    k += 9
    wrenches = {}
    for limb in LIMBS:
        wrenches[limb] = (
            index.sensor(data, f"ft:{limb}:force") + noise.force * e[k : k + 3],
            index.sensor(data, f"ft:{limb}:torque") + noise.torque * e[k + 3 : k + 6],
        )
        k += 6
    return ProprioReading(
        time_s=float(data.time),
        q=q,
        dq=dq,
        tau=tau,
        imu_orientation=np.array([quat[1], quat[2], quat[3], quat[0]]),
        imu_gyro=gyro,
        imu_accel=accel,
        wrenches=wrenches,
    )
