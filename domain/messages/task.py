"""Task-level messages: goals given by a person, task status, and disturbances for the simulator."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from domain.errors import InvalidValue
from domain.messages.base import message
from domain.messages.stamp import Stamp

TASK_STATES = (
    "received", "rejected", "planning", "executing", "stopping", "verifying", "waiting", "recovering", "succeeded", "failed",
    "cancelled",
)


@message("Goal")
@dataclass(frozen=True)
class Goal:
    """A goal in PDDL goal syntax, e.g. "(poured cup)", with an optional deadline duration [s]."""

    stamp: Stamp
    goal_id: str
    pddl: str
    deadline_s: float | None = None

    def __post_init__(self) -> None:
        if not self.goal_id:
            raise InvalidValue("Goal.goal_id must not be empty")
        if not self.pddl.strip():
            raise InvalidValue("Goal.pddl must not be empty")
        if self.deadline_s is not None and not (math.isfinite(self.deadline_s) and self.deadline_s > 0):
            raise InvalidValue(f"Goal.deadline_s must be a positive number of seconds, got {self.deadline_s!r}")


@message("TaskStatus")
@dataclass(frozen=True)
class TaskStatus:
    """The state of the task serving a goal, with a human-readable detail."""

    stamp: Stamp
    goal_id: str
    state: str
    detail: str = ""
    reporter: str = ""
    replan_cause: str = ""

    def __post_init__(self) -> None:
        if self.state not in TASK_STATES:
            raise InvalidValue(f"TaskStatus.state {self.state!r} is not one of {TASK_STATES}")

    @property
    def final(self) -> bool:
        """True when the task will not change state again."""
        return self.state in ("rejected", "succeeded", "failed", "cancelled")


@message("Disturbance")
@dataclass(frozen=True)
class Disturbance:
    """A disturbance for the simulator: `kind` (slide, lift, cable, push, drop) and its arguments
    (SI units: metres, seconds, newtons), e.g. kind="slide", args={"object": "bottle", "dx": 0.1}."""

    stamp: Stamp
    kind: str
    args: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not self.kind:
            raise InvalidValue("Disturbance.kind must not be empty")


@message("TaskPlan")
@dataclass(frozen=True)
class TaskPlan:
    """The task controller's current plan for a goal, and why it was made (first plan or a replan cause)."""

    stamp: Stamp
    goal_id: str
    actions: tuple[str, ...]
    cause: str = ""
    planning_time_s: float = 0.0


@message("ActionCommand")
@dataclass(frozen=True)
class ActionCommand:
    """Execute one symbolic action, e.g. name="reach_grasp", args=("larm", "plastic_bottle", "table").
    seq numbers commands so that late answers to old ones are recognised."""

    stamp: Stamp
    seq: int
    name: str
    args: tuple[str, ...]


ACTION_STATES = ("accepted", "running", "succeeded", "failed", "stopped")


@message("ActionStatus")
@dataclass(frozen=True)
class ActionStatus:
    """The executor's report on the action with sequence number `seq`: state, progress [0-1],
    a readable detail, and the perception/planning/execution time spent so far [s]."""

    stamp: Stamp
    seq: int
    name: str
    state: str
    progress: float = 0.0
    detail: str = ""
    t_perception_s: float = 0.0
    t_planning_s: float = 0.0
    t_execution_s: float = 0.0

    def __post_init__(self) -> None:
        if self.state not in ACTION_STATES:
            raise InvalidValue(f"ActionStatus.state {self.state!r} is not one of {ACTION_STATES}")
