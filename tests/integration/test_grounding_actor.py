"""The grounding actor on a real bus: tracked poses, joint states, odometry and wrist forces in;
the symbolic state of every tea-task atom out, changing when the bottle is lifted."""

from __future__ import annotations

import asyncio
import time

import numpy as np

from bus.session import Bus, wall_stamp
from domain.messages import JointState, ObjectPose, Pose, PoseStamped, SymbolState, Wrench
from domain.robot import talos
from tests.integration.conftest import ActorProcesses, wait_alive

BOTTLE_ON_TABLE = np.array([0.50, 0.22, 0.82])
CUP_ON_TABLE = np.array([0.50, -0.22, 0.765])


def publish_robot(bus: Bus, head: tuple[float, float] = (0.78, 0.0)) -> None:
    """The robot standing at the origin, its head (pitch, yaw [rad]) by default looking down at the table."""
    n = len(talos.ACTUATED_JOINTS)
    position = np.zeros(n)
    for joint, value in zip(talos.HEAD_JOINTS, head, strict=True):
        position[talos.ACTUATED_JOINTS.index(joint)] = value
    bus.put("sensor/joint_state", JointState(wall_stamp(), talos.ACTUATED_JOINTS, position, np.zeros(n), np.zeros(n)))
    bus.put("state/odometry", PoseStamped(wall_stamp(), "odom", "base_link", Pose(np.array([0.0, 0.0, 1.0]))))
    for side in ("left", "right"):
        bus.put(f"sensor/wrench/{side}_wrist", Wrench(wall_stamp(), f"{side}_wrist", "wrist", np.array([0.0, 0.0, -9.0]),
                                                   np.zeros(3)))


def publish_object(bus: Bus, name: str, position: np.ndarray, state: str = "tracking") -> None:
    bus.put(f"percept/object/{name}", ObjectPose(wall_stamp(), name, "world", Pose(position), np.eye(6) * 1e-4, state))


async def state_until(sub, predicate, timeout: float = 10.0) -> SymbolState:  # type: ignore[no-untyped-def]
    async with asyncio.timeout(timeout):
        while True:
            msg = (await sub.get()).decode(SymbolState)
            if predicate(dict(zip(msg.atoms, msg.values, strict=True))):
                return msg


async def test_lifting_the_bottle_changes_on_and_nothing_else(router: Bus, actors: ActorProcesses) -> None:
    states = router.subscribe("symbol/state", latest_only=True)
    actors.start("actors.grounding", "grounding", '{"rate_hz": 20.0}')
    await wait_alive(router, "grounding", timeout=30)
    for _ in range(25):  # the wrist baseline needs 20 samples
        publish_robot(router)
        publish_object(router, "plastic_bottle", BOTTLE_ON_TABLE)
        publish_object(router, "cup", CUP_ON_TABLE)
        await asyncio.sleep(0.03)
    first = await state_until(states, lambda v: v["(on plastic_bottle table)"] and v["(handempty larm)"])
    assert dict(zip(first.atoms, first.values, strict=True))["(poured plastic_bottle)"]
    for _ in range(10):
        publish_object(router, "plastic_bottle", BOTTLE_ON_TABLE + [0, 0, 0.25])
        await asyncio.sleep(0.05)
    lifted = await state_until(states, lambda v: not v["(on plastic_bottle table)"])
    values = dict(zip(lifted.atoms, lifted.values, strict=True))
    assert values["(on cup table)"] and values["(handempty rarm)"]
    for _ in range(10):  # a lost track does not fake the bottle's return
        publish_object(router, "plastic_bottle", BOTTLE_ON_TABLE, state="lost")
        await asyncio.sleep(0.05)
    await asyncio.sleep(0.3)
    latest = await state_until(states, lambda v: True)
    assert not dict(zip(latest.atoms, latest.values, strict=True))["(on plastic_bottle table)"]
    for _ in range(10):
        publish_object(router, "plastic_bottle", BOTTLE_ON_TABLE)
        await asyncio.sleep(0.05)
    await state_until(states, lambda v: v["(on plastic_bottle table)"])


async def test_a_track_out_of_the_cameras_view_is_not_evidence(router: Bus, actors: ActorProcesses) -> None:
    """The head turned away (yaw 1.3 rad): the bottle's track rising 25 cm does not take it off the
    table (out of view a track drifts); with the head back on the table the same track does, once
    it has had `view_settle_s` to settle."""
    states = router.subscribe("symbol/state", latest_only=True)
    actors.start("actors.grounding", "grounding", '{"rate_hz": 20.0}')
    await wait_alive(router, "grounding", timeout=30)
    for _ in range(25):
        publish_robot(router)
        publish_object(router, "plastic_bottle", BOTTLE_ON_TABLE)
        publish_object(router, "cup", CUP_ON_TABLE)
        await asyncio.sleep(0.03)
    await state_until(states, lambda v: v["(on plastic_bottle table)"])
    for _ in range(20):
        publish_robot(router, head=(0.78, 1.3))
        publish_object(router, "plastic_bottle", BOTTLE_ON_TABLE + [0, 0, 0.25])
        await asyncio.sleep(0.05)
    await asyncio.sleep(0.3)
    latest = await state_until(states, lambda v: True)
    assert dict(zip(latest.atoms, latest.values, strict=True))["(on plastic_bottle table)"], \
        "a track out of the camera's view took the bottle off the table"
    back = time.monotonic()

    async def stream() -> None:  # the robot's state streams on (the grounding's clock is its stamps)
        while True:
            publish_robot(router)
            publish_object(router, "plastic_bottle", BOTTLE_ON_TABLE + [0, 0, 0.25])
            await asyncio.sleep(0.05)

    streaming = asyncio.ensure_future(stream())
    try:
        await state_until(states, lambda v: not v["(on plastic_bottle table)"])
    finally:
        streaming.cancel()
    settled_after = time.monotonic() - back  # back in view, the track is given view_settle_s (3 s) to settle
    assert settled_after > 2.5, f"a track just back in view was evidence after {settled_after:.1f} s"
