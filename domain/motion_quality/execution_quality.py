"""Execution-speed quality q_E = q_zmp * q_impulse of a planned motion (thesis eq. 7.2-7.11).

For each speed fraction f (min 0.1 of the actuators' maxima, thesis 7.2.2):
- d_zmp: the peak, over the timed motion, of the ZMP's distance to the CoM's ground projection
  (digest [Reading]: peak per speed, relative to the CoM projection) (7.5);
- e_zmp = (d_max - d_zmp) / d_max with d_max the distance from the CoM projection to the farthest
  support-polygon vertex (7.6-7.7), q_zmp = e_zmp normalised over the speed range (7.8);
- E_impulse = sum over a fixed set of path samples of p m |v_hand| (7.9-7.10, summed over samples
  rather than integrated over time, as the digest's [Reading] says, so it grows with speed);
- q_impulse = (E_max - E) / (E_max - E_min) (7.11 with the sign that makes faster worse).
The hand's mass m is the mass of the wrist-and-gripper subtree; p cancels in the normalisation.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from domain.ik.support_polygon import support_polygon
from domain.motion_quality.errors import MotionQualityInputError
from domain.motion_quality.table import QualityTimeEntry, QualityTimeTable
from domain.motion_quality.timing import time_trajectory
from domain.motion_quality.zmp import zmp
from domain.robot import talos
from domain.robot.model import load_talos

MIN_SPEED_FRACTION = 0.1
DEFAULT_SPEEDS: tuple[float, ...] = tuple(np.round(np.linspace(0.1, 1.0, 10), 3))
COLLISION_PROBABILITY = 1.0


@dataclass(frozen=True)
class SpeedSample:
    """Execution figures of one speed fraction: duration [s], peak ZMP offset [m], impulse [N s], qualities [0, 1]."""

    speed_fraction: float
    duration_s: float
    d_zmp_m: float
    e_zmp: float
    impulse_ns: float
    q_zmp: float
    q_impulse: float

    @property
    def quality(self) -> float:
        """q_E = q_zmp * q_impulse (7.2)."""
        return self.q_zmp * self.q_impulse


def hand_mass(arm: str) -> float:
    """Mass of the bodies from the arm's last joint outwards (wrist, F/T sensor, gripper) [kg]."""
    model = load_talos().model
    root = model.getJointId(f"arm_{arm}_7_joint")
    return float(sum(model.inertias[j].mass for j in range(model.njoints) if root in model.supports[j]))


def _normalise(values: np.ndarray) -> np.ndarray:
    span = values.max() - values.min()
    return np.ones_like(values) if span <= 1e-12 else (values - values.min()) / span


def speed_samples(
    waypoints: np.ndarray, arm: str, speeds: Sequence[float] = DEFAULT_SPEEDS, samples_per_segment: int = 20
) -> tuple[SpeedSample, ...]:
    """Execution figures of the waypoint motion (full TALOS configurations) at each speed fraction."""
    if arm not in ("left", "right"):
        raise MotionQualityInputError(f"unknown arm {arm!r}")
    speeds = sorted(float(s) for s in speeds)
    if not speeds or speeds[0] < MIN_SPEED_FRACTION - 1e-12 or speeds[-1] > 1.0:
        raise MotionQualityInputError(f"speeds must lie in [{MIN_SPEED_FRACTION}, 1], got {speeds}")
    robot = load_talos()
    model = robot.model
    data = model.createData()
    wp = np.asarray(waypoints, dtype=float)
    pin.framesForwardKinematics(model, data, wp[0])
    soles = [data.oMf[robot.frame_id(talos.SOLE_FRAMES[s])].copy() for s in ("left", "right")]
    polygon = support_polygon(soles)
    z_plane = float(np.mean([s.translation[2] for s in soles]))
    com0 = pin.centerOfMass(model, data, wp[0])
    d_max = polygon.farthest_vertex_distance(com0[:2])
    hand = robot.frame_id(talos.HAND_FRAMES[arm])
    mass = hand_mass(arm)

    raw = []
    for f in speeds:
        traj = time_trajectory(model, wp, f, samples_per_segment)
        peak, impulse = 0.0, 0.0
        for q, v, a in zip(traj.q, traj.v, traj.a, strict=True):
            p, com = zmp(model, data, q, v, a, z_plane)
            peak = max(peak, float(np.linalg.norm(p - com[:2])))
            pin.forwardKinematics(model, data, q, v)
            vel = pin.getFrameVelocity(model, data, hand, pin.LOCAL_WORLD_ALIGNED).linear
            impulse += COLLISION_PROBABILITY * mass * float(np.linalg.norm(vel))
        raw.append((f, traj.duration_s, min(peak, d_max), impulse))
    e_zmp = np.array([(d_max - d) / d_max for _, _, d, _ in raw])
    impulses = np.array([r[3] for r in raw])
    q_zmp = _normalise(e_zmp)
    q_imp = 1.0 - _normalise(impulses)
    return tuple(
        SpeedSample(f, t, d, float(e), i, float(qz), float(qi))
        for (f, t, d, i), e, qz, qi in zip(raw, e_zmp, q_zmp, q_imp, strict=True)
    )


def execution_table(element: str, samples: Sequence[SpeedSample]) -> QualityTimeTable:
    """Quality-time table of execution: one entry per speed (time = duration, quality = q_E)."""
    entries = tuple(
        QualityTimeEntry(params={"speed_fraction": s.speed_fraction}, time_s=s.duration_s, quality=min(max(s.quality, 0.0), 1.0))
        for s in samples
    )
    return QualityTimeTable(element=element, entries=entries, notes="q_E = q_zmp * q_impulse (thesis eq. 7.2-7.11)")
