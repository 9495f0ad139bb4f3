"""The sim and sensors actors on a real bus: the robot stands and streams, commands are checked,
disturbances show in ground truth, and world-frame clouds come from the estimated pose."""

from __future__ import annotations

import asyncio

import numpy as np
import pytest

from bus.errors import ServiceError
from bus.session import Bus, Subscription, wall_stamp
from domain.messages import (
    CommandAck,
    Disturbance,
    DisturbanceAck,
    GripperCommand,
    JointTrajectoryCommand,
    PointCloud,
    PoseStamped,
    SimTruth,
)
from tests.integration.conftest import ActorProcesses, wait_alive

TABLE_TOP_Z = 0.72


async def latest(sub: Subscription, cls: type, timeout: float = 20.0, where=lambda m: True):  # type: ignore[no-untyped-def]
    async with asyncio.timeout(timeout):
        while True:
            msg = (await sub.get()).decode(cls)
            if where(msg):
                return msg


@pytest.fixture
async def sim(router: Bus, actors: ActorProcesses):  # type: ignore[no-untyped-def]
    actors.start("actors.sim", "sim", '{"scene": "table"}')
    actors.start("actors.sensors", "sensors")
    await wait_alive(router, "sim", timeout=60)
    await wait_alive(router, "sensors", timeout=60)
    return router


async def test_robot_interface_disturbances_and_world_clouds(sim: Bus) -> None:
    truths = sim.subscribe("sim/truth/world", latest_only=True)
    odometry = sim.subscribe("state/odometry", latest_only=True)
    camera = sim.subscribe("percept/cloud/head_camera", latest_only=True)
    before = await latest(truths, SimTruth)
    bottle = np.array(before.objects["plastic_bottle"].position)
    # the odometry is an estimate, close to but not read from the truth
    estimate = await latest(odometry, PoseStamped)
    assert np.linalg.norm(np.array(estimate.pose.position[:2]) - np.array(before.base.position[:2])) < 0.05

    # a disturbance is acknowledged and shows in ground truth
    ack = await sim.request("rpc/sim/disturb", Disturbance(stamp=wall_stamp(), kind="slide",
                                                           args={"object": "plastic_bottle", "dx": 0.1, "dy": 0.0}),
                            timeout=10, expected=DisturbanceAck)
    after = await latest(truths, SimTruth, where=lambda t: t.stamp.robot_time_s > ack.time_s + 0.1)
    moved = np.array(after.objects["plastic_bottle"].position) - bottle
    assert abs(moved[0] - 0.1) < 0.02 and abs(moved[1]) < 0.02

    # bad commands get clear errors; good ones are acknowledged
    with pytest.raises(ServiceError, match="ghost"):
        await sim.request("rpc/sim/disturb", Disturbance(stamp=wall_stamp(), kind="slide",
                                                         args={"object": "ghost", "dx": 0.1, "dy": 0.0}), timeout=10)
    with pytest.raises(ServiceError, match="no_such_joint"):
        await sim.request("rpc/robot/trajectory", JointTrajectoryCommand(
            stamp=wall_stamp(), command_id="t1", names=("no_such_joint",), times_s=np.array([1.0]),
            positions=np.array([[0.1]])), timeout=10)
    ok = await sim.request("rpc/robot/gripper", GripperCommand(stamp=wall_stamp(), command_id="g1", side="left",
                                                               close=True), timeout=10, expected=CommandAck)
    assert ok.accepted

    # look down at the table; the camera cloud in the world frame has the table top where it is
    look = await sim.request("rpc/robot/trajectory", JointTrajectoryCommand(
        stamp=wall_stamp(), command_id="look", names=("head_1_joint",), times_s=np.array([0.5]),
        positions=np.array([[0.7]])), timeout=10, expected=CommandAck)
    cloud = await latest(camera, PointCloud, where=lambda c: c.stamp.robot_time_s > (look.ends_at_s or 0) + 0.5)
    pts = np.asarray(cloud.points)
    top = pts[(np.abs(pts[:, 2] - TABLE_TOP_Z) < 0.05) & (pts[:, 0] > 0.45) & (pts[:, 0] < 0.95)
              & (np.abs(pts[:, 1]) < 0.5)]
    assert len(top) > 100
    assert abs(float(np.median(top[:, 2])) - TABLE_TOP_Z) < 0.02


async def test_the_camera_cloud_is_placed_with_the_joint_state_of_its_time(router: Bus, actors: ActorProcesses) -> None:
    """The sensors actor alone: joint states with the head turned 0 and 0.5 rad, the later one
    received before the image taken at the earlier time; the world-frame cloud is placed with the
    head as it was when the image was taken, not as it is now."""
    import pinocchio as pin

    from domain.messages import JointState, Pose
    from domain.perception.clouds import pose_matrix, transform
    from domain.robot.kinematics import configuration
    from domain.robot.model import load_talos

    clouds = router.subscribe("percept/cloud/head_camera", latest_only=True)
    actors.start("actors.sensors", "sensors")
    await wait_alive(router, "sensors", timeout=60)
    names, base = ("head_1_joint", "head_2_joint"), Pose(np.array([0.3, -0.1, 1.0]), np.array([0.0, 0.0, 0.0, 1.0]))
    then, now = 10.0, 10.3
    for t in np.arange(then - 0.2, now + 0.05, 0.05):
        router.put("state/odometry", PoseStamped(stamp=wall_stamp(float(t)), frame="world", child="base_link", pose=base))
    turned = {then: np.array([0.0, 0.2]), now: np.array([0.5, 0.2])}
    for t in (then, now):
        router.put("sensor/joint_state", JointState(stamp=wall_stamp(t), names=names, position=turned[t],
                                                    velocity=np.zeros(2), effort=np.zeros(2)))
        await asyncio.sleep(0.2)  # each state handled before the next (the subscription keeps the latest)
    points = np.array([[0.0, 0.0, 1.0], [0.1, -0.05, 1.5], [-0.2, 0.1, 2.0]], dtype=np.float32)
    raw = PointCloud(stamp=wall_stamp(then), frame="rgbd_link", sensor="head_camera", points=points,
                     colors=np.full((3, 3), 200, dtype=np.uint8))
    async with asyncio.timeout(20):
        while True:
            router.put("sensor/raw/head_camera", raw)
            try:
                async with asyncio.timeout(1.0):
                    placed = (await clouds.get()).decode(PointCloud)
                break
            except TimeoutError:
                continue
    robot = load_talos()

    def expected(head: np.ndarray) -> np.ndarray:
        data = robot.model.createData()
        pin.framesForwardKinematics(robot.model, data, configuration(robot, names, head, np.zeros(3),
                                                                     np.array([0, 0, 0, 1.0])))
        camera = pose_matrix(base.position, base.orientation) @ data.oMf[robot.frame_id("rgbd_link")].homogeneous
        return transform(points, camera)

    assert placed.stamp.robot_time_s == then
    then_error = float(np.max(np.abs(placed.points - expected(turned[then]))))
    now_error = float(np.max(np.abs(placed.points - expected(turned[now]))))
    assert then_error < 1e-4, f"placed {then_error * 1e3:.1f} mm off the camera of the image's time"
    assert now_error > 0.1, "the two head turns place the cloud alike: the test shows nothing"
