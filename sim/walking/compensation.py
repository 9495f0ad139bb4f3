"""Servo sag compensation: leg joint torques from gravity and the measured foot wrenches, and the
torso and arm joints' gravity torques, fed forward through the position interface as
q_des += tau / kp.

Position servos of stiffness kp sag by tau / kp under load (about 0.03 rad at a loaded knee with
kp = 3000 N m/rad), which moves the real CoM away from the commanded one. The static torque each
leg joint must produce is tau = g(q) - J_sole(q)^T w_sole, with g the generalised gravity and
w_sole the ground wrench measured by the ankle F/T sensor (moved to the sole, world frame).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from domain.robot import talos
from domain.robot.model import RobotModel


class SagCompensation:
    """Static servo torques [N m]: the legs from gravity and the foot wrenches, the upper body from gravity."""

    def __init__(self, robot: RobotModel) -> None:
        self.model = robot.model
        self.data = robot.model.createData()
        self.sole_ids = {s: robot.frame_id(talos.SOLE_FRAMES[s]) for s in ("left", "right")}
        self.leg_v = {s: np.array([robot.v_index(j) for j in talos.LEG_JOINTS[s]]) for s in ("left", "right")}
        self.zero_v = np.zeros(self.model.nv)
        self.upper_v = np.array([robot.v_index(j) for j in talos.UPPER_BODY_JOINTS])

    def torques(self, q_full: np.ndarray, wrenches_local: dict[str, tuple[np.ndarray, np.ndarray]],
                ) -> tuple[dict[str, np.ndarray], np.ndarray]:
        """The static torques [N m] the servos must hold at configuration q_full, from one gravity
        evaluation: per leg (6,), given the ground wrenches on each sole (force [N], torque about
        the sole origin [N m], sole frame); and of talos.UPPER_BODY_JOINTS, gravity only (a servo of
        stiffness kp sags by tau / kp: an arm reaching forward ~0.02 rad at the shoulder, kp 1500)."""
        m, d = self.model, self.data
        g = pin.computeGeneralizedGravity(m, d, q_full)
        pin.computeJointJacobians(m, d, q_full)
        pin.updateFramePlacements(m, d)
        out = {}
        for side, fid in self.sole_ids.items():
            tau = g[self.leg_v[side]].copy()
            if side in wrenches_local:
                force, torque = wrenches_local[side]
                jac = pin.getFrameJacobian(m, d, fid, pin.ReferenceFrame.LOCAL)
                w = np.concatenate([force, torque])
                tau -= (jac.T @ w)[self.leg_v[side]]
            out[side] = tau
        return out, g[self.upper_v].copy()
