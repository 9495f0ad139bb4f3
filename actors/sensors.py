"""The sensors actor: raw clouds from the robot into perception inputs. It places the head camera
and each laser batch in the world frame with the *estimated* base pose (state/odometry) and the
head's joint kinematics, crops the laser above shoulder height for mapping (thesis 4.5.1),
accumulates a laser sweep, voxel-downsamples on request, and publishes on percept/cloud/<sensor>
at the rates perception asks for (param/sensors). It never reads sim/truth/**.
"""

from __future__ import annotations

import math
from typing import Any, ClassVar

import numpy as np

from actors.base import Actor
from actors.runner import main_for
from bus import keys as K
from bus.session import wall_stamp
from domain.messages import JointState, PointCloud, PoseStamped
from domain.perception.clouds import (
    SweepAccumulator,
    TimedHistory,
    crop_above,
    pose_matrix,
    transform,
)
from domain.robot.kinematics import configuration
from domain.robot.model import load_talos
from domain.tracking.voxel import voxel_downsample

CAMERA_FRAME = "rgbd_link"


class SensorsActor(Actor):
    """Publishes percept/cloud/head_camera and percept/cloud/laser (world frame)."""

    DEFAULT_PARAMS: ClassVar[dict[str, Any]] = {
        "camera_hz": 5.0,
        "laser_hz": 2.0,
        "camera_voxel_m": 0.0,
        "laser_voxel_m": 0.02,
        "crop_height_m": 1.4,
        "sweep_s": 3.0,
    }

    async def setup(self) -> None:
        self.robot = await self.run_blocking(load_talos)
        self.poses = TimedHistory()
        self.joint_positions = TimedHistory(horizon_s=2.0)  # by robot time: the camera placed as it was
        self.sweep = SweepAccumulator(float(self.params["sweep_s"]))
        self.joints: JointState | None = None
        self.last_camera = -math.inf
        self._camera = self.publisher(K.PERCEPT_CLOUD.format(sensor="head_camera"), high_rate=True)
        self._laser = self.publisher(K.PERCEPT_CLOUD.format(sensor="laser"), high_rate=True)
        self.subscribe(K.ODOMETRY, PoseStamped, self._on_odometry, capacity=256)
        self.subscribe(K.SENSOR_JOINT_STATE, JointState, self._on_joints, latest_only=True)
        self.subscribe(K.SENSOR_RAW_CLOUD.format(sensor="head_camera"), PointCloud, self._on_camera, latest_only=True)
        self.subscribe(K.SENSOR_RAW_CLOUD.format(sensor="laser"), PointCloud, self._on_laser, capacity=64)
        self.every(1.0 / float(self.params["laser_hz"]), self._publish_sweep, name="sweep")

    def _on_odometry(self, odometry: PoseStamped) -> None:
        self.poses.add(odometry.stamp.robot_time_s, pose_matrix(odometry.pose.position, odometry.pose.orientation))

    def _on_joints(self, joints: JointState) -> None:
        self.joints = joints
        self.joint_positions.add(joints.stamp.robot_time_s, np.asarray(joints.position, dtype=float))

    def _on_laser(self, cloud: PointCloud) -> None:
        base = self.poses.at(cloud.stamp.robot_time_s)
        if base is None:
            self.counters["clouds_without_pose"] += 1
            return
        points = transform(cloud.points, base)
        points, colors = crop_above(points, np.asarray(cloud.colors), float(self.params["crop_height_m"]))
        self.sweep.add(cloud.stamp.robot_time_s, points, colors)

    def _publish_sweep(self) -> None:
        points, colors = self.sweep.cloud()
        if not len(points):
            return
        size = float(self.params["laser_voxel_m"])
        if size > 0:
            p, c = voxel_downsample(points, colors, size)
            points, colors = p.astype(np.float32), np.clip(c, 0, 255).astype(np.uint8)
        self._laser.put(PointCloud(stamp=wall_stamp(self.joints.stamp.robot_time_s if self.joints else None),
                                   frame="world", sensor="laser", points=points, colors=colors))

    async def _on_camera(self, cloud: PointCloud) -> None:
        now = cloud.stamp.robot_time_s
        if now - self.last_camera < 1.0 / float(self.params["camera_hz"]) - 1e-6:
            return
        base, positions = self.poses.at(now), self.joint_positions.at(now)
        if base is None or positions is None or self.joints is None:
            self.counters["clouds_without_pose"] += 1
            return
        self.last_camera = now
        if len(positions) != len(self.joints.names):
            self.counters["clouds_without_pose"] += 1  # the joint set changed: no state of the cloud's time
            return
        self.counters["camera_clouds"] += 1
        if self.counters["camera_clouds"] % 100 == 1:  # how far the latest joint state is ahead of the image
            self.log.info("camera_placed", clouds=self.counters["camera_clouds"],
                          latest_joints_ahead_s=round(self.joints.stamp.robot_time_s - now, 4))
        world_points, origin = await self.run_blocking(self._place_camera, cloud, base, self.joints.names, positions)
        colors = np.asarray(cloud.colors)
        size = float(self.params["camera_voxel_m"])
        if size > 0:
            p, c = voxel_downsample(world_points, colors, size)
            world_points, colors = p.astype(np.float32), np.clip(c, 0, 255).astype(np.uint8)
        self._camera.put(PointCloud(stamp=cloud.stamp, frame="world", sensor="head_camera", points=world_points,
                                    colors=colors, origin=origin))

    def _place_camera(self, cloud: PointCloud, base: np.ndarray, names: tuple[str, ...],
                      positions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The cloud in the world frame and the camera's origin [m], from the base pose and the
        joint positions [rad] of the cloud's time."""
        import pinocchio as pin

        q = configuration(self.robot, names, positions, np.zeros(3), np.array([0, 0, 0, 1.0]))
        data = self.robot.model.createData()
        pin.framesForwardKinematics(self.robot.model, data, q)
        camera_in_world = base @ data.oMf[self.robot.frame_id(CAMERA_FRAME)].homogeneous
        return transform(cloud.points, camera_in_world), camera_in_world[:3, 3].copy()


if __name__ == "__main__":
    main_for(SensorsActor)
