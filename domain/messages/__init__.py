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
from domain.messages.sensors import Imu, JointState, PointCloud, Wrench
from domain.messages.stamp import Stamp
from domain.messages.task import Disturbance, Goal, TaskStatus

__all__ = [
    "MESSAGE_TYPES",
    "ActorHealth",
    "Disturbance",
    "EchoReply",
    "EchoRequest",
    "ErrorReply",
    "Goal",
    "Imu",
    "JointState",
    "Message",
    "ParamState",
    "ParamUpdate",
    "PointCloud",
    "Pose",
    "PoseStamped",
    "Stamp",
    "StatusRequest",
    "SupervisedActor",
    "SupervisorStatus",
    "TaskStatus",
    "Tick",
    "Wrench",
    "message",
]
