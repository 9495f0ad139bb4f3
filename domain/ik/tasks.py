"""Task residuals and their analytic Jacobians: frame pose (log6), CoM, pair distances.

All Jacobians map a tangent step dq (pinocchio velocity, nv) to the first-order change of the
quantity, so that a Newton step solves J dq = target - value. They assume
`pin.computeJointJacobians(model, data, q)` and `pin.updateFramePlacements` were called on q
(and `pin.updateGeometryPlacements` + `pin.computeDistances` for the distance rows).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin


def frame_error(data: pin.Data, frame_id: int, target: pin.SE3) -> tuple[np.ndarray, pin.SE3]:
    """Local 6-D error log(M^-1 T) of frame `frame_id` to `target`, and M^-1 T."""
    current_to_target = data.oMf[frame_id].actInv(target)
    return pin.log6(current_to_target).vector, current_to_target


def frame_task_jacobian(
    model: pin.Model, data: pin.Data, frame_id: int, current_to_target: pin.SE3
) -> np.ndarray:
    """Jacobian (6, nv) of the step that reduces log(M^-1 T): solve J dq = log(M^-1 T).

    Derivation: d/dt log(M^-1 T) = -Jlog6(T^-1 M) J_local v, and the Newton step drives the
    error e to zero, so J dq = e with J = Jlog6(T^-1 M) J_local.
    """
    j_local = pin.getFrameJacobian(model, data, frame_id, pin.LOCAL)
    return pin.Jlog6(current_to_target.inverse()) @ j_local


def com_jacobian_xy(model: pin.Model, data: pin.Data) -> tuple[np.ndarray, np.ndarray]:
    """CoM ground position (2,) [m] and its Jacobian (2, nv); needs computeJointJacobians first."""
    jcom = pin.jacobianCenterOfMass(model, data, True)
    return data.com[0][:2].copy(), jcom[:2]


def point_jacobian(model: pin.Model, data: pin.Data, joint_id: int, point: np.ndarray) -> np.ndarray:
    """Jacobian (3, nv) of the world velocity of a point rigidly attached to joint `joint_id`."""
    j = pin.getJointJacobian(model, data, joint_id, pin.LOCAL_WORLD_ALIGNED)
    r = point - data.oMi[joint_id].translation
    skew = np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
    return j[:3] - skew @ j[3:]


def distance_jacobian(
    model: pin.Model,
    data: pin.Data,
    joint_1: int,
    joint_2: int,
    point_1: np.ndarray,
    point_2: np.ndarray,
    normal: np.ndarray,
) -> np.ndarray:
    """Jacobian (nv,) of the distance between two bodies at their nearest points.

    `normal` is the unit vector from body 1 to body 2 (coal's DistanceResult.normal), so
    d(distance)/dt = normal . (v_point_2 - v_point_1).
    """
    return normal @ (
        point_jacobian(model, data, joint_2, point_2) - point_jacobian(model, data, joint_1, point_1)
    )
