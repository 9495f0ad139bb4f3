"""The IK's reduced model: configuration mapping, tool frames, pair ranking, WLN weights."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from hypothesis import given, settings
from hypothesis import strategies as st
from ik_support import standing_q, tool_pose_full

from domain.ik import actuated_positions, frame_pose, load_ik_model
from domain.ik.joint_limits import limit_gradient, wln_weights
from domain.robot import talos
from domain.robot.model import load_talos


def test_reduced_model_keeps_legs_torso_arms() -> None:
    ik = load_ik_model()
    assert ik.model.nv == 6 + 12 + 2 + 14
    names = set(ik.model.names)
    assert "gripper_left_joint" not in names and "head_1_joint" not in names
    assert "arm_right_7_joint" in names and "leg_left_6_joint" in names


def test_reduce_expand_round_trip() -> None:
    ik = load_ik_model()
    q = standing_q()
    q[load_talos().q_index("gripper_left_joint")] = -0.4
    back = ik.expand(ik.reduce(q), q)
    assert np.array_equal(back, q)


def test_tool_frame_agrees_with_full_model() -> None:
    q = standing_q()
    for arm in ("left", "right"):
        a, b = frame_pose(q, arm), tool_pose_full(q, arm)
        assert np.allclose(a.homogeneous, b.homogeneous, atol=1e-9)


def test_pairs_rank_every_candidate_once_and_arm_pairs_first() -> None:
    ik = load_ik_model()
    assert len(set(ik.pairs)) == ik.n_pairs > 800
    geoms = ik.collision.geometryObjects
    for a, b in ik.pairs:
        assert geoms[a].parentJoint != geoms[b].parentJoint  # rigidly attached pairs are dropped
    arm = [any(n.startswith(("arm_", "gripper_", "wrist_")) for n in p) for p in ik.pair_names]
    first_non_arm = arm.index(False)
    assert all(arm[:first_non_arm]) and not any(arm[first_non_arm:])
    # mirror pairs sit next to each other near the top
    top = {frozenset(p) for p in ik.pair_names[:30]}
    mirror = {frozenset(n.replace("left", "@").replace("right", "left").replace("@", "right") for n in p) for p in top}
    assert len(top & mirror) >= 26


def test_pairs_closest_at_rest_are_considered_early() -> None:
    ik = load_ik_model()
    data = ik.model.createData()
    gdata = pin.GeometryData(ik.collision)
    pin.computeDistances(ik.model, data, ik.collision, gdata, ik.reduce(standing_q()))
    d = np.array([r.min_distance for r in gdata.distanceResults])
    arm = [k for k, p in enumerate(ik.pair_names) if any(n.startswith("arm_") for n in p)]
    closest_arm = min(arm, key=lambda k: d[k])
    assert closest_arm < 10


def test_actuated_positions_order() -> None:
    q = standing_q()
    pos = actuated_positions(q)
    assert pos.shape == (len(talos.ACTUATED_JOINTS),)
    assert pos[talos.ACTUATED_JOINTS.index("leg_left_4_joint")] == 0.7


@settings(max_examples=100, deadline=None)
@given(frac=st.floats(0.001, 0.999), frac2=st.floats(0.001, 0.999))
def test_limit_gradient_grows_towards_limits(frac: float, frac2: float) -> None:
    lo, hi = np.array([-1.0]), np.array([2.0])
    g1 = limit_gradient(lo + frac * (hi - lo), lo, hi)[0]
    g2 = limit_gradient(lo + frac2 * (hi - lo), lo, hi)[0]
    if abs(frac - 0.5) < abs(frac2 - 0.5) - 1e-9:
        assert g1 <= g2 + 1e-9
    assert g1 >= 0


@settings(max_examples=100, deadline=None)
@given(g=st.lists(st.floats(0, 1e5), min_size=3, max_size=3), p=st.lists(st.floats(0, 1e5), min_size=3, max_size=3))
def test_wln_weights_penalise_only_approaching_joints(g, p) -> None:
    g, p = np.array(g), np.array(p)
    w = wln_weights(g, p)
    assert np.all(w >= 1.0)
    assert np.all(w[g < p] == 1.0)
    assert np.allclose(w[g >= p], 1.0 + g[g >= p])
