"""Items held in the hands as IK collision bodies; the walking controller's balance model (upright
pelvis, CoM held) and a still torso."""

from __future__ import annotations

import coal
import numpy as np
import pinocchio as pin
import pytest
from ik_support import full_fk, standing_q

from domain.execution.geometry import ITEMS, nominal_hold, side_grasp
from domain.ik import (
    BoxObstacle,
    HeldItem,
    IkInputError,
    IkParams,
    Infeasibility,
    ReachProblem,
    frame_pose,
    load_ik_model,
    solve_reach,
)
from domain.ik.held import OWN_ARM_JOINTS
from domain.robot import talos

WALKER = IkParams(com_mode="hold", upright_base=True, max_base_shift_m=0.06)
BOTTLE_AT = np.array([0.42, 0.15, 0.95])
CUP_AT = np.array([0.42, -0.15, 0.9])


def held(name: str, side: str) -> HeldItem:
    offset, rotation = nominal_hold(ITEMS[name], side)
    return HeldItem(side, ITEMS[name].radius_m, ITEMS[name].half_height_m, pin.SE3(rotation, offset), name)


def tool_holding(name: str, side: str, centre: np.ndarray) -> pin.SE3:
    """The tool pose that holds the item (nominal side grasp) with its centre at `centre`."""
    return pin.SE3(side_grasp(centre, ITEMS[name], side, np.zeros(2)))


@pytest.fixture(scope="module")
def holding() -> np.ndarray:
    """Standing with the bottle held in the left hand and the cup in the right, ~30 cm apart (the
    cup's reach turns the torso, which moves the bottle hand a little)."""
    q = standing_q()
    for name, side, centre in (("plastic_bottle", "left", BOTTLE_AT), ("cup", "right", CUP_AT)):
        r = solve_reach(ReachProblem(side, tool_holding(name, side, centre), q), WALKER)
        assert r.feasible, r.message
        q = r.q
    return q


def centre_of(q: np.ndarray, item: HeldItem) -> np.ndarray:
    return (frame_pose(q, item.arm) * item.in_tool).translation


def item_clearance(q: np.ndarray, items: tuple[HeldItem, ...]) -> float:
    """Independent check: the smallest distance of a held item to a body hull not of its own
    wrist and hand, or to the other item [m] (full-model kinematics for the tool poses)."""
    ik = load_ik_model()
    data = ik.model.createData()
    gdata = pin.GeometryData(ik.collision)
    pin.framesForwardKinematics(ik.model, data, ik.reduce(q))
    pin.updateGeometryPlacements(ik.model, data, ik.collision, gdata)
    model, full = full_fk(q)
    poses = []
    for item in items:
        hand = full.oMf[model.getFrameId(talos.HAND_FRAMES[item.arm])]
        poses.append(hand * pin.SE3(np.eye(3), np.array([0.0, 0.0, -0.13])) * item.in_tool)
    best = np.inf
    request = coal.DistanceRequest()
    for i, (item, pose) in enumerate(zip(items, poses, strict=True)):
        shape = coal.Cylinder(item.radius_m, 2 * item.half_height_m)
        tf = coal.Transform3s(pose.rotation, pose.translation)
        own = {ik.model.getJointId(n.format(arm=item.arm)) for n in OWN_ARM_JOINTS}
        for k, obj in enumerate(ik.collision.geometryObjects):
            if obj.parentJoint in own:
                continue
            m = gdata.oMg[k]
            best = min(best, coal.distance(shape, tf, obj.geometry, coal.Transform3s(m.rotation, m.translation), request,
                                           coal.DistanceResult()))
        for other, other_pose in zip(items[i + 1:], poses[i + 1:], strict=True):
            best = min(best, coal.distance(shape, tf, coal.Cylinder(other.radius_m, 2 * other.half_height_m),
                                           coal.Transform3s(other_pose.rotation, other_pose.translation), request,
                                           coal.DistanceResult()))
    return float(best)


def test_a_cup_brought_onto_the_bottle_is_refused_naming_both_items(holding: np.ndarray) -> None:
    items = (held("plastic_bottle", "left"), held("cup", "right"))
    target = tool_holding("cup", "right", centre_of(holding, items[0]) + np.array([0.0, -0.1, 0.0]))
    blind = solve_reach(ReachProblem("right", target, holding), WALKER)
    assert blind.feasible, blind.message  # the links alone allow it: the cup would go into the bottle
    assert item_clearance(blind.q, items) < 0
    seen = solve_reach(ReachProblem("right", target, holding, held=items), WALKER)
    assert not seen.feasible
    assert seen.reason in (Infeasibility.SELF_COLLISION, Infeasibility.TARGET_IN_COLLISION)
    assert "held cup" in seen.message
    assert item_clearance(seen.q, items) >= WALKER.margin_m - 1e-3  # the best pose found keeps them apart


def test_a_cup_brought_near_the_bottle_stays_clear_of_it_and_of_the_body(holding: np.ndarray) -> None:
    items = (held("plastic_bottle", "left"), held("cup", "right"))
    target = tool_holding("cup", "right", centre_of(holding, items[1]) + np.array([0.0, 0.08, 0.05]))
    r = solve_reach(ReachProblem("right", target, holding, held=items), WALKER)
    assert r.feasible, r.message
    assert r.min_held_distance_m >= WALKER.margin_m
    assert item_clearance(r.q, items) >= WALKER.margin_m - 1e-3


def test_the_walking_controllers_balance_keeps_the_pelvis_upright_and_the_com_still() -> None:
    q0 = standing_q()
    target = tool_holding("cup", "right", np.array([0.5, 0.22, 0.82]))  # across the body
    _, before = full_fk(q0)
    for params, upright in ((WALKER, True), (IkParams(max_base_shift_m=0.06), False)):
        r = solve_reach(ReachProblem("right", target, q0), params)
        assert r.feasible, r.message
        _, after = full_fk(r.q)
        turn = np.linalg.norm(pin.log3(pin.Quaternion(*q0[3:7][[3, 0, 1, 2]]).matrix().T
                                       @ pin.Quaternion(*r.q[3:7][[3, 0, 1, 2]]).matrix()))
        if upright:
            assert turn < 1e-3
            assert np.allclose(after.com[0], before.com[0], atol=1e-3)  # ground position and height
        else:
            assert turn > 5e-3  # the free whole-body IK rolls the pelvis: what the walker does not do


def test_a_box_kept_off_the_held_items_only_lets_the_empty_hand_down_to_it(holding: np.ndarray) -> None:
    """`held_obstacles`: the held cup is kept off a slab just over it, while the other hand may go
    into a box kept off the held items only (as a hand reaches down to a table a held cup must not
    be set down on)."""
    cup = held("cup", "right")
    over_cup = centre_of(holding, cup) + [0.0, 0.0, ITEMS["cup"].half_height_m + 0.05]  # 3 cm clear
    slab = BoxObstacle(pin.SE3(np.eye(3), over_cup), (0.08, 0.08, 0.02), "slab")
    right = frame_pose(holding, "right")
    up = pin.SE3(right.rotation, right.translation + [0.0, 0.0, 0.05])
    free = solve_reach(ReachProblem("right", up, holding, held=(cup,)), WALKER)
    assert free.feasible, free.message  # without the slab the cup goes up into where it is
    kept = solve_reach(ReachProblem("right", up, holding, held=(cup,), held_obstacles=(slab,)), WALKER)
    assert not kept.feasible and "slab" in kept.message

    left = frame_pose(holding, "left")
    target = pin.SE3(left.rotation, left.translation + [0.05, 0.0, 0.0])
    box = BoxObstacle(pin.SE3(np.eye(3), target.translation), (0.03, 0.03, 0.03), "shelf")
    links = solve_reach(ReachProblem("left", target, holding, held=(cup,), obstacles=(box,)), WALKER)
    assert not links.feasible  # kept off every link, the hand cannot go there
    items = solve_reach(ReachProblem("left", target, holding, held=(cup,), held_obstacles=(box,)), WALKER)
    assert items.feasible, items.message


def test_a_still_torso_keeps_its_joints(holding: np.ndarray) -> None:
    target = tool_holding("plastic_bottle", "left", centre_of(holding, held("plastic_bottle", "left")) + [0.0, -0.03, 0.03])
    r = solve_reach(ReachProblem("left", target, holding), IkParams(com_mode="hold", upright_base=True,
                                                                      max_base_shift_m=0.06, move_torso=False))
    assert r.feasible, r.message
    model = load_ik_model().full
    for name in talos.TORSO_JOINTS:
        i = model.joints[model.getJointId(name)].idx_q
        assert r.q[i] == pytest.approx(holding[i], abs=1e-9)


def test_bad_held_items_are_clear_errors(holding: np.ndarray) -> None:
    with pytest.raises(IkInputError, match="radius_m"):
        HeldItem("left", -0.03, 0.1, pin.SE3.Identity(), "bottle")
    with pytest.raises(IkInputError, match="unknown arm"):
        HeldItem("third", 0.03, 0.1, pin.SE3.Identity(), "bottle")
    with pytest.raises(IkInputError, match="not in the hand"):
        HeldItem("left", 0.03, 0.1, pin.SE3(np.eye(3), np.array([1.0, 0, 0])), "bottle")
    two = (held("plastic_bottle", "left"), held("cup", "left"))
    r = solve_reach(ReachProblem("left", tool_holding("plastic_bottle", "left", BOTTLE_AT), holding, held=two))
    assert not r.feasible and r.reason is Infeasibility.INVALID_INPUT and "one held item per hand" in r.message
    r = solve_reach(ReachProblem("left", tool_holding("plastic_bottle", "left", BOTTLE_AT), holding, held=("x",)))
    assert not r.feasible and r.reason is Infeasibility.INVALID_INPUT
