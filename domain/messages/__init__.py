"""Every message hyoka sends on the bus: frozen dataclasses with SI units, one registry of type tags.

Import message types from here; `MESSAGE_TYPES` maps each wire type tag to its class.
"""

from __future__ import annotations

from domain.messages.base import MESSAGE_TYPES, Message, message
from domain.messages.demo import EchoReply, EchoRequest, Tick
from domain.messages.errors import ErrorReply
from domain.messages.geometry import Pose, PoseStamped
from domain.messages.health import ActorHealth, StatusRequest, SupervisedActor, SupervisorStatus
from domain.messages.params import ParamState, ParamUpdate
from domain.messages.perception import ObjectPose, TrackRequest
from domain.messages.planning import (
    ArmMotionPlan,
    ArmMotionRequest,
    BoxShape,
    FootstepPlan,
    FootstepPlanRequest,
    HeldItemShape,
)
from domain.messages.robot import (
    CommandAck,
    DisturbanceAck,
    GripperCommand,
    JointTrajectoryCommand,
    LandedStep,
    RobotHealth,
    SimTruth,
    StepTarget,
    StopCommand,
    WalkCommand,
    WalkPhase,
)
from domain.messages.sensors import Imu, JointState, PointCloud, Wrench
from domain.messages.stamp import Stamp
from domain.messages.symbols import SymbolState
from domain.messages.task import (
    ActionCommand,
    ActionStatus,
    Disturbance,
    Goal,
    TaskPlan,
    TaskStatus,
)

__all__ = [
    "MESSAGE_TYPES",
    "ActionCommand",
    "ActionStatus",
    "ActorHealth",
    "ArmMotionPlan",
    "ArmMotionRequest",
    "BoxShape",
    "HeldItemShape",
    "CommandAck",
    "Disturbance",
    "DisturbanceAck",
    "EchoReply",
    "EchoRequest",
    "ErrorReply",
    "FootstepPlan",
    "FootstepPlanRequest",
    "Goal",
    "GripperCommand",
    "Imu",
    "JointState",
    "JointTrajectoryCommand",
    "LandedStep",
    "Message",
    "ObjectPose",
    "ParamState",
    "ParamUpdate",
    "PointCloud",
    "Pose",
    "PoseStamped",
    "RobotHealth",
    "SimTruth",
    "Stamp",
    "StatusRequest",
    "StepTarget",
    "StopCommand",
    "SupervisedActor",
    "SupervisorStatus",
    "SymbolState",
    "TaskPlan",
    "TaskStatus",
    "Tick",
    "TrackRequest",
    "WalkCommand",
    "WalkPhase",
    "Wrench",
    "message",
]
