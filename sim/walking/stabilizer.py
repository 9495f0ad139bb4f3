"""Balance feedback for walking on position-controlled joints: measured ZMP, DCM, foot damping, attitude.

- Measured ZMP: each ankle F/T wrench is moved to its sole (sensor `ankle_height` above it) to
  give the foot's CoP and load; the ZMP is the load-weighted mean of the CoPs in the plan frame.
- DCM feedback (LIPM tracking, after Kajita et al. 2010 / Englsberger): the CoM estimated from
  leg odometry (encoders + IMU) gives the divergent component xi = c + dc / omega; the CoM
  command is shifted by `dcm_gain` times the DCM error, integrated through a leaky filter, so the
  robot leans against a push instead of toppling with it.
- Foot damping control: each loaded foot's commanded roll and pitch comply with the measured
  ankle torque about its CoP target (dtheta/dt = (tau_measured - tau_desired) / D - theta / T), so
  a sole that lands on a cable or a bump tilts to it instead of rocking on an edge.
- Attitude: the base orientation command is corrected against the IMU's measured tilt.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

LOAD_MIN_N = 30.0
"""A foot with less vertical load than this is taken as not in contact [N]."""


@dataclass(frozen=True)
class FootForce:
    """One foot's contact state from its ankle F/T sensor: load [N] (vertical force the ground
    pushes with), cop (2,) [m] in the sole frame, and the sole-frame torque about the sole origin [N m]."""

    load: float
    cop: np.ndarray
    torque: np.ndarray
    force: np.ndarray = field(default_factory=lambda: np.zeros(3))


def foot_force(force: np.ndarray, torque: np.ndarray, ankle_height: float, sign: float) -> FootForce:
    """Wrench from the ankle sensor (force [N], torque [N m] in the sensor frame, which is parallel to
    the sole frame and `ankle_height` [m] above it) as ground reaction on the sole.

    sign = +1 if the sensor reads the force the ground exerts on the foot, -1 if the opposite.
    """
    f = sign * np.asarray(force, dtype=float)
    t = sign * np.asarray(torque, dtype=float)
    # torque about the sole origin: t_sole = t_sensor + r x f, r = sensor - sole = (0, 0, h)
    t_sole = t + np.array([-ankle_height * f[1], ankle_height * f[0], 0.0])
    load = float(f[2])
    if load < LOAD_MIN_N:
        return FootForce(max(load, 0.0), np.zeros(2), t_sole, f)
    cop = np.array([-t_sole[1] / load, t_sole[0] / load])
    return FootForce(load, cop, t_sole, f)


def measured_zmp(forces: dict[str, FootForce], feet: dict[str, tuple[np.ndarray, np.ndarray]]) -> tuple[np.ndarray, float]:
    """ZMP [m] (3,) in the plan frame from both feet's CoPs (placed at the commanded sole poses)
    and the total load [N]; NaN when neither foot is loaded."""
    total = 0.0
    acc = np.zeros(3)
    for side, ff in forces.items():
        if ff.load < LOAD_MIN_N:
            continue
        p, r = feet[side]
        acc += ff.load * (p + r @ np.array([ff.cop[0], ff.cop[1], 0.0]))
        total += ff.load
    if total <= 0.0:
        return np.full(3, np.nan), 0.0
    return acc / total, total


class FootDamping:
    """Per-foot roll/pitch compliance integrated from the torque error (damping control)."""

    def __init__(self, gain: float, time_constant_s: float, limit_rad: float = 0.15) -> None:
        self.gain = gain
        self.time_constant_s = time_constant_s
        self.limit_rad = limit_rad
        self.angles: dict[str, np.ndarray] = {"left": np.zeros(2), "right": np.zeros(2)}

    def update(self, side: str, ff: FootForce, cop_target: np.ndarray, dt: float) -> np.ndarray:
        """Advance one foot's (roll, pitch) [rad] by dt [s] toward zero torque about cop_target (2,) [m]."""
        a = self.angles[side]
        if ff.load >= LOAD_MIN_N:
            # torque about the target point: tau = tau_sole - (target x f), f ~ (0, 0, load)
            tx = ff.torque[0] - cop_target[1] * ff.load
            ty = ff.torque[1] + cop_target[0] * ff.load
            err = np.array([tx, ty])
        else:
            err = np.zeros(2)
        a = a + dt * (self.gain * err - a / self.time_constant_s)
        self.angles[side] = np.clip(a, -self.limit_rad, self.limit_rad)
        return self.angles[side]
