"""Walking through the sim actor's robot interface: footsteps in, breakpoint events out, a stop in
mid-swing taking effect at the next double support, and a new footstep list resuming the walk."""

from __future__ import annotations

import asyncio
import math

import numpy as np

from bus.session import Bus, Subscription, wall_stamp
from domain.messages import (
    CommandAck,
    PoseStamped,
    SimTruth,
    StepTarget,
    StopCommand,
    WalkCommand,
    WalkPhase,
)
from sim.walking import patterns
from tests.integration.conftest import ActorProcesses, wait_alive


def walk_command(steps) -> WalkCommand:  # type: ignore[no-untyped-def]
    targets = []
    for s in steps:
        t = np.eye(4)
        t[:3, :3], t[:3, 3] = s.rotation, s.position
        targets.append(StepTarget(side=s.side, pose=t))
    return WalkCommand(stamp=wall_stamp(), command_id="w", steps=tuple(targets))


async def phase_until(sub: Subscription, log: list[WalkPhase], kind: str, timeout: float = 30.0) -> WalkPhase:
    async with asyncio.timeout(timeout):
        while True:
            phase = (await sub.get()).decode(WalkPhase)
            log.append(phase)
            if phase.phase == kind:
                return phase


async def test_stop_mid_swing_waits_for_double_support_then_a_new_walk_resumes(router: Bus,
                                                                               actors: ActorProcesses) -> None:
    phases = router.subscribe("robot/walk/phase", capacity=512)
    odometry = router.subscribe("state/odometry", latest_only=True)
    truths = router.subscribe("sim/truth/world", latest_only=True)
    actors.start("actors.sim", "sim", '{"scene": "flat"}')
    await wait_alive(router, "sim", timeout=60)
    await asyncio.sleep(1.0)
    ack = await router.request("rpc/robot/walk", walk_command(patterns.straight(2.0)), timeout=10, expected=CommandAck)
    assert ack.accepted
    log: list[WalkPhase] = []
    await phase_until(phases, log, "single")
    await asyncio.sleep(0.2)  # well inside the swing
    stop_ack = await router.request("rpc/robot/stop", StopCommand(stamp=wall_stamp(), reason="test"), timeout=10,
                                    expected=CommandAck)
    assert stop_ack.accepted
    after = len(log)
    await phase_until(phases, log, "standing")
    tail = [p.phase for p in log[after:]]
    assert tail[0] == "double" and "single" not in tail  # the swing finished, then it stood still
    await asyncio.sleep(0.5)
    stopped_at = (await odometry.get()).decode(PoseStamped)
    x, y = float(stopped_at.pose.position[0]), float(stopped_at.pose.position[1])
    assert x < 1.0  # it did not walk the whole 2 m
    resume = await router.request("rpc/robot/walk", walk_command(patterns.straight(0.4, start=(x, y, 0.0))),
                                  timeout=10, expected=CommandAck)
    assert resume.accepted
    await phase_until(phases, log, "single")
    await phase_until(phases, log, "standing")
    truth = (await truths.get()).decode(SimTruth)
    assert truth.base.position[2] > 0.8  # standing, not fallen
    end = (await odometry.get()).decode(PoseStamped)
    assert float(end.pose.position[0]) > x + 0.25
    assert math.isfinite(float(end.pose.position[1]))


async def test_robot_stop_halts_an_arm_motion_at_once(router: Bus, actors: ActorProcesses) -> None:
    from domain.messages import JointState, JointTrajectoryCommand

    joints = router.subscribe("sensor/joint_state", latest_only=True)
    actors.start("actors.sim", "sim", '{"scene": "flat"}')
    await wait_alive(router, "sim", timeout=60)
    await asyncio.sleep(1.0)
    ack = await router.request("rpc/robot/trajectory", JointTrajectoryCommand(
        stamp=wall_stamp(), command_id="arm", names=("arm_left_1_joint",), times_s=np.array([3.0]),
        positions=np.array([[-1.2]])), timeout=10, expected=CommandAck)
    assert ack.accepted

    async def shoulder() -> float:
        state = (await joints.get()).decode(JointState)
        return float(state.position[state.names.index("arm_left_1_joint")])

    await asyncio.sleep(1.0)
    before = await shoulder()
    await router.request("rpc/robot/stop", StopCommand(stamp=wall_stamp(), reason="test"), timeout=10,
                         expected=CommandAck)
    await asyncio.sleep(0.3)
    held = await shoulder()
    await asyncio.sleep(1.0)
    later = await shoulder()
    assert abs(later - held) < 0.02, f"the arm kept moving after the stop ({later - held:+.3f} rad)"
    assert held > -1.0 and held < before + 0.05  # it stopped on its way, well short of -1.2 rad
