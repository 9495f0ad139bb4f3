"""The tracker actor in the running system: sim → sensors → tracker. The robot looks at the table,
the bottle is found in a first view, followed while a person slides it, reported Stable when it is
still; ground truth is read by the test only."""

from __future__ import annotations

import asyncio

import numpy as np
import pytest

from bus.errors import ServiceError
from bus.session import Bus, Subscription, wall_stamp
from domain.messages import (
    CommandAck,
    Disturbance,
    JointTrajectoryCommand,
    ObjectPose,
    SimTruth,
    TrackRequest,
)
from tests.integration.conftest import ActorProcesses, wait_alive


async def next_pose(sub: Subscription, timeout: float = 20.0, where=lambda p: True) -> ObjectPose:  # type: ignore[no-untyped-def]
    async with asyncio.timeout(timeout):
        while True:
            pose = (await sub.get()).decode(ObjectPose)
            if where(pose):
                return pose


async def test_bottle_found_followed_while_slid_and_stable_when_still(router: Bus, actors: ActorProcesses) -> None:
    actors.start("actors.sim", "sim", '{"scene": "table", "robot_start": [-0.4, 0.0, 0.0], "rates": {"camera": 10.0}}')
    actors.start("actors.sensors", "sensors", '{"camera_hz": 10.0}')
    actors.start("actors.tracker", "tracker")
    poses = router.subscribe("percept/object/plastic_bottle", capacity=1024)
    truths = router.subscribe("sim/truth/world", latest_only=True)
    for name in ("sim", "sensors", "tracker"):
        await wait_alive(router, name, timeout=60)
    look = await router.request("rpc/robot/trajectory", JointTrajectoryCommand(
        stamp=wall_stamp(), command_id="look", names=("head_1_joint", "head_2_joint"), times_s=np.array([1.0]),
        positions=np.array([[0.75, 0.24]])), timeout=10, expected=CommandAck)
    await asyncio.sleep(1.5)
    with pytest.raises(ServiceError, match="options.initial"):
        await router.request("rpc/tracker/track", TrackRequest(stamp=wall_stamp(), name="plastic_bottle",
                                                               options={"initial": [1, 2]}), timeout=10)
    ack = await router.request("rpc/tracker/track", TrackRequest(stamp=wall_stamp(), name="plastic_bottle",
                                                                 options={"near": [0.5, 0.22, 0.82]}),
                               timeout=10, expected=CommandAck)
    assert ack.accepted and look.accepted

    def error(pose: ObjectPose, truth: SimTruth) -> float:
        return float(np.linalg.norm(np.asarray(pose.pose.position) - np.asarray(truth.objects["plastic_bottle"].position)))

    first = await next_pose(poses, timeout=30)
    assert first.state in ("tracking", "stable")
    for _ in range(10):  # settle
        await next_pose(poses)
    truth = (await truths.get()).decode(SimTruth)
    assert error(await next_pose(poses), truth) < 0.02
    for _ in range(10):  # a person slides the bottle 10 cm, 1 cm at a time
        await router.request("rpc/sim/disturb", Disturbance(stamp=wall_stamp(), kind="slide",
                                                            args={"object": "plastic_bottle", "dx": 0.0, "dy": -0.01}),
                             timeout=10)
        await asyncio.sleep(0.15)
    await asyncio.sleep(1.5)
    truth = (await truths.get()).decode(SimTruth)
    after = await next_pose(poses, where=lambda p: p.stamp.robot_time_s > truth.stamp.robot_time_s)
    assert after.state != "lost"
    assert error(after, truth) < 0.03
    # held Stable frames repeat the estimate without weighing any particle (no timing asserted here:
    # compute times are measured by bench/tracker.py)
    held = await next_pose(poses, timeout=30, where=lambda p: p.state == "stable" and p.particles == 0)
    assert error(held, (await truths.get()).decode(SimTruth)) < 0.03
