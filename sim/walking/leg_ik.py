"""Analytic inverse kinematics of a TALOS leg (yaw-roll-pitch hip, knee, pitch-roll ankle).

The three hip axes meet at one point and the two ankle axes at another, so the six joint angles
follow in closed form from the hip and ankle poses (Kajita et al., "Introduction to Humanoid
Robotics", sec. 2.5). The link lengths are read from the Pinocchio model, and the result is
checked against Pinocchio's forward kinematics by the unit tests.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from domain.robot import talos
from domain.robot.model import RobotModel


@dataclass(frozen=True)
class LegGeometry:
    """One leg: hip centre in the base frame [m] (3,), thigh and shank lengths [m], the ankle
    centre above the sole frame [m], and the joint limits [rad] (6,) each."""

    hip_offset: np.ndarray
    thigh: float
    shank: float
    ankle_height: float
    lower: np.ndarray
    upper: np.ndarray


def leg_geometry(robot: RobotModel, side: str) -> LegGeometry:
    """Read a leg's dimensions from the model (placements of leg joints 1, 4, 5 and the sole)."""
    m = robot.model
    names = talos.LEG_JOINTS[side]
    ids = [m.getJointId(n) for n in names]
    hip = np.array(m.jointPlacements[ids[0]].translation)
    for j in (1, 2, 5):
        if np.linalg.norm(m.jointPlacements[ids[j]].translation) > 1e-9:
            raise talos.RobotModelError(f"{names[j]} is not at its parent joint: the analytic leg IK does not apply")
    thigh = -float(m.jointPlacements[ids[3]].translation[2])
    shank = -float(m.jointPlacements[ids[4]].translation[2])
    sole = m.frames[robot.frame_id(talos.SOLE_FRAMES[side])].placement.translation
    idx = [m.joints[i].idx_q for i in ids]
    return LegGeometry(
        hip_offset=hip,
        thigh=thigh,
        shank=shank,
        ankle_height=-float(sole[2]),
        lower=np.array(m.lowerPositionLimit[idx]),
        upper=np.array(m.upperPositionLimit[idx]),
    )


def _rx(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _ry(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def leg_ik(
    geom: LegGeometry,
    base_position: np.ndarray,
    base_rotation: np.ndarray,
    sole_position: np.ndarray,
    sole_rotation: np.ndarray,
) -> tuple[np.ndarray, bool]:
    """Joint angles (6,) [rad] putting the sole at the given pose for the given base pose (all in
    one frame [m]). Returns (angles, reachable); an out-of-reach target stretches the knee to its
    limit along the hip-ankle line, and angles are clipped to the joint limits."""
    hip = base_position + base_rotation @ geom.hip_offset
    ankle = sole_position + sole_rotation[:, 2] * geom.ankle_height
    r = sole_rotation.T @ (hip - ankle)
    a, b = geom.thigh, geom.shank
    c = math.sqrt(float(r @ r))
    reachable = True
    c_max = (a + b) * math.cos(0.5 * max(geom.lower[3], 0.02)) if geom.lower[3] > 0 else (a + b) * 0.9998
    if c > c_max:
        c = c_max
        reachable = False
    cos_knee = (c * c - a * a - b * b) / (2.0 * a * b)
    knee = math.acos(min(1.0, max(-1.0, cos_knee)))
    alpha = math.asin(min(1.0, max(-1.0, a / c * math.sin(math.pi - knee))))
    ankle_roll = math.atan2(float(r[1]), float(r[2]))
    if ankle_roll > math.pi / 2:
        ankle_roll -= math.pi
    elif ankle_roll < -math.pi / 2:
        ankle_roll += math.pi
    sign = 1.0 if r[2] >= 0 else -1.0
    ankle_pitch = -math.atan2(float(r[0]), sign * math.sqrt(float(r[1] ** 2 + r[2] ** 2))) - alpha
    rot = base_rotation.T @ sole_rotation @ _rx(-ankle_roll) @ _ry(-ankle_pitch - knee)
    hip_yaw = math.atan2(-float(rot[0, 1]), float(rot[1, 1]))
    cz, sz = math.cos(hip_yaw), math.sin(hip_yaw)
    hip_roll = math.atan2(float(rot[2, 1]), -float(rot[0, 1]) * sz + float(rot[1, 1]) * cz)
    hip_pitch = math.atan2(-float(rot[2, 0]), float(rot[2, 2]))
    q = np.array([hip_yaw, hip_roll, hip_pitch, knee, ankle_pitch, ankle_roll])
    clipped = np.clip(q, geom.lower, geom.upper)
    if np.any(clipped != q):
        reachable = False
    return clipped, reachable


def sole_clearance(robot: RobotModel, side: str) -> float:
    """Height of the sole frame above the bottom of the foot's collision box [m] (the contact
    surface): footstep heights name the ground, the sole frame sits this much above it."""
    m = robot.model
    joint = m.getJointId(talos.LEG_JOINTS[side][5])
    sole = m.frames[robot.frame_id(talos.SOLE_FRAMES[side])].placement.translation
    lowest = None
    for g in robot.collision.geometryObjects:
        half = getattr(g.geometry, "halfSide", None)
        if g.parentJoint != joint or half is None:
            continue
        bottom = float(g.placement.translation[2]) - float(np.abs(g.placement.rotation) @ half @ np.array([0, 0, 1.0]))
        lowest = bottom if lowest is None else min(lowest, bottom)
    if lowest is None:
        return 0.0
    return float(sole[2]) - lowest
