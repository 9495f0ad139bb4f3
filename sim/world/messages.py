"""SimWorld readings as the bus's message values (JointState, Imu, Wrench, PointCloud, PoseStamped),
stamped with robot time and wall time, so the sim actor only publishes them."""

from __future__ import annotations

import time

import numpy as np

from domain.messages import Imu, JointState, PointCloud, Pose, PoseStamped, Stamp, Wrench
from domain.robot import talos
from sim.control.interface import ProprioReading
from sim.robot.build import FT_BODIES, LIMBS
from sim.sensors.depth_camera import DepthImage
from sim.sensors.laser import ScanLine
from sim.world.truth import GroundTruth


def stamp(robot_time_s: float) -> Stamp:
    """A stamp at robot time `robot_time_s` [s], now on the wall clock."""
    return Stamp(robot_time_s=float(robot_time_s), wall_time_s=time.time())


def joint_state(reading: ProprioReading) -> JointState:
    """The joint encoders and torques of a reading."""
    return JointState(
        stamp(reading.time_s), talos.ACTUATED_JOINTS, reading.q, reading.dq, reading.tau
    )


def imu(reading: ProprioReading) -> Imu:
    """The base IMU of a reading (frame base_link)."""
    return Imu(
        stamp(reading.time_s),
        talos.BASE_FRAME,
        reading.imu_orientation,
        reading.imu_gyro,
        reading.imu_accel,
    )


def wrenches(reading: ProprioReading) -> list[Wrench]:
    """The four F/T sensors of a reading, each in its link's frame."""
    return [
        Wrench(
            stamp(reading.time_s),
            limb,
            FT_BODIES[limb],
            reading.wrenches[limb][0],
            reading.wrenches[limb][1],
        )
        for limb in LIMBS
    ]


def camera_cloud(image: DepthImage) -> PointCloud:
    """A depth image's points in the camera frame (`rgbd_link`, x forward, z up)."""
    return PointCloud(stamp(image.time_s), "rgbd_link", "head_camera", image.points, image.colors)


def laser_cloud(lines: list[ScanLine]) -> PointCloud | None:
    """Scan lines as one cloud in base_link, stamped with the last line's time (None if no line).
    Publish small batches (e.g. 0.1 s of lines) so each batch is placed with its own base pose."""
    if not lines:
        return None
    points = np.concatenate([ln.points for ln in lines])
    colors = np.concatenate([ln.colors for ln in lines])
    return PointCloud(stamp(lines[-1].time_s), talos.BASE_FRAME, "laser", points, colors)


def truth_base_pose(truth: GroundTruth) -> PoseStamped:
    """Ground-truth base pose (for `sim/truth/**` only)."""
    return PoseStamped(
        stamp(truth.time_s),
        "world",
        talos.BASE_FRAME,
        Pose(np.array(truth.base.position), np.array(truth.base.orientation)),
    )


def truth_object_poses(truth: GroundTruth) -> list[PoseStamped]:
    """Ground-truth pose of every scene object (for `sim/truth/object/<name>` only)."""
    return [
        PoseStamped(
            stamp(truth.time_s), "world", name, Pose(np.array(p.position), np.array(p.orientation))
        )
        for name, p in sorted(truth.objects.items())
    ]
