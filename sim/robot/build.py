"""Build TALOS as a MuJoCo MjSpec: free-floating base, position servos, mimic fingers, sensors, sites.

Everything named here is looked up again by `sim.robot.index.RobotIndex` after compilation:
actuators are named after their joint; sensors are `jpos:<joint>`, `jvel:<joint>`,
`jtau:<joint>`, `imu:quat`, `imu:gyro`, `imu:accel`, `ft:<limb>:force`, `ft:<limb>:torque`;
sites are `imu`, `ft:<limb>`, `hand:<side>`, `sole:<side>`, `head_camera` and `laser`.
"""

from __future__ import annotations

import mujoco

from domain.robot import talos
from sim.robot.params import COLLISION, RobotParams
from sim.robot.urdf import urdf_spec

LIMBS: tuple[str, ...] = ("left_ankle", "right_ankle", "left_wrist", "right_wrist")
"""Limbs that carry a 6-axis force/torque sensor, in the order of `ProprioReading.wrenches`."""

FT_BODIES: dict[str, str] = {
    "left_ankle": talos.ANKLE_FT_FRAMES["left"],
    "right_ankle": talos.ANKLE_FT_FRAMES["right"],
    "left_wrist": talos.WRIST_FT_FRAMES["left"],
    "right_wrist": talos.WRIST_FT_FRAMES["right"],
}
"""Body whose interaction with its parent each F/T sensor measures (force/torque in that frame)."""

IMU_BODY = talos.BASE_FRAME
"""The IMU sits on the pelvis, axes aligned with base_link (x forward, z up): the "base IMU" of the
contract. (TALOS' real IMU, imu_link, is on the torso and rotated; the base is what balance needs.)"""
CAMERA_BODY = "rgbd_link"
LASER_BODY = talos.HEAD_FRAME
LASER_OFFSET_M: tuple[float, float, float] = (0.06, 0.0, 0.28)
"""Rolling laser origin in head_2_link [m] (on top of the head, like a Multisense SL)."""


def _kp(joint: str, p: RobotParams) -> float:
    if joint.startswith("leg_"):
        return p.kp_leg
    if joint.startswith("torso_"):
        return p.kp_torso
    if joint.startswith("head_"):
        return p.kp_head
    return p.kp_arm


def _kv(joint: str, p: RobotParams) -> float:
    return p.kv_leg if joint.startswith("leg_") else p.kv_arm


def build_robot_spec(params: RobotParams | None = None) -> mujoco.MjSpec:
    """TALOS as an MjSpec ready to receive a scene: implicitfast integrator, free joint on the base.

    Robot geoms collide with the world only (see `COLLISION`), never with each other.
    """
    p = params or RobotParams()
    spec = urdf_spec()
    spec.modelname = "hyoka_talos"
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.noslip_iterations = 0
    # friction as stiff as the normal force: with the default ratio of 1 a held cup crept out of the
    # fingers at ~2 mm/s and fell within 10 s; at 100 it creeps ~0.1 mm/s (tests/scenario/test_sim_grasp.py)
    spec.option.impratio = p.impratio
    base = spec.body(talos.BASE_FRAME)
    base.add_freejoint(name="base_free")

    for geom in spec.geoms:
        geom.contype = COLLISION.robot_contype
        geom.conaffinity = COLLISION.robot_conaffinity
        geom.group = COLLISION.robot_group
        geom.condim = 3
        geom.friction = [p.sole_friction, 0.005, 0.0001]
    for side in ("left", "right"):
        for body in spec.bodies:
            if body.name.startswith(f"gripper_{side}_"):
                for geom in body.geoms:
                    geom.friction = [p.finger_friction, p.finger_torsional_m, 0.001]
                    geom.condim = 4

    for joint in spec.joints:
        if joint.name.startswith("gripper_"):
            joint.armature = p.gripper_armature
            joint.damping = [p.gripper_damping, 0.0, 0.0]
            joint.frictionloss = 0.0
        elif joint.name != "base_free":
            joint.armature = p.armature
            joint.damping = [p.damping, 0.0, 0.0]
            joint.frictionloss = 0.0

    for joint in talos.ACTUATED_JOINTS:
        if spec.joint(joint) is None:
            raise RuntimeError(f"URDF has no joint {joint!r} named in ACTUATED_JOINTS")
        act = spec.add_actuator(name=joint, target=joint, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        if joint in talos.GRIPPER_JOINTS.values():
            act.set_to_position(kp=p.gripper_kp, kv=1.0)
            act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
            act.forcerange = [-p.gripper_force, p.gripper_force]
        else:
            act.set_to_position(kp=_kp(joint, p), kv=_kv(joint, p))
        lo, hi = spec.joint(joint).range
        act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
        act.ctrlrange = [lo, hi]

    _add_sites(spec)
    _add_sensors(spec)
    return spec


def _add_sites(spec: mujoco.MjSpec) -> None:
    spec.body(IMU_BODY).add_site(name="imu", size=[0.01, 0.01, 0.01])
    for limb, body in FT_BODIES.items():
        spec.body(body).add_site(name=f"ft:{limb}", size=[0.01, 0.01, 0.01])
    for side in ("left", "right"):
        spec.body(talos.HAND_FRAMES[side]).add_site(name=f"hand:{side}", size=[0.01, 0.01, 0.01])
        spec.body(talos.SOLE_FRAMES[side]).add_site(name=f"sole:{side}", size=[0.01, 0.01, 0.01])
    spec.body(CAMERA_BODY).add_site(name="head_camera", size=[0.01, 0.01, 0.01])
    spec.body(LASER_BODY).add_site(name="laser", pos=list(LASER_OFFSET_M), size=[0.01, 0.01, 0.01])


def _sensor(
    spec: mujoco.MjSpec, name: str, kind: mujoco.mjtSensor, objtype: mujoco.mjtObj, obj: str
) -> None:
    spec.add_sensor(name=name, type=kind, objtype=objtype, objname=obj)


def _add_sensors(spec: mujoco.MjSpec) -> None:
    S, K = mujoco.mjtSensor, mujoco.mjtObj
    for joint in talos.ACTUATED_JOINTS:
        _sensor(spec, f"jpos:{joint}", S.mjSENS_JOINTPOS, K.mjOBJ_JOINT, joint)
        _sensor(spec, f"jvel:{joint}", S.mjSENS_JOINTVEL, K.mjOBJ_JOINT, joint)
        _sensor(spec, f"jtau:{joint}", S.mjSENS_ACTUATORFRC, K.mjOBJ_ACTUATOR, joint)
    _sensor(spec, "imu:quat", S.mjSENS_FRAMEQUAT, K.mjOBJ_SITE, "imu")
    _sensor(spec, "imu:gyro", S.mjSENS_GYRO, K.mjOBJ_SITE, "imu")
    _sensor(spec, "imu:accel", S.mjSENS_ACCELEROMETER, K.mjOBJ_SITE, "imu")
    for limb in LIMBS:
        _sensor(spec, f"ft:{limb}:force", S.mjSENS_FORCE, K.mjOBJ_SITE, f"ft:{limb}")
        _sensor(spec, f"ft:{limb}:torque", S.mjSENS_TORQUE, K.mjOBJ_SITE, f"ft:{limb}")
