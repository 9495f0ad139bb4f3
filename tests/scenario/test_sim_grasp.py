"""A gripper closes on the water bottle and the bottle rises with the hand (arm moved by joint trajectories)."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from domain.robot import talos
from sim.world import SimWorld

GRASP_POINT_IN_HAND = np.array([0.0, 0.0, -0.13])
"""Between the open fingertips, in gripper_left_base_link [m]."""
_TILT = 0.4
SIDE_GRASP = np.array(
    [[np.cos(_TILT), 0, np.sin(_TILT)], [0, 1, 0], [-np.sin(_TILT), 0, np.cos(_TILT)]]
) @ np.column_stack([[0, 0, 1], [0, 1, 0], [-1, 0, 0]]).astype(float)
"""Hand axes in the world (columns) for a side grasp: fingers (-z) forward along world +x, tilted
0.4 rad down, closing along world y."""


def arm_ik(
    world: SimWorld, side: str, target: np.ndarray, rot: np.ndarray, q_start: np.ndarray
) -> np.ndarray:
    """Damped least-squares IK of one arm (7 joints) on a scratch copy of the world's kinematics."""
    m, ix = world.model, world.index
    d = mujoco.MjData(m)
    d.qpos[:] = world.data.qpos
    cols = [ix.joint_index(j) for j in talos.ARM_JOINTS[side]]
    qa, da = ix.qadr[cols], ix.dadr[cols]
    d.qpos[qa] = q_start
    hand = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, talos.HAND_FRAMES[side])
    jp, jr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    for _ in range(500):
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        rh = d.xmat[hand].reshape(3, 3)
        p = d.xpos[hand] + rh @ GRASP_POINT_IN_HAND
        # position, plus alignment of the hand's z (approach) and y (closing) axes with the target
        e_r = np.cross(rh[:, 2], rot[:, 2]) + 0.3 * np.cross(rh[:, 1], rot[:, 1])
        e = np.concatenate([target - p, 0.5 * e_r])
        if np.linalg.norm(e) < 1e-5:
            break
        mujoco.mj_jac(m, d, jp, jr, p, hand)
        jac = np.vstack([jp[:, da], jr[:, da]])
        dq = jac.T @ np.linalg.solve(jac @ jac.T + 1e-2 * np.eye(6), e)
        d.qpos[qa] = np.clip(d.qpos[qa] + dq, ix.lower[cols], ix.upper[cols])
    assert np.linalg.norm(target - p) < 5e-3, (
        f"IK missed the grasp target by {np.linalg.norm(target - p):.3f} m"
    )
    assert rh[:, 2] @ rot[:, 2] > 0.95, "IK could not align the hand"
    return d.qpos[qa].copy()


FLIP_ABOUT_APPROACH = np.diag([-1.0, -1.0, 1.0])
"""The same grasp turned half a turn about the approach axis (the right hand's mirror)."""


@pytest.mark.parametrize(
    ("side", "obj", "dz", "flip"),
    [("left", "plastic_bottle", 0.03, False), ("right", "cup", 0.025, True)],
)
def test_gripper_closes_on_the_object_and_it_rises_with_the_hand(
    side: str, obj: str, dz: float, flip: bool
) -> None:
    world = SimWorld("table", seed=0, robot_start=(0.1, 0.0, 0.0))  # base moved up to the table
    arm = talos.ARM_JOINTS[side]
    rot = SIDE_GRASP @ FLIP_ABOUT_APPROACH if flip else SIDE_GRASP
    world.run(0.5)
    p0 = np.array(world.truth().objects[obj].position)
    q_now = world.reference()[[world.index.joint_index(j) for j in arm]]
    pre = arm_ik(world, side, p0 + [-0.22, 0.0, dz], rot, q_now)
    at = arm_ik(world, side, p0 + [0.0, 0.0, dz], rot, pre)
    up = arm_ik(world, side, p0 + [0.0, 0.0, dz + 0.15], rot, at)
    end = world.command_trajectory(arm, [2.0, 3.5], [pre, at])
    world.run(end - world.time + 0.3)
    grasp_end = world.gripper(side, close=True)
    world.run(grasp_end - world.time + 0.4)
    truth = world.truth()
    before = np.array(truth.objects[obj].position)
    offset_before = before - np.array(truth.frames[f"hand:{side}"].position)
    end = world.command_trajectory(arm, [1.5], [up])
    world.run(end - world.time + 0.5)
    truth = world.truth()
    lifted = np.array(truth.objects[obj].position)
    offset_after = lifted - np.array(truth.frames[f"hand:{side}"].position)
    assert not truth.fallen
    assert lifted[2] - before[2] > 0.12, f"{obj} rose only {lifted[2] - before[2]:.3f} m"
    # it moved with the hand (the cup, held 7 mm below its rim, turns in the fingers by ~2.5 cm once as its weight comes on)
    assert np.linalg.norm(offset_after - offset_before) < 0.03
    # it stays in the hand, as long as a task holds it (a grasp, a second arm's reach and a pour)
    world.run(20.0)
    truth = world.truth()
    later = np.array(truth.objects[obj].position)
    assert later[2] - before[2] > 0.12
    crept = np.linalg.norm(later - np.array(truth.frames[f"hand:{side}"].position) - offset_after)
    assert crept < 0.01, f"{obj} crept {crept * 1e3:.1f} mm out of the fingers in 20 s"
    # and the hand lets go on the drop disturbance: the object falls
    world.disturb("drop", side=side)
    world.run(1.0)
    assert world.truth().objects[obj].position[2] < later[2] - 0.05


STANDOFF_M = 0.012
"""The executor's grasp_standoff_m: the grasp point is set this far short of the item's centre,
back along the approach (world -x here)."""


@pytest.mark.parametrize("error", [(0.015, 0.0, 0.0), (0.0, 0.015, 0.0), (0.0, -0.015, 0.0), (0.0, 0.0, -0.015)],
                         ids=["deep", "left", "right", "low"])
def test_a_grasp_short_of_the_centre_holds_the_bottle_despite_a_hand_15_mm_off(error: tuple[float, ...]) -> None:
    """Without the stand-off a hand 15 mm too deep, aside or low pushed the bottle over."""
    world = SimWorld("table", seed=0, robot_start=(0.1, 0.0, 0.0))
    arm = talos.ARM_JOINTS["left"]
    world.run(0.5)
    p0 = np.array(world.truth().objects["plastic_bottle"].position)
    aim = p0 + [-STANDOFF_M, 0.0, 0.03] + np.array(error)
    q_now = world.reference()[[world.index.joint_index(j) for j in arm]]
    pre = arm_ik(world, "left", aim + [-0.22, 0.0, 0.0], SIDE_GRASP, q_now)
    at = arm_ik(world, "left", aim, SIDE_GRASP, pre)
    up = arm_ik(world, "left", aim + [0.0, 0.0, 0.15], SIDE_GRASP, at)
    end = world.command_trajectory(arm, [2.0, 3.5], [pre, at])
    world.run(end - world.time + 0.3)
    world.run(world.gripper("left", close=True) - world.time + 0.4)
    end = world.command_trajectory(arm, [1.5], [up])
    world.run(end - world.time + 5.0)
    lifted = np.array(world.truth().objects["plastic_bottle"].position)
    assert lifted[2] - p0[2] > 0.12, f"the bottle rose only {lifted[2] - p0[2]:.3f} m"
