"""Standing balance: PD on a posture (half-sitting by default) plus ankle/hip feedback from IMU and ankle F/T.

The position servos hold the posture; on top of that, the base tilt (roll, pitch from the IMU
quaternion) and its rate (gyro) are fed back to the ankle and hip joints, and the centre of
pressure measured by each ankle F/T sensor is pulled towards the ankle (ankle admittance), so
that the robot stays upright while its arms move or it is pushed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from domain.robot import talos
from sim.control.interface import JointCommand, ProprioReading

_J = {name: i for i, name in enumerate(talos.ACTUATED_JOINTS)}


def half_sitting() -> np.ndarray:
    """The half-sitting posture [rad] in ACTUATED_JOINTS order."""
    q = np.zeros(len(talos.ACTUATED_JOINTS))
    for name, value in talos.HALF_SITTING.items():
        q[_J[name]] = value
    return q


def tilt(quat_xyzw: np.ndarray) -> tuple[float, float]:
    """Roll and pitch [rad] of a frame whose orientation is the quaternion (x, y, z, w)."""
    x, y, z, w = quat_xyzw
    roll = float(np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y)))
    pitch = float(np.arcsin(np.clip(2 * (w * y - z * x), -1.0, 1.0)))
    return roll, pitch


@dataclass(frozen=True)
class StandingParams:
    """Feedback gains: tilt → ankle [rad/rad] and hip [rad/rad], tilt rate → ankle [rad s/rad],
    CoP offset → ankle [rad/m] (admittance), and a limit on any correction [rad]. Signs and values
    were chosen by push trials on the flat floor (bench: 150 N for 0.2 s forward/backward, 120 N
    sideways); rate feedback through the stiff position servos made it worse, and CoP feedback made
    the feet creep with arms moving, so both are off by default. leg_damping [N m s/rad]: the leg
    servos' velocity gain this controller asks the world for (see `leg_servo_damping`); it removes
    the ~1.5 s whole-body pitch sway that the stiff, undamped ankles otherwise leave."""

    k_ankle: float = 0.6
    k_hip: float = 0.3
    d_ankle: float = 0.0
    k_cop: float = 0.0
    max_correction: float = 0.2
    leg_damping: float = 200.0


class StandingController:
    """Keeps TALOS standing on both feet; follows the posture set by `set_posture` (e.g. arm moves)."""

    def __init__(self, params: StandingParams | None = None) -> None:
        self.params = params or StandingParams()
        self._q_ref = half_sitting()
        self._dq_ref = np.zeros_like(self._q_ref)

    @property
    def leg_servo_damping(self) -> float:
        """Velocity gain [N m s/rad] of the leg position servos while this controller is active
        (the world applies it in the actuators, where the integrator treats it implicitly)."""
        return self.params.leg_damping

    def set_posture(self, q_ref: np.ndarray, dq_ref: np.ndarray | None = None) -> None:
        """Posture to hold [rad] (and its rate [rad/s]), in ACTUATED_JOINTS order."""
        self._q_ref = np.array(q_ref, dtype=float)
        self._dq_ref = (
            np.zeros_like(self._q_ref) if dq_ref is None else np.array(dq_ref, dtype=float)
        )

    def update(self, reading: ProprioReading) -> JointCommand:
        """Posture plus balance corrections on ankles and hips."""
        p = self.params
        roll, pitch = tilt(reading.imu_orientation)
        gx, gy = float(reading.imu_gyro[0]), float(reading.imu_gyro[1])
        q = self._q_ref.copy()
        lim = p.max_correction

        def clip(v: float) -> float:
            return -lim if v < -lim else lim if v > lim else v

        hip_pitch, hip_roll = clip(p.k_hip * pitch), clip(p.k_hip * roll)
        for side in ("left", "right"):
            cop_x, cop_y = self._cop(reading, f"{side}_ankle") if p.k_cop else (0.0, 0.0)
            q[_J[f"leg_{side}_5_joint"]] += clip(
                p.k_ankle * pitch + p.d_ankle * gy + p.k_cop * cop_x
            )
            q[_J[f"leg_{side}_6_joint"]] += clip(
                p.k_ankle * roll + p.d_ankle * gx - p.k_cop * cop_y
            )
            q[_J[f"leg_{side}_3_joint"]] += hip_pitch
            q[_J[f"leg_{side}_2_joint"]] += hip_roll
        return JointCommand(q_des=q, dq_des=self._dq_ref.copy())

    @staticmethod
    def _cop(reading: ProprioReading, limb: str) -> tuple[float, float]:
        """Centre of pressure (x, y) [m] under an ankle F/T sensor, 0 when the foot is unloaded."""
        if limb not in reading.wrenches:
            return 0.0, 0.0
        force, torque = reading.wrenches[limb]
        fz = float(force[2])
        if abs(fz) < 50.0:
            return 0.0, 0.0
        return float(-torque[1] / fz), float(torque[0] / fz)
