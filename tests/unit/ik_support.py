"""Shared helpers of the IK tests: independent checks of IK answers with the full TALOS model."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from domain.ik import IkParams, load_ik_model, tool_frame
from domain.ik.support_polygon import support_polygon
from domain.robot import talos
from domain.robot.model import load_talos
from domain.stance.standing import StandPose, standing_configuration

POS_TOL_M = 0.005
ROT_TOL_RAD = np.radians(2.0)


def standing_q() -> np.ndarray:
    """Half-sitting at the origin, soles on z = 0."""
    return standing_configuration(StandPose(0.0, 0.0, 0.0))


def full_fk(q: np.ndarray) -> tuple[pin.Model, pin.Data]:
    """Forward kinematics of the *full* model (independent of the IK's reduced model)."""
    robot = load_talos()
    data = robot.model.createData()
    pin.framesForwardKinematics(robot.model, data, q)
    pin.centerOfMass(robot.model, data, q)
    return robot.model, data


def tool_pose_full(q: np.ndarray, arm: str) -> pin.SE3:
    """Grasp-centre pose computed on the full model: gripper base frame times the tool offset."""
    from domain.ik import TOOL_OFFSET_M

    model, data = full_fk(q)
    hand = data.oMf[model.getFrameId(talos.HAND_FRAMES[arm])]
    return hand * pin.SE3(np.eye(3), np.array(TOOL_OFFSET_M))


def pose_error(a: pin.SE3, b: pin.SE3) -> tuple[float, float]:
    """Translation [m] and rotation [rad] distance of two poses."""
    return (
        float(np.linalg.norm(a.translation - b.translation)),
        float(np.linalg.norm(pin.log3(a.rotation.T @ b.rotation))),
    )


def check_solution(q: np.ndarray, q_init: np.ndarray, params: IkParams) -> None:
    """Assert the must-hold properties of a feasible answer, recomputed independently."""
    robot = load_talos()
    model = robot.model
    # joint limits (full model, every joint)
    assert np.all(q[7:] >= model.lowerPositionLimit[7:] - 1e-9)
    assert np.all(q[7:] <= model.upperPositionLimit[7:] + 1e-9)
    # feet fixed
    _, d0 = full_fk(q_init)
    _, d1 = full_fk(q)
    soles = []
    for side in ("left", "right"):
        fid = model.getFrameId(talos.SOLE_FRAMES[side])
        pe, re = pose_error(d0.oMf[fid], d1.oMf[fid])
        assert pe < 0.002 and re < 0.002, (side, pe, re)
        soles.append(d1.oMf[fid])
    # CoM over the support polygon
    polygon = support_polygon(soles)
    assert polygon.signed_distance(d1.com[0][:2]) >= params.com_margin_m - 2e-3
    # self-collision among the considered pairs, with the IK's geometry
    ik = load_ik_model()
    rdata = ik.model.createData()
    gdata = pin.GeometryData(ik.collision)
    n = min(params.n_collision, ik.n_pairs)
    gdata.deactivateAllCollisionPairs()
    for k in range(n):
        gdata.activateCollisionPair(k)
    pin.computeDistances(ik.model, rdata, ik.collision, gdata, ik.reduce(q))
    for k in range(n):
        assert gdata.distanceResults[k].min_distance >= params.margin_m - 1e-9, ik.pair_names[k]


def tool_frame_name(arm: str) -> str:
    return tool_frame(arm)
