"""Analytic leg IK against Pinocchio's forward kinematics, and the whole-body CoM placement."""

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from domain.robot import talos
from domain.robot.model import load_talos
from sim.walking.footstep import rotation_rpy
from sim.walking.leg_ik import leg_geometry, leg_ik
from sim.walking.wholebody import WholeBodyIK


@pytest.fixture(scope="module")
def robot():
    return load_talos()


@settings(max_examples=60, deadline=None)
@given(
    side=st.sampled_from(["left", "right"]),
    seed=st.integers(0, 10_000),
)
def test_ik_inverts_forward_kinematics(robot, side, seed):
    rng = np.random.default_rng(seed)
    g = leg_geometry(robot, side)
    model, data = robot.model, robot.model.createData()
    q = robot.neutral()
    q[:3] = rng.normal(size=3) * 0.2
    q[3:7] = pin.Quaternion(pin.exp3(rng.normal(size=3) * 0.3)).coeffs()
    angles = rng.uniform(g.lower + 0.05, g.upper - 0.05)
    angles[3] = rng.uniform(0.15, 2.2)  # away from the straight-knee singularity
    for name, a in zip(talos.LEG_JOINTS[side], angles, strict=True):
        q[robot.q_index(name)] = a
    pin.framesForwardKinematics(model, data, q)
    sole = data.oMf[robot.frame_id(talos.SOLE_FRAMES[side])]
    base = pin.XYZQUATToSE3(q[:7])
    sol, ok = leg_ik(g, base.translation, base.rotation, sole.translation, sole.rotation)
    assert ok
    np.testing.assert_allclose(sol, angles, atol=1e-8)


def test_out_of_reach_target_is_flagged_not_nan(robot):
    g = leg_geometry(robot, "left")
    sol, ok = leg_ik(g, np.zeros(3), np.eye(3), np.array([0.0, 0.085, -2.0]), np.eye(3))
    assert not ok
    assert np.isfinite(sol).all()


@settings(max_examples=20, deadline=None)
@given(dx=st.floats(-0.05, 0.05), dy=st.floats(-0.08, 0.08), yaw=st.floats(-0.3, 0.3))
def test_wholebody_puts_com_on_target_and_soles_on_their_poses(robot, dx, dy, yaw):
    ik = WholeBodyIK(robot)
    feet = {
        "left": (np.array([0.0, 0.085, 0.0]), rotation_rpy(0, 0, yaw)),
        "right": (np.array([0.0, -0.085, 0.0]), np.eye(3)),
    }
    posture = np.zeros(len(talos.ACTUATED_JOINTS))
    target = np.array([dx, dy, 0.87])
    q_act, base, com = ik.solve(target, rotation_rpy(0, 0, yaw / 2), feet, posture, np.array([0, 0, 1.0]))
    np.testing.assert_allclose(com, target, atol=2e-3)
    q = ik.configuration(q_act, base, rotation_rpy(0, 0, yaw / 2))
    data = robot.model.createData()
    pin.framesForwardKinematics(robot.model, data, q)
    for side, (p, r) in feet.items():
        m = data.oMf[robot.frame_id(talos.SOLE_FRAMES[side])]
        np.testing.assert_allclose(m.translation, p, atol=1e-6)
        np.testing.assert_allclose(m.rotation, r, atol=1e-6)
