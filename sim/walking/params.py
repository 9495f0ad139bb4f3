"""Walking parameters: step timing (the execution-speed knob), heights, gains of the balance loops."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from sim.errors import BadCommand


@dataclass(frozen=True)
class WalkingParams:
    """Parameters of the walking controller.

    step_duration_s [s]: one step = single support + double support; double_support_ratio [-]:
    fraction of a step spent in double support; swing_height_m [m]: foot clearance;
    com_height_m [m]: CoM height above the support sole used by the LIPM; start_transfer_s and
    final_transfer_s [s]: double support before the first and after the last step; start_hold_s [s]: the ZMP is held
    still this long when a walk starts from standing (the preview needs to see the move ahead);
    pg_dt_s [s]: pattern-generator period; preview_s [s]: preview horizon;
    zmp_offset_x_m [m]: ZMP reference ahead of the sole frame origin.
    Balance: dcm_gain [-] (ZMP = ZMP_ref + k (DCM - DCM_ref)); foot damping gain [rad/(N m s)] and
    time constant [s]; attitude_gain [-] (body tilt correction from the IMU); com_admittance [1/s]
    (CoM shift towards the measured ZMP error); servo_damping_s [s]: leg joint velocity damping
    emulated through the position targets, kd / kp (q_des -= ratio * (dq - dq_des));
    sag_compensation [-]: share of the static leg torques fed forward as tau / servo_kp_leg
    [N m/rad] (the leg servos' stiffness), and of the torso and arm gravity torques as tau /
    servo_kp_torso, servo_kp_arm [N m/rad] (without it every re-plan from the measured, sagged
    posture lowered a held cup by another 1-2 cm: it ended on the table); landing_correction: after each landing the stance
    foot's target moves to where odometry found it, and the next swing of that foot lands on the
    planned pose again, so landing errors do not accumulate (the heading fully, the position
    scaled by landing_correction_gain [-]); tilt_accept_rad [rad]: (experimental, off by default) a sole landing more
    tilted than this against the plan (a cable, a bump) is held as it lies until it swings again;
    ankle_attitude_gain [-]: loaded feet are commanded tilted by this times the IMU's body tilt
    (ankle strategy), beyond a dead band of ankle_attitude_deadband_rad [rad].
    """

    step_duration_s: float = 0.9
    double_support_ratio: float = 0.2
    swing_height_m: float = 0.05
    com_height_m: float = 0.88
    start_transfer_s: float = 0.8
    start_hold_s: float = 0.6
    final_transfer_s: float = 1.0
    pg_dt_s: float = 0.005
    preview_s: float = 1.6
    zmp_offset_x_m: float = 0.0
    pelvis_height_m: float = 1.02
    dcm_gain: float = 0.0
    foot_damping_gain: float = 0.0
    foot_damping_time_s: float = 0.5
    attitude_gain: float = 0.0
    com_admittance: float = 0.0
    servo_damping_s: float = 0.02
    sag_compensation: float = 1.0
    servo_kp_leg: float = 3000.0
    servo_kp_torso: float = 3000.0
    servo_kp_arm: float = 1500.0
    landing_correction: bool = True
    landing_correction_gain: float = 1.0
    tilt_accept_rad: float = 1.0
    ankle_attitude_gain: float = 0.0
    ankle_attitude_deadband_rad: float = 0.01

    def __post_init__(self) -> None:
        if not 0.3 <= self.step_duration_s <= 10.0:
            raise BadCommand(f"step_duration_s must be in [0.3, 10] s, got {self.step_duration_s}")
        if not 0.05 <= self.double_support_ratio <= 0.8:
            raise BadCommand(f"double_support_ratio must be in [0.05, 0.8], got {self.double_support_ratio}")
        if not 0.0 <= self.swing_height_m <= 0.3:
            raise BadCommand(f"swing_height_m must be in [0, 0.3] m, got {self.swing_height_m}")
        if not 0.5 <= self.com_height_m <= 1.2:
            raise BadCommand(f"com_height_m must be in [0.5, 1.2] m, got {self.com_height_m}")
        if not 0.001 <= self.pg_dt_s <= 0.02:
            raise BadCommand(f"pg_dt_s must be in [1, 20] ms, got {self.pg_dt_s}")
        if not 0.5 <= self.preview_s <= 4.0:
            raise BadCommand(f"preview_s must be in [0.5, 4] s, got {self.preview_s}")
        for name in ("servo_kp_leg", "servo_kp_torso", "servo_kp_arm"):
            if not (math.isfinite(getattr(self, name)) and getattr(self, name) > 0):
                raise BadCommand(f"{name} must be a finite stiffness > 0 N m/rad, got {getattr(self, name)}")
        for name in ("start_transfer_s", "final_transfer_s"):
            if not 0.1 <= getattr(self, name) <= 10.0:
                raise BadCommand(f"{name} must be in [0.1, 10] s, got {getattr(self, name)}")

    def with_speed(self, step_duration_s: float, double_support_ratio: float | None = None) -> WalkingParams:
        """The same parameters with another step duration (and double-support ratio)."""
        ratio = self.double_support_ratio if double_support_ratio is None else double_support_ratio
        return replace(self, step_duration_s=step_duration_s, double_support_ratio=ratio)
