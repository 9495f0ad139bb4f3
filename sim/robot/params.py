"""Physical parameters of the simulated TALOS: joint armature/damping, servo gains, grip, contacts."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class CollisionBits:
    """MuJoCo contype/conaffinity bits: robot geoms touch the world, never each other."""

    robot_contype: int = 2
    robot_conaffinity: int = 1
    world_contype: int = 1
    world_conaffinity: int = 3
    robot_group: int = 1
    """Geom group of the robot's geoms (ray casters exclude it to see the world only)."""
    world_group: int = 0


COLLISION = CollisionBits()


@dataclass(frozen=True)
class RobotParams:
    """Servo and joint parameters, as measured to make TALOS stand on this machine (PROBES.md).

    armature [kg m^2], damping [N m s/rad] added to every actuated joint; kp [N m/rad] and
    kv [N m s/rad] of the position servos, per joint group; gripper_kp [N m/rad] and
    gripper_force [N m] of the finger servo; finger_friction: sliding friction of the finger geoms,
    finger_torsional_m [m] their torsional friction (a finger pad's contact patch); impratio [-]:
    MuJoCo's frictional-to-normal impedance ratio (friction stiffness; holds grasped items).
    """

    armature: float = 0.1
    damping: float = 5.0
    kp_leg: float = 3000.0
    kp_torso: float = 3000.0
    kp_arm: float = 1500.0
    kp_head: float = 200.0
    kv_leg: float = 0.0
    kv_arm: float = 0.0
    gripper_kp: float = 60.0
    gripper_force: float = 15.0
    gripper_armature: float = 0.01
    gripper_damping: float = 0.05
    finger_friction: float = 1.5
    finger_torsional_m: float = 0.05
    impratio: float = 100.0
    sole_friction: float = 1.0
