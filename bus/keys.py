"""The key scheme `hyoka/<robot>/<area>/<topic>`: building and checking keys and key expressions.

Actors name topics relative to their robot ("sensor/joint_state"); `Keys` makes them absolute.
The full table of keys, their messages and rates is in docs/keys.md.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from bus.errors import KeyExprError

ROOT = "hyoka"
_CHUNK = re.compile(r"^[A-Za-z0-9_\-.]+$")
_WILD = {"*", "**"}

# Topics (relative to hyoka/<robot>/) used by the foundation; later areas add theirs in docs/keys.md.
HEALTH = "health/{actor}"
ALIVE = "alive/{actor}"
PARAM = "param/{actor}"
PARAM_STATE = "param/{actor}/state"
RPC = "rpc/{service}"
SUPERVISOR_STATUS = "supervisor/status"
TASK_GOAL = "task/goal"
TASK_STATUS = "task/status"
TASK_PLAN = "task/plan"
EXEC_COMMAND = "exec/command"
EXEC_STOP = "exec/stop"
EXEC_STATUS = "exec/status"
SYMBOL_STATE = "symbol/state"
OBJECT_POSE = "percept/object/{name}"
# The robot (the sim actor is the robot's low-level process) and its sensors.
SENSOR_JOINT_STATE = "sensor/joint_state"
SENSOR_IMU = "sensor/imu"
SENSOR_WRENCH = "sensor/wrench/{limb}"  # limb: left_ankle, right_ankle, left_wrist, right_wrist
SENSOR_RAW_CLOUD = "sensor/raw/{sensor}"  # raw clouds: head_camera (rgbd_link frame), laser (base_link)
SENSOR_HEALTH = "sensor/health"  # RobotHealth: temperatures, battery, encoder differences
PERCEPT_CLOUD = "percept/cloud/{sensor}"  # clouds in the world frame from the estimated pose
ODOMETRY = "state/odometry"  # PoseStamped: the base pose estimated from legs and IMU
ROBOT_TRAJECTORY = "rpc/robot/trajectory"  # JointTrajectoryCommand -> CommandAck
ROBOT_GRIPPER = "rpc/robot/gripper"  # GripperCommand -> CommandAck
ROBOT_WALK = "rpc/robot/walk"  # WalkCommand -> CommandAck
ROBOT_STOP = "rpc/robot/stop"  # StopCommand -> CommandAck
WALK_PHASE = "robot/walk/phase"  # WalkPhase at every breakpoint
LANDED_STEP = "robot/walk/landed"  # LandedStep after every landing
SIM_TRUTH = "sim/truth/{what}"  # SimTruth: ground truth, for tests and benchmarks only
SIM_DISTURB = "rpc/sim/disturb"  # Disturbance -> DisturbanceAck
DEMO_CLOCK = "demo/clock"


def check_chunks(text: str, allow_wildcards: bool) -> str:
    """Return `text` if every '/'-separated chunk is a plain name (or a wildcard when allowed)."""
    if not text or text.startswith("/") or text.endswith("/"):
        raise KeyExprError(f"key {text!r} must be non-empty chunks separated by '/'")
    for chunk in text.split("/"):
        if chunk in _WILD:
            if not allow_wildcards:
                raise KeyExprError(f"key {text!r} may not contain wildcards here")
        elif not _CHUNK.match(chunk):
            raise KeyExprError(f"key {text!r}: chunk {chunk!r} must match [A-Za-z0-9_.-]+")
    return text


@dataclass(frozen=True)
class Keys:
    """Builds absolute keys for one robot: `Keys("talos").key("sensor/imu")` → "hyoka/talos/sensor/imu"."""

    robot: str

    def __post_init__(self) -> None:
        check_chunks(self.robot, allow_wildcards=False)
        if "/" in self.robot:
            raise KeyExprError(f"robot name {self.robot!r} must be one chunk")

    @property
    def prefix(self) -> str:
        """The robot's key prefix, "hyoka/<robot>"."""
        return f"{ROOT}/{self.robot}"

    def key(self, topic: str) -> str:
        """Absolute key of a relative topic without wildcards (for publishing and serving)."""
        return f"{self.prefix}/{check_chunks(topic, allow_wildcards=False)}"

    def expr(self, topic: str) -> str:
        """Absolute key expression of a relative topic that may contain * and ** (for subscribing).

        A topic that already starts with "hyoka/" is taken as absolute.
        """
        if topic.startswith(f"{ROOT}/"):
            return check_chunks(topic, allow_wildcards=True)
        return f"{self.prefix}/{check_chunks(topic, allow_wildcards=True)}"

    def relative(self, key: str) -> str:
        """The topic of an absolute key of this robot ("hyoka/talos/a/b" → "a/b")."""
        head = f"{self.prefix}/"
        if not key.startswith(head):
            raise KeyExprError(f"key {key!r} is not under {self.prefix}")
        return key[len(head) :]
