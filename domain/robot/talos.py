"""PAL TALOS as hyoka uses it: the one place that names its joints, their order, and key frames.

The URDF and meshes ship inside the PyPI package `example-robot-data` (a read-only packaged
asset, located once; loading it is the only file access the core performs, at model build).
Both MuJoCo (`sim/`) and Pinocchio (`domain/`) take joint names and order from here.
"""

from __future__ import annotations

import sysconfig
from functools import cache
from pathlib import Path

from domain.errors import DomainError

URDF_RELATIVE = "example-robot-data/robots/talos_data/robots/talos_full_v2_box.urdf"
SRDF_RELATIVE = "example-robot-data/robots/talos_data/srdf/talos.srdf"

LEG_JOINTS: dict[str, tuple[str, ...]] = {
    side: tuple(f"leg_{side}_{i}_joint" for i in range(1, 7)) for side in ("left", "right")
}
TORSO_JOINTS: tuple[str, ...] = ("torso_1_joint", "torso_2_joint")
ARM_JOINTS: dict[str, tuple[str, ...]] = {
    side: tuple(f"arm_{side}_{i}_joint" for i in range(1, 8)) for side in ("left", "right")
}
UPPER_BODY_JOINTS: tuple[str, ...] = (*TORSO_JOINTS, *ARM_JOINTS["left"], *ARM_JOINTS["right"])
"""The torso and both arms: the joints that carry the hands (and whose servos hold the upper body up)."""
HEAD_JOINTS: tuple[str, ...] = ("head_1_joint", "head_2_joint")
GRIPPER_JOINTS: dict[str, str] = {side: f"gripper_{side}_joint" for side in ("left", "right")}
GRIPPER_OPEN_RAD = 0.0
GRIPPER_CLOSED_RAD = -0.959931088597
"""The gripper joint's open and fully closed positions [rad]."""


def gripper_closure(position_rad: float) -> float:
    """How far a gripper is closed, 0 (open) to 1 (fully: on nothing) [-], from its joint position [rad]."""
    return min(1.0, max(0.0, float(position_rad) / GRIPPER_CLOSED_RAD))

ACTUATED_JOINTS: tuple[str, ...] = (
    *LEG_JOINTS["left"],
    *LEG_JOINTS["right"],
    *TORSO_JOINTS,
    *ARM_JOINTS["left"],
    GRIPPER_JOINTS["left"],
    *ARM_JOINTS["right"],
    GRIPPER_JOINTS["right"],
    *HEAD_JOINTS,
)
"""Joints driven by an actuator, in the order used by every joint-state message and command."""

SOLE_FRAMES: dict[str, str] = {"left": "left_sole_link", "right": "right_sole_link"}
HAND_FRAMES: dict[str, str] = {"left": "gripper_left_base_link", "right": "gripper_right_base_link"}
WRIST_FT_FRAMES: dict[str, str] = {"left": "wrist_left_ft_tool_link", "right": "wrist_right_ft_tool_link"}
ANKLE_FT_FRAMES: dict[str, str] = {"left": "leg_left_6_link", "right": "leg_right_6_link"}
HEAD_FRAME = "head_2_link"
BASE_FRAME = "base_link"

SOLE_SIZE_M: tuple[float, float] = (0.21, 0.13)
"""Box sole length along x and width along y [m]."""

HALF_SITTING: dict[str, float] = {
    "leg_left_3_joint": -0.35,
    "leg_left_4_joint": 0.7,
    "leg_left_5_joint": -0.35,
    "leg_right_3_joint": -0.35,
    "leg_right_4_joint": 0.7,
    "leg_right_5_joint": -0.35,
    "arm_left_1_joint": 0.25,
    "arm_left_2_joint": 0.2,
    "arm_left_4_joint": -0.6,
    "arm_right_1_joint": -0.25,
    "arm_right_2_joint": -0.2,
    "arm_right_4_joint": -0.6,
}
"""Default standing posture: knees bent [rad]; joints not named are 0."""


class RobotModelError(DomainError):
    """The robot's description could not be found or does not match what hyoka expects."""


@cache
def share_dir() -> Path:
    """The `cmeel.prefix/share` folder of the installed example-robot-data package."""
    for key in ("purelib", "platlib"):
        candidate = Path(sysconfig.get_paths()[key]) / "cmeel.prefix" / "share"
        if (candidate / URDF_RELATIVE).is_file():
            return candidate
    raise RobotModelError(
        f"{URDF_RELATIVE} not found under site-packages/cmeel.prefix/share: "
        "is the PyPI package example-robot-data installed?"
    )


def urdf_path() -> Path:
    """Path of the TALOS URDF with box soles [file]."""
    return share_dir() / URDF_RELATIVE


def srdf_path() -> Path:
    """Path of the TALOS SRDF (reference postures and disabled collision pairs)."""
    return share_dir() / SRDF_RELATIVE
