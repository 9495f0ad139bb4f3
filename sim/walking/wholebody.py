"""Whole-body kinematics for walking: base placement for a CoM target, analytic legs, fixed upper body.

The legs are solved in closed form for the two sole targets; the base position is then shifted
by the CoM error (computed by Pinocchio with the whole body, arms included) until the CoM sits on
its reference. Two or three such fixed-point iterations converge to well below a millimetre.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from domain.robot import talos
from domain.robot.model import RobotModel
from sim.walking.leg_ik import LegGeometry, leg_geometry, leg_ik


class WholeBodyIK:
    """Maps (CoM target, base orientation, sole poses, upper-body joints) to a full configuration."""

    def __init__(self, robot: RobotModel, iterations: int = 3) -> None:
        self.robot = robot
        self.model = robot.model
        self.data = robot.model.createData()
        self.iterations = iterations
        self.legs: dict[str, LegGeometry] = {s: leg_geometry(robot, s) for s in ("left", "right")}
        self.leg_q: dict[str, np.ndarray] = {
            s: np.array([robot.q_index(j) for j in talos.LEG_JOINTS[s]]) for s in ("left", "right")
        }
        self.actuated_q = np.array([robot.q_index(j) for j in talos.ACTUATED_JOINTS])
        self.q = robot.neutral()
        self.reachable = True

    def configuration(self, actuated: np.ndarray, base_position: np.ndarray, base_rotation: np.ndarray) -> np.ndarray:
        """Full Pinocchio configuration from actuated joints (ACTUATED_JOINTS order) and a base pose."""
        q = self.q.copy()
        q[:3] = base_position
        q[3:7] = pin.Quaternion(base_rotation).coeffs()
        q[self.actuated_q] = actuated
        return q

    def solve(
        self,
        com_target: np.ndarray,
        base_rotation: np.ndarray,
        feet: dict[str, tuple[np.ndarray, np.ndarray]],
        actuated_posture: np.ndarray,
        base_guess: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return (actuated joint targets, base position [m], CoM reached [m]).

        actuated_posture gives every non-leg joint (torso, arms, grippers, head) in
        ACTUATED_JOINTS order; base_guess [m] seeds the base position (the previous solution).
        """
        q = self.q
        q[self.actuated_q] = actuated_posture
        q[3:7] = pin.Quaternion(base_rotation).coeffs()
        base = np.array(base_guess, dtype=float)
        com = np.zeros(3)
        reachable = True
        for _ in range(self.iterations):
            reachable = True
            for side, (p, r) in feet.items():
                angles, ok = leg_ik(self.legs[side], base, base_rotation, p, r)
                q[self.leg_q[side]] = angles
                reachable &= ok
            q[:3] = base
            com = pin.centerOfMass(self.model, self.data, q, False)
            base = base + (com_target - com)
        self.reachable = reachable
        return q[self.actuated_q].copy(), q[:3].copy(), np.array(com)
