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
    q = index.joint_sensors(data, "jpos") + rng.normal(0.0, noise.q, n)
    dq = index.joint_sensors(data, "jvel") + rng.normal(0.0, noise.dq, n)
    tau = index.joint_sensors(data, "jtau") + rng.normal(0.0, noise.tau, n)
    w, x, y, z = index.sensor(data, "imu:quat")
    small = rng.normal(0.0, noise.orientation, 3) / 2.0
    dquat = np.array([1.0, *small])
    quat = np.zeros(4)
    mujoco.mju_mulQuat(quat, np.array([w, x, y, z]), dquat)
    quat /= np.linalg.norm(quat)
    wrenches = {
        limb: (
            index.sensor(data, f"ft:{limb}:force") + rng.normal(0.0, noise.force, 3),
            index.sensor(data, f"ft:{limb}:torque") + rng.normal(0.0, noise.torque, 3),
        )
        for limb in LIMBS
    }
    return ProprioReading(
        time_s=float(data.time),
        q=q,
        dq=dq,
        tau=tau,
        imu_orientation=np.array([quat[1], quat[2], quat[3], quat[0]]),
        imu_gyro=index.sensor(data, "imu:gyro") + rng.normal(0.0, noise.gyro, 3),
        imu_accel=index.sensor(data, "imu:accel") + rng.normal(0.0, noise.accel, 3),
        wrenches=wrenches,
    )
