"""The task controller's decision logic (thesis Fig. 6.20), as a pure state machine.

Events come in (a goal, a sensed symbolic state, a plan, an action's end, the executor's stop,
loss and return);
commands go out (plan, dispatch, stop the executor, report). The actor shell runs the planner and
the executor and feeds their answers back as events. The loop:

  plan from the grounded state → check the next action's preconditions → dispatch it → watch its
  on-conditions while it runs → when it ends, wait for its effects to be sensed → next action.

A violated precondition, on-condition or unobserved effect stops the executor (if it runs) and
replans from the current grounded state with the same goal. When no plan exists the controller
waits, without moving, until the grounded state changes, then plans again.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum

from domain.task.atoms import Atom, Literal, violated
from domain.task.model import GroundAction
from domain.task.planner import PlanResult


class Phase(StrEnum):
    """Where the controller is in the loop of Fig. 6.20."""

    IDLE = "idle"
    PLANNING = "planning"
    WAITING = "waiting"  # no plan exists from the current state; plan again when it changes
    EXECUTING = "executing"
    STOPPING = "stopping"  # a violation stopped the executor; replan once it confirms
    VERIFYING = "verifying"  # the action ended; waiting for its effects to be sensed
    RECOVERING = "recovering"  # the executor is gone; plan again from the grounded state once it is back
    SUCCEEDED = "succeeded"
    FAILED = "failed"


# -- events ------------------------------------------------------------------------------------
@dataclass(frozen=True)
class GoalGiven:
    goal_id: str
    goal: tuple[Literal, ...]
    time_s: float


@dataclass(frozen=True)
class StateSensed:
    state: frozenset[Atom]
    time_s: float


@dataclass(frozen=True)
class PlanFound:
    request_id: int
    result: PlanResult
    time_s: float


@dataclass(frozen=True)
class ActionFinished:
    seq: int
    ok: bool
    detail: str
    time_s: float


@dataclass(frozen=True)
class ExecutorStopped:
    time_s: float


@dataclass(frozen=True)
class ExecutorLost:
    """The executor died or restarted: whatever it was doing is gone."""

    time_s: float


@dataclass(frozen=True)
class ExecutorBack:
    """The executor is up again after it was lost."""

    time_s: float


@dataclass(frozen=True)
class Tick:
    time_s: float


Event = GoalGiven | StateSensed | PlanFound | ActionFinished | ExecutorStopped | ExecutorLost | ExecutorBack | Tick


# -- commands ----------------------------------------------------------------------------------
@dataclass(frozen=True)
class RequestPlan:
    request_id: int
    state: frozenset[Atom]
    goal: tuple[Literal, ...]
    cause: str


@dataclass(frozen=True)
class Dispatch:
    seq: int
    action: GroundAction


@dataclass(frozen=True)
class StopExecutor:
    reason: str


@dataclass(frozen=True)
class Report:
    """A task status for the bus: phase, human-readable detail, and the replanning cause if any."""

    goal_id: str
    phase: Phase
    detail: str
    replan_cause: str = ""


Command = RequestPlan | Dispatch | StopExecutor | Report


@dataclass
class TaskControllerLogic:
    """Fig. 6.20 as a state machine. `handle(event)` returns the commands to carry out, in order.

    effect_timeout_s [s]: how long after an action ends its effects may take to be sensed before
    the controller treats them as not achieved and replans.
    max_failures [-]: how often the same action may fail from the same grounded state before the
    controller stops retrying and waits for that state to change (no busy retry loop).
    """

    effect_timeout_s: float = 3.0
    max_failures: int = 3
    phase: Phase = Phase.IDLE
    goal_id: str = ""
    goal: tuple[Literal, ...] = ()
    state: frozenset[Atom] = frozenset()
    plan: tuple[GroundAction, ...] = ()
    index: int = 0
    seq: int = 0
    request_id: int = 0
    planned_from: frozenset[Atom] | None = None
    verify_deadline: float = 0.0
    pending_cause: str = ""
    history: list[str] = field(default_factory=list)
    failures: dict[tuple[str, frozenset[Atom]], int] = field(default_factory=dict)
    executor_up: bool = True

    @property
    def current(self) -> GroundAction | None:
        """The action being executed or verified."""
        if self.phase in (Phase.EXECUTING, Phase.VERIFYING, Phase.STOPPING) and self.index < len(self.plan):
            return self.plan[self.index]
        return None

    def handle(self, event: Event) -> list[Command]:
        """Advance on one event; returns the commands it calls for."""
        if isinstance(event, GoalGiven):
            return self._on_goal(event)
        if isinstance(event, StateSensed):
            return self._on_state(event)
        if isinstance(event, PlanFound):
            return self._on_plan(event)
        if isinstance(event, ActionFinished):
            return self._on_finished(event)
        if isinstance(event, ExecutorStopped):
            return self._on_stopped()
        if isinstance(event, ExecutorLost):
            return self._on_lost()
        if isinstance(event, ExecutorBack):
            return self._on_back()
        if isinstance(event, Tick):
            return self._on_tick(event)
        raise TypeError(f"unknown event {event!r}")

    # -- transitions ---------------------------------------------------------------------------
    def _on_goal(self, event: GoalGiven) -> list[Command]:
        commands: list[Command] = []
        if self.phase in (Phase.EXECUTING, Phase.VERIFYING):
            commands.append(StopExecutor(f"new goal {event.goal_id}"))
        self.goal_id, self.goal = event.goal_id, event.goal
        self.plan, self.index = (), 0
        if self.phase in (Phase.EXECUTING, Phase.VERIFYING, Phase.STOPPING):
            self.phase = Phase.STOPPING
            self.pending_cause = "new goal"
            return [*commands, Report(self.goal_id, Phase.STOPPING, "stopping the previous task")]
        return [*commands, *self._replan("new goal")]

    def _on_state(self, event: StateSensed) -> list[Command]:
        changed = event.state != self.state
        self.state = event.state
        if self.phase == Phase.WAITING and changed and event.state != self.planned_from:
            return self._replan("grounded state changed while no plan existed")
        if self.phase == Phase.EXECUTING and not self._goal_holds():
            # (once the goal holds, the rest of the action is its way out: an empty bottle that
            # slipped while the hand came back upright stopped and replanned a finished task)
            action = self.plan[self.index]
            broken = violated(action.on, self.state)
            if broken:
                return self._stop_and_replan(f"on-condition {' '.join(map(str, broken))} of {action} violated")
        if self.phase == Phase.VERIFYING:
            return self._verify(event.time_s)
        return []

    def _on_plan(self, event: PlanFound) -> list[Command]:
        if self.phase != Phase.PLANNING or event.request_id != self.request_id:
            return []  # an answer to a request that was superseded
        result = event.result
        if not result.found:
            self.phase = Phase.WAITING
            return [Report(self.goal_id, Phase.WAITING, result.reason)]
        self.plan, self.index = result.actions or (), 0
        steps = " ".join(map(str, self.plan)) or "(already satisfied)"
        return [Report(self.goal_id, Phase.PLANNING, f"plan: {steps}"), *self._next_action(event.time_s)]

    def _on_finished(self, event: ActionFinished) -> list[Command]:
        if event.seq != self.seq or self.phase not in (Phase.EXECUTING, Phase.STOPPING):
            return []
        if self.phase == Phase.STOPPING:
            return self._on_stopped()
        if not event.ok:
            action = self.plan[self.index]
            key = (str(action), self.state)
            self.failures[key] = self.failures.get(key, 0) + 1
            if self.failures[key] >= self.max_failures:
                self.phase = Phase.WAITING
                self.planned_from = self.state
                detail = (f"{action} failed {self.failures[key]} times from this state ({event.detail}); "
                          "waiting for the grounded state to change")
                self.history.append(f"give up: {detail}")
                return [Report(self.goal_id, Phase.WAITING, detail)]
            return self._replan(f"{action} failed: {event.detail}")
        self.phase = Phase.VERIFYING
        self.verify_deadline = event.time_s + self.effect_timeout_s
        return self._verify(event.time_s)

    def _on_stopped(self) -> list[Command]:
        if self.phase != Phase.STOPPING:
            return []
        return self._replan(self.pending_cause or "executor stopped")

    def _on_lost(self) -> list[Command]:
        self.executor_up = False
        if self.phase in (Phase.EXECUTING, Phase.VERIFYING, Phase.STOPPING):
            return self._wait_for_executor()
        return []

    def _on_back(self) -> list[Command]:
        self.executor_up = True
        if self.phase == Phase.RECOVERING:
            return self._replan("executor restarted; re-grounded state")
        return []

    def _wait_for_executor(self) -> list[Command]:
        self.phase = Phase.RECOVERING
        self.history.append("executor lost")
        return [Report(self.goal_id, Phase.RECOVERING, "executor lost; waiting for it to come back")]

    def _on_tick(self, event: Tick) -> list[Command]:
        if self.phase == Phase.VERIFYING:
            return self._verify(event.time_s)
        return []

    # -- helpers -------------------------------------------------------------------------------
    def _verify(self, now: float) -> list[Command]:
        action = self.plan[self.index]
        missing = violated(action.effect, self.state)
        if not missing:
            self.history.append(f"done {action}")
            self.index += 1
            return self._next_action(now)
        if now >= self.verify_deadline:
            return self._replan(f"effects {' '.join(map(str, missing))} of {action} not sensed")
        return []

    def _goal_holds(self) -> bool:
        return all(lit.holds(self.state) for lit in self.goal)

    def _next_action(self, now: float) -> list[Command]:
        if self._goal_holds():
            self.phase = Phase.SUCCEEDED
            return [Report(self.goal_id, Phase.SUCCEEDED, f"goal reached after {sum(h.startswith('done ') for h in self.history)} action(s)")]
        if self.index >= len(self.plan):
            return self._replan("plan finished but the goal does not hold")
        action = self.plan[self.index]
        broken = violated(action.pre, self.state)
        if broken:
            return self._replan(f"precondition {' '.join(map(str, broken))} of {action} does not hold")
        if not self.executor_up:
            return self._wait_for_executor()
        self.seq += 1
        self.phase = Phase.EXECUTING
        self.history.append(f"dispatch {action}")
        return [Dispatch(self.seq, action), Report(self.goal_id, Phase.EXECUTING, f"executing {action}")]

    def _stop_and_replan(self, cause: str) -> list[Command]:
        self.phase = Phase.STOPPING
        self.pending_cause = cause
        self.history.append(f"stop: {cause}")
        return [StopExecutor(cause), Report(self.goal_id, Phase.STOPPING, cause, replan_cause=cause)]

    def _replan(self, cause: str) -> list[Command]:
        self.request_id += 1
        self.phase = Phase.PLANNING
        self.planned_from = self.state
        self.pending_cause = ""
        self.history.append(f"plan: {cause}")
        return [
            RequestPlan(self.request_id, self.state, self.goal, cause),
            Report(self.goal_id, Phase.PLANNING, f"planning ({cause})", replan_cause=cause),
        ]
