"""A whole-body IK trajectory executed in the MuJoCo sim reaches its target (feet stay, robot stands).

The plan is made from the robot's own state only (proprioceptive joint angles, base placed so
that the feet midpoint is the origin of the robot's foot frame); ground truth is used only to
check where the hand really went.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from domain.ik import (
    TOOL_OFFSET_M,
    IkParams,
    LinePath,
    TrajectoryProblem,
    frame_pose,
)
from domain.motion_quality.motion_plan import plan_motion
from domain.robot import talos
from domain.robot.model import load_talos
from sim.world import SimWorld


def foot_frame_state(joints: np.ndarray) -> np.ndarray:
    """Full configuration from actuated joint angles, base placed so the soles' midpoint is the origin."""
    robot = load_talos()
    q = robot.neutral()
    for name, value in zip(talos.ACTUATED_JOINTS, joints, strict=True):
        q[robot.q_index(name)] = value
    data = robot.model.createData()
    pin.framesForwardKinematics(robot.model, data, q)
    soles = [data.oMf[robot.frame_id(talos.SOLE_FRAMES[s])] for s in ("left", "right")]
    mid = pin.SE3.Interpolate(soles[0], soles[1], 0.5)
    base = mid.inverse() * data.oMf[robot.frame_id(talos.BASE_FRAME)]
    q[:7] = pin.SE3ToXYZQUAT(base)
    return q


def truth_in_foot_frame(world: SimWorld, arm: str) -> pin.SE3:
    tr = world.truth()
    soles = [pin.SE3(tr.frames[f"sole:{s}"].matrix()) for s in ("left", "right")]
    mid = pin.SE3.Interpolate(soles[0], soles[1], 0.5)
    hand = pin.SE3(tr.frames[f"hand:{arm}"].matrix()) * pin.SE3(np.eye(3), np.array(TOOL_OFFSET_M))
    return mid.inverse() * hand


@pytest.mark.parametrize("arm, offset", [("left", (0.15, -0.05, 0.15)), ("right", (0.2, 0.05, 0.1))])
def test_planned_reach_executed_in_sim_reaches_the_target(arm: str, offset: tuple[float, float, float]) -> None:
    world = SimWorld("flat", seed=0)
    world.run(0.5)
    q0 = foot_frame_state(world.proprio().q)
    start = frame_pose(q0, arm)
    target = pin.SE3(start.rotation, start.translation + np.array(offset))
    plan = plan_motion(TrajectoryProblem(arm, LinePath(start, target), q0), IkParams(n_collision=30, n_traj=6), 0.3)
    assert plan.feasible, plan.message
    end = world.command_trajectory(plan.joints, plan.times_s, plan.positions)
    world.run(end - world.time + 1.0)

    truth = world.truth()
    assert not truth.fallen
    reached = truth_in_foot_frame(world, arm)
    error = np.linalg.norm(reached.translation - target.translation)
    moved = np.linalg.norm(target.translation - start.translation)
    assert error < 0.02, f"hand is {error * 1e3:.1f} mm from the target after a {moved * 1e3:.0f} mm reach"
    angle = np.linalg.norm(pin.log3(reached.rotation.T @ target.rotation))
    assert angle < np.radians(3)
