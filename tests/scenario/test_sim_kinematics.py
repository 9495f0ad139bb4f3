"""MuJoCo (sim.robot) and Pinocchio (domain.robot.model) agree on forward kinematics of soles and hands."""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from domain.robot import talos
from domain.robot.model import load_talos
from sim.robot import RobotIndex, build_robot_spec


@pytest.fixture(scope="module")
def mj() -> tuple[mujoco.MjModel, mujoco.MjData, RobotIndex]:
    model = build_robot_spec().compile()
    return model, mujoco.MjData(model), RobotIndex.of(model)


def test_joint_order_is_shared_and_every_actuated_joint_exists_in_both(mj) -> None:
    model, _, index = mj
    pmodel = load_talos().model
    assert index.joints == talos.ACTUATED_JOINTS
    for j in talos.ACTUATED_JOINTS:
        assert pmodel.existJointName(j)
        assert model.actuator(int(index.act[index.joint_index(j)])).name == j


@pytest.mark.parametrize("seed", range(8))
def test_feet_and_hands_agree_to_a_millimetre(mj, seed: int) -> None:
    model, data, index = mj
    robot = load_talos()
    pm = robot.model
    rng = np.random.default_rng(seed)
    # random base pose and random joint angles within limits, mimic joints included
    pos = rng.uniform(-1.0, 1.0, 3)
    quat_wxyz = rng.normal(size=4)
    quat_wxyz /= np.linalg.norm(quat_wxyz)
    mujoco.mj_resetData(model, data)
    data.qpos[index.base_qadr : index.base_qadr + 3] = pos
    data.qpos[index.base_qadr + 3 : index.base_qadr + 7] = quat_wxyz
    q_pin = pin.neutral(pm)
    q_pin[:3] = pos
    q_pin[3:7] = [*quat_wxyz[1:], quat_wxyz[0]]
    for j in range(model.njnt):
        name = model.joint(j).name
        if model.jnt_type[j] != mujoco.mjtJoint.mjJNT_HINGE:
            continue
        lo, hi = model.jnt_range[j]
        value = rng.uniform(lo, hi)
        data.qpos[model.jnt_qposadr[j]] = value
        q_pin[robot.q_index(name)] = value
    mujoco.mj_kinematics(model, data)
    pdata = pm.createData()
    pin.framesForwardKinematics(pm, pdata, q_pin)
    for frame in (*talos.SOLE_FRAMES.values(), *talos.HAND_FRAMES.values()):
        body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, frame)
        placement = pdata.oMf[robot.frame_id(frame)]
        assert np.linalg.norm(data.xpos[body] - placement.translation) < 1e-3, frame
        rot = data.xmat[body].reshape(3, 3)
        angle = np.linalg.norm(pin.log3(rot.T @ placement.rotation))
        assert angle < 1e-3, frame
