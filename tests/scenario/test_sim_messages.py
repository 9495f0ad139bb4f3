"""World readings become the bus's messages and survive the codec."""

from __future__ import annotations

import numpy as np

from bus.codec import decode, encode
from domain.messages import Imu, JointState, PointCloud, PoseStamped, Wrench
from domain.robot import talos
from sim.world import SimWorld
from sim.world import messages as M


def test_readings_as_messages_round_trip() -> None:
    world = SimWorld("table", seed=0, laser_on=True)
    world.run(0.3)
    reading = world.proprio()
    js = decode(encode(M.joint_state(reading)), JointState)
    assert js.names == talos.ACTUATED_JOINTS and np.allclose(js.position, reading.q)
    assert js.stamp.robot_time_s == world.time
    imu = decode(encode(M.imu(reading)), Imu)
    assert imu.frame == "base_link" and np.allclose(imu.orientation, reading.imu_orientation)
    wrenches = [decode(encode(w), Wrench) for w in M.wrenches(reading)]
    assert {w.limb for w in wrenches} == {"left_ankle", "right_ankle", "left_wrist", "right_wrist"}
    cam = decode(encode(M.camera_cloud(world.depth_camera())), PointCloud)
    assert cam.frame == "rgbd_link" and len(cam.points) > 100
    laser = M.laser_cloud(world.laser())
    assert (
        laser is not None
        and laser.frame == "base_link"
        and len(decode(encode(laser), PointCloud).points) > 100
    )
    assert M.laser_cloud([]) is None
    truth = world.truth()
    base = decode(encode(M.truth_base_pose(truth)), PoseStamped)
    assert np.allclose(base.pose.position, truth.base.position)
    names = [p.child for p in M.truth_object_poses(truth)]
    assert "plastic_bottle" in names and "cup" in names
