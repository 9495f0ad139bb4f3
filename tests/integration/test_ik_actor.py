"""The IK actor on a real bus: the latest joint state and odometry in, timed arm trajectories with
predicted quality out; unreachable targets and bad requests answered clearly."""

from __future__ import annotations

import asyncio

import numpy as np
import pinocchio as pin
import pytest

from bus.errors import ServiceError
from bus.session import Bus, wall_stamp
from domain.ik import frame_pose
from domain.messages import ArmMotionPlan, ArmMotionRequest, JointState, Pose, PoseStamped
from domain.robot import talos
from domain.robot.kinematics import configuration
from domain.robot.model import load_talos
from tests.integration.conftest import ActorProcesses, wait_alive

BASE = np.array([0.0, 0.0, 1.02])


def half_sitting() -> np.ndarray:
    robot = load_talos()
    q = robot.neutral()
    return np.array([q[robot.q_index(j)] for j in talos.ACTUATED_JOINTS])


def quat(rotation: np.ndarray) -> np.ndarray:
    return pin.Quaternion(rotation).coeffs()  # x, y, z, w


async def publish_state(bus: Bus, positions: np.ndarray) -> None:
    n = len(positions)
    for _ in range(3):
        bus.put("sensor/joint_state", JointState(wall_stamp(), talos.ACTUATED_JOINTS, positions, np.zeros(n), np.zeros(n)))
        bus.put("state/odometry", PoseStamped(wall_stamp(), "odom", "base_link", Pose(BASE)))
        await asyncio.sleep(0.1)


async def ask(bus: Bus, target: pin.SE3, kind: str = "reach", **params) -> ArmMotionPlan:  # type: ignore[no-untyped-def]
    request = ArmMotionRequest(stamp=wall_stamp(), arm="left", kind=kind,
                               target=Pose(target.translation, quat(target.rotation)), params=params)
    return await bus.request("rpc/ik/plan", request, timeout=20.0, expected=ArmMotionPlan)


async def test_reach_is_planned_from_the_latest_state_and_lands_on_target(router: Bus, actors: ActorProcesses) -> None:
    actors.start("actors.ik", "ik")
    await wait_alive(router, "ik", timeout=60)
    joints = half_sitting()
    await publish_state(router, joints)
    robot = load_talos()
    q0 = configuration(robot, talos.ACTUATED_JOINTS, joints, BASE, np.array([0, 0, 0, 1.0]))
    start = frame_pose(q0, "left")
    target = pin.SE3(start.rotation, start.translation + np.array([0.12, 0.0, 0.05]))
    plan = await ask(router, target)
    assert plan.feasible, plan.reason
    assert plan.duration_s > 0 and plan.times_s[-1] == pytest.approx(plan.duration_s)
    assert 0 < plan.quality <= 1 and plan.compute_time_s > 0
    final = dict(zip(talos.ACTUATED_JOINTS, joints, strict=True))
    final.update(zip(plan.names, plan.positions[-1], strict=True))
    q_end = configuration(robot, talos.ACTUATED_JOINTS, np.array([final[j] for j in talos.ACTUATED_JOINTS]), BASE,
                          np.array([0, 0, 0, 1.0]))
    reached = frame_pose(q_end, "left")
    assert np.linalg.norm(reached.translation - target.translation) < 0.005
    assert np.linalg.norm(pin.log3(reached.rotation.T @ target.rotation)) < np.radians(2)


async def test_unreachable_and_bad_requests_are_answered_clearly(router: Bus, actors: ActorProcesses) -> None:
    actors.start("actors.ik", "ik")
    await wait_alive(router, "ik", timeout=60)
    far = pin.SE3(np.eye(3), np.array([2.0, 0.5, 1.0]))
    early = await ask(router, far)
    assert not early.feasible and "no robot state" in early.reason
    await publish_state(router, half_sitting())
    unreachable = await ask(router, far)
    assert not unreachable.feasible and "best residual" in unreachable.reason
    assert unreachable.reason.split(":")[0] in ("unreachable", "balance")
    with pytest.raises(ServiceError, match="unknown motion kind"):
        await ask(router, far, kind="juggle")
    with pytest.raises(ServiceError, match="n_collision"):
        await ask(router, far, n_collision=-3)
    with pytest.raises(ServiceError, match="speed"):
        await ask(router, far, speed=5.0)
    with pytest.raises(ServiceError, match="obstacles_for must be one of all, held"):
        await ask(router, far, obstacles_for="links")
