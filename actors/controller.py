"""The task controller actor: plans with PDDL from the grounded state, dispatches one action at a
time to the executor, watches on-conditions, and replans on violations (thesis Fig. 6.20).

The decisions are `domain.task.controller.TaskControllerLogic`; this shell feeds it events from the
bus (goals, symbol states, executor statuses, the executor's liveliness), runs the planner in a
worker thread, and publishes plans, action commands, stops and task statuses.
"""

from __future__ import annotations

import asyncio
import time
from pathlib import Path
from typing import Any, ClassVar

from actors.base import Actor
from actors.runner import main_for
from bus import keys as K
from bus.session import wall_stamp
from domain.errors import DomainError
from domain.messages import (
    ActionCommand,
    ActionStatus,
    Goal,
    StopCommand,
    SymbolState,
    TaskPlan,
    TaskStatus,
)
from domain.task.atoms import parse_atom
from domain.task.controller import (
    ActionFinished,
    Command,
    Dispatch,
    Event,
    ExecutorBack,
    ExecutorLost,
    ExecutorStopped,
    GoalGiven,
    PlanFound,
    Report,
    RequestPlan,
    StateSensed,
    StopExecutor,
    TaskControllerLogic,
    Tick,
)
from domain.task.errors import GoalError
from domain.task.goal import parse_goal
from domain.task.model import TaskModel, load_task
from domain.task.planner import ClassicalPlanner

PDDL_DIR = Path(__file__).resolve().parents[1] / "pddl"


class ControllerActor(Actor):
    """Serves goals on task/goal; talks to the executor on exec/*; reads symbol/state."""

    DEFAULT_PARAMS: ClassVar[dict[str, Any]] = {
        "domain": "tea/domain.pddl",
        "problem": "tea/problem.pddl",
        "effect_timeout_s": 3.0,
        "executor": "executor",
    }

    async def setup(self) -> None:
        domain_path = PDDL_DIR / self.params["domain"]
        problem_path = PDDL_DIR / self.params["problem"]
        self.model: TaskModel = load_task(domain_path.read_text(), problem_path.read_text())
        self.planner = ClassicalPlanner(self.model)
        self.logic = TaskControllerLogic(effect_timeout_s=float(self.params["effect_timeout_s"]))
        self.logic.state = self.model.init  # until grounding reports
        self.events: asyncio.Queue[Event] = asyncio.Queue()
        self.current_seq_name: dict[int, str] = {}
        self.plan_times: list[float] = []
        self._status = self.publisher(K.TASK_STATUS)
        self._plan = self.publisher(K.TASK_PLAN)
        self._command = self.publisher(K.EXEC_COMMAND)
        self._stop = self.publisher(K.EXEC_STOP)
        self.subscribe(K.TASK_GOAL, Goal, self._on_goal)
        self.subscribe(K.SYMBOL_STATE, SymbolState, self._on_symbols, latest_only=True)
        self.subscribe(K.EXEC_STATUS, ActionStatus, self._on_action_status, capacity=256)
        self.spawn(self._watch_executor(), name="executor-liveliness")
        self.spawn(self._process(), name="events")
        self.every(0.2, lambda: self.events.put_nowait(Tick(time.monotonic())), name="tick")
        self.log.info("controller_ready", domain=str(domain_path), atoms=len(self.model.all_atoms()))

    # -- bus → events ----------------------------------------------------------------------------
    async def _on_goal(self, goal: Goal) -> None:
        try:
            literals = parse_goal(goal.pddl, self.model)
        except GoalError as exc:
            self.counters["goals_rejected"] += 1
            self._report(goal.goal_id, "rejected", str(exc))
            return
        # unsatisfiable, not merely unreachable now: no plan even from the task's initial scene
        # (from the current state, "no plan" means waiting, e.g. while a person holds the bottle)
        nominal = await self.run_blocking(self.planner.plan, self.model.init, literals)
        if not nominal.found:
            self.counters["goals_rejected"] += 1
            self._report(goal.goal_id, "rejected", f"goal {goal.pddl} is unsatisfiable: no plan reaches it even "
                                                   f"from the task's initial state ({nominal.reason})")
            return
        self._report(goal.goal_id, "received", f"goal {goal.pddl}")
        self.events.put_nowait(GoalGiven(goal.goal_id, literals, time.monotonic()))

    def _on_symbols(self, symbols: SymbolState) -> None:
        state = frozenset(parse_atom(a) for a in symbols.true_atoms())
        self.events.put_nowait(StateSensed(state, time.monotonic()))

    def _on_action_status(self, status: ActionStatus) -> None:
        now = time.monotonic()
        if status.state in ("succeeded", "failed"):
            self.events.put_nowait(ActionFinished(status.seq, status.state == "succeeded", status.detail, now))
        elif status.state == "stopped":
            self.events.put_nowait(ExecutorStopped(now))

    async def _watch_executor(self) -> None:
        inbox = self.bus.watch_liveliness(K.ALIVE.format(actor=self.params["executor"]))
        seen = lost = False
        while True:
            _key, alive = await inbox.get()
            if alive:
                seen = True
                if lost:
                    lost = False
                    self.log.info("executor_back")
                    self.events.put_nowait(ExecutorBack(time.monotonic()))
            elif seen and not lost:
                lost = True
                self.log.warning("executor_lost")
                self.events.put_nowait(ExecutorLost(time.monotonic()))

    # -- events → commands -----------------------------------------------------------------------
    async def _process(self) -> None:
        while True:
            event = await self.events.get()
            for command in self.logic.handle(event):
                try:
                    self._carry_out(command)
                except DomainError as exc:  # one bad command must not end the loop of every later event
                    self.counters["commands_failed"] += 1
                    self.log.error("command_failed", command=type(command).__name__, error=str(exc))

    def _carry_out(self, command: Command) -> None:
        if isinstance(command, RequestPlan):
            self.spawn(self._plan_in_worker(command), name=f"plan-{command.request_id}")
        elif isinstance(command, Dispatch):
            self._command.put(ActionCommand(stamp=wall_stamp(), seq=command.seq, name=command.action.name,
                                            args=command.action.args))
        elif isinstance(command, StopExecutor):
            self._stop.put(StopCommand(stamp=wall_stamp(), reason=command.reason))
        elif isinstance(command, Report):
            self._report(command.goal_id, str(command.phase), command.detail, command.replan_cause)

    async def _plan_in_worker(self, request: RequestPlan) -> None:
        result = await self.run_blocking(self.planner.plan, request.state, request.goal)
        self.plan_times.append(result.planning_time_s)
        self.counters["plans"] += 1
        self._plan.put(TaskPlan(stamp=wall_stamp(), goal_id=self.logic.goal_id,
                                actions=tuple(str(a) for a in result.actions or ()),
                                cause=request.cause if result.found else f"{request.cause}; {result.reason}",
                                planning_time_s=result.planning_time_s))
        self.events.put_nowait(PlanFound(request.request_id, result, time.monotonic()))

    def _report(self, goal_id: str, state: str, detail: str, replan_cause: str = "") -> None:
        self._status.put(TaskStatus(stamp=wall_stamp(), goal_id=goal_id, state=state, detail=detail,
                                    reporter=self.name, replan_cause=replan_cause))


if __name__ == "__main__":
    main_for(ControllerActor)
