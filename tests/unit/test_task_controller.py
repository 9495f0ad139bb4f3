"""The task controller's loop (Fig. 6.20) driven by a symbolic world: plan, check, dispatch,
monitor on-conditions, verify effects, stop and replan on violations, wait while no plan exists."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from domain.task.atoms import Atom, violated
from domain.task.controller import (
    ActionFinished,
    Dispatch,
    ExecutorBack,
    ExecutorLost,
    ExecutorStopped,
    GoalGiven,
    Phase,
    PlanFound,
    Report,
    RequestPlan,
    StateSensed,
    StopExecutor,
    TaskControllerLogic,
    Tick,
)
from domain.task.model import TaskModel, load_task
from domain.task.planner import ClassicalPlanner

PDDL = Path(__file__).resolve().parents[2] / "pddl" / "tea"
BOTTLE_ON_TABLE = Atom("on", ("plastic_bottle", "table"))


@pytest.fixture(scope="module")
def tea() -> TaskModel:
    return load_task((PDDL / "domain.pddl").read_text(), (PDDL / "problem.pddl").read_text())


@pytest.fixture(scope="module")
def planner(tea: TaskModel) -> ClassicalPlanner:
    return ClassicalPlanner(tea)


class SymbolicWorld:
    """Carries out the controller's commands on a symbolic state: plans with the real planner, and
    'executes' an action by applying its effects when told to finish it."""

    def __init__(self, tea: TaskModel, planner: ClassicalPlanner) -> None:
        self.tea, self.planner = tea, planner
        self.logic = TaskControllerLogic(effect_timeout_s=1.0)
        self.state = tea.init
        self.time = 0.0
        self.running: Dispatch | None = None
        self.dispatched: list[str] = []
        self.log: list[object] = []
        self.stops = 0

    def feed(self, event) -> None:  # type: ignore[no-untyped-def]
        pending = [event]
        while pending:
            commands = self.logic.handle(pending.pop(0))
            for command in commands:
                self.log.append(command)
                if isinstance(command, RequestPlan):
                    result = self.planner.plan(command.state, command.goal)
                    pending.append(PlanFound(command.request_id, result, self.time))
                elif isinstance(command, Dispatch):
                    assert violated(command.action.pre, self.logic.state) == ()
                    assert self.running is None, "dispatched while another action runs"
                    self.running = command
                    self.dispatched.append(str(command.action))
                elif isinstance(command, StopExecutor):
                    self.stops += 1
                    self.running = None
                    pending.append(ExecutorStopped(self.time))

    def sense(self) -> None:
        self.time += 0.1
        self.feed(StateSensed(self.state, self.time))

    def finish(self) -> None:
        assert self.running is not None
        action, self.running = self.running, None
        self.state = action.action.apply(self.state)
        self.time += 0.1
        self.feed(ActionFinished(action.seq, True, "", self.time))
        self.sense()

    def run_to_end(self, limit: int = 30) -> None:
        for _ in range(limit):
            if self.logic.phase in (Phase.SUCCEEDED, Phase.FAILED, Phase.WAITING):
                return
            if self.running is not None:
                self.finish()
            else:
                self.sense()


def test_undisturbed_tea_task_reaches_the_goal_with_the_plan_in_order(tea, planner) -> None:  # type: ignore[no-untyped-def]
    world = SymbolicWorld(tea, planner)
    world.sense()
    world.feed(GoalGiven("g", tea.goal, 0.0))
    world.run_to_end()
    assert world.logic.phase == Phase.SUCCEEDED
    assert [d.split()[0] for d in world.dispatched] == ["(reach_grasp", "(pick", "(reach_grasp", "(pick", "(pour"]
    assert world.stops == 0
    assert sum(isinstance(c, RequestPlan) for c in world.log) == 1
    final = [c for c in world.log if isinstance(c, Report)][-1]
    assert final.detail == "goal reached after 5 action(s)", final.detail


def test_bottle_lifted_during_reach_grasp_stops_waits_and_resumes(tea, planner) -> None:  # type: ignore[no-untyped-def]
    """Thesis Fig. 6.25 / 6.23: the on-condition (on bottle table) breaks, the arm stops, no plan
    exists while the bottle is in the air, and the task completes once it is put back."""
    world = SymbolicWorld(tea, planner)
    world.sense()
    world.feed(GoalGiven("g", tea.goal, 0.0))
    while not (world.running and world.running.action.args[1] == "plastic_bottle"
               and world.running.action.name == "reach_grasp"):
        world.finish()
    interrupted = str(world.running.action)
    world.state = world.state - {BOTTLE_ON_TABLE}  # a person lifts the bottle
    world.sense()
    assert world.stops == 1 and world.running is None
    assert world.logic.phase == Phase.WAITING
    waiting = [c for c in world.log if isinstance(c, Report) and c.phase == Phase.WAITING]
    assert waiting and "no plan" in waiting[-1].detail
    world.sense()  # nothing changed: no new planning request
    assert world.logic.phase == Phase.WAITING
    world.state = world.state | {BOTTLE_ON_TABLE}  # ... and puts it back
    world.sense()
    world.run_to_end()
    assert world.logic.phase == Phase.SUCCEEDED
    assert world.dispatched.count(interrupted) == 2  # the interrupted action is planned again
    causes = [c.replan_cause for c in world.log if isinstance(c, Report) and c.replan_cause]
    assert any("on-condition (on plastic_bottle table)" in cause for cause in causes)


def test_a_stale_plan_answer_is_ignored(tea, planner) -> None:  # type: ignore[no-untyped-def]
    logic = TaskControllerLogic()
    logic.handle(StateSensed(tea.init, 0.0))
    first = [c for c in logic.handle(GoalGiven("a", tea.goal, 0.0)) if isinstance(c, RequestPlan)][0]
    second = [c for c in logic.handle(GoalGiven("b", tea.goal, 0.1)) if isinstance(c, RequestPlan)][0]
    assert logic.handle(PlanFound(first.request_id, planner.plan(tea.init, tea.goal), 0.2)) == []
    commands = logic.handle(PlanFound(second.request_id, planner.plan(tea.init, tea.goal), 0.3))
    assert any(isinstance(c, Dispatch) for c in commands)


def test_unobserved_effects_trigger_replanning_after_the_timeout(tea, planner) -> None:  # type: ignore[no-untyped-def]
    world = SymbolicWorld(tea, planner)
    world.sense()
    world.feed(GoalGiven("g", tea.goal, 0.0))
    seq = world.running.seq
    world.running = None  # the action "ends" but nothing changes in the world
    world.feed(ActionFinished(seq, True, "", 1.0))
    assert world.logic.phase == Phase.VERIFYING
    world.feed(Tick(1.5))
    assert world.logic.phase == Phase.VERIFYING
    world.feed(Tick(2.1))
    causes = [c.cause for c in world.log if isinstance(c, RequestPlan)]
    assert "not sensed" in causes[-1]


def test_executor_lost_mid_action_replans_from_the_grounded_state(tea, planner) -> None:  # type: ignore[no-untyped-def]
    world = SymbolicWorld(tea, planner)
    world.sense()
    world.feed(GoalGiven("g", tea.goal, 0.0))
    world.finish()
    world.running = None  # the executor process died mid-action
    world.feed(ExecutorLost(world.time))
    assert world.running is None and world.logic.phase == Phase.RECOVERING  # nothing sent into the void
    world.sense()
    assert world.running is None
    world.feed(ExecutorBack(world.time))  # restarted by the supervisor
    assert world.running is not None  # a fresh plan from the re-grounded state was dispatched
    world.run_to_end()
    assert world.logic.phase == Phase.SUCCEEDED


ATOMS = [BOTTLE_ON_TABLE, Atom("on", ("cup", "table")), Atom("grasp", ("larm", "plastic_bottle")),
         Atom("handempty", ("larm",)), Atom("poured", ("plastic_bottle",))]


@settings(max_examples=25, deadline=None)
@given(script=st.lists(st.one_of(st.just("finish"), st.just("sense"), st.sampled_from(ATOMS)), max_size=25))
def test_invariants_under_random_disturbances(tea, planner, script) -> None:  # type: ignore[no-untyped-def]
    """Whatever a person does to the world: every dispatched action's precondition holds when it is
    dispatched (checked in the harness), a stop always precedes a new dispatch after an
    on-condition violation, and nothing is dispatched while waiting for a plan."""
    world = SymbolicWorld(tea, planner)
    world.sense()
    world.feed(GoalGiven("g", tea.goal, 0.0))
    for step in script:
        if world.logic.phase in (Phase.SUCCEEDED, Phase.FAILED):
            break
        if step == "finish" and world.running is not None:
            world.finish()
        elif isinstance(step, Atom):
            world.state = world.state ^ {step}  # toggle: a disturbance of the symbolic world
            before = world.logic.phase
            world.sense()
            if before == Phase.WAITING:
                assert world.logic.phase in (Phase.WAITING, Phase.EXECUTING, Phase.SUCCEEDED, Phase.PLANNING)
        else:
            world.sense()
    last_stop = last_dispatch = -1
    for i, command in enumerate(world.log):
        if isinstance(command, StopExecutor):
            last_stop = i
        if isinstance(command, Dispatch):
            if last_stop > last_dispatch:
                assert any(isinstance(c, RequestPlan) for c in world.log[last_stop:i])
            last_dispatch = i


def test_an_action_failing_again_and_again_is_not_retried_forever(tea, planner) -> None:  # type: ignore[no-untyped-def]
    world = SymbolicWorld(tea, planner)
    world.sense()
    world.feed(GoalGiven("g", tea.goal, 0.0))
    for attempt in range(10):
        if world.running is None:
            break
        seq, world.running = world.running.seq, None
        world.feed(ActionFinished(seq, False, "IK infeasible", float(attempt)))
    assert world.logic.phase == Phase.WAITING
    assert len(world.dispatched) == 3  # max_failures attempts from the same state, then it waits
    world.sense()  # same state: still waiting
    assert world.running is None
    requests_before = sum(isinstance(c, RequestPlan) for c in world.log)
    world.state = world.state - {Atom("on", ("cup", "table"))}  # something changed in the world
    world.sense()
    replans = [c for c in world.log if isinstance(c, RequestPlan)][requests_before:]
    assert replans and "state changed" in replans[0].cause


def test_every_phase_the_controller_reports_is_a_task_status_state() -> None:
    """The actor publishes the phase as TaskStatus.state; 'recovering' once was not one, and the
    controller's event loop died on the executor's loss."""
    from domain.messages import Stamp, TaskStatus
    from domain.task.controller import Phase

    for phase in Phase:
        if phase is Phase.IDLE:
            continue
        assert TaskStatus(stamp=Stamp(0.0, 0.0), goal_id="g", state=phase.value, detail="").state == phase.value


def test_once_the_goal_holds_a_broken_on_condition_of_the_last_action_does_not_stop_it(tea, planner) -> None:  # type: ignore[no-untyped-def]
    """The water is in the cup while the pour hand comes back upright; the empty bottle slipping
    out then (its grasp on-condition broken) is no reason to stop and replan."""
    world = SymbolicWorld(tea, planner)
    world.sense()
    world.feed(GoalGiven("g", tea.goal, 0.0))
    while world.running is None or not str(world.running.action).startswith("(pour"):
        if world.running is not None:
            world.finish()
        else:
            world.sense()
    pour = world.running.action
    poured = pour.apply(world.state)  # the effects are sensed while the action still runs
    grasp = next(lit.atom for lit in pour.on if lit.atom.predicate == "grasp")
    world.state = poured - {grasp}
    world.sense()
    assert world.stops == 0 and world.logic.phase == Phase.EXECUTING
    world.running = None
    world.feed(ActionFinished(world.logic.seq, True, "", world.time))
    world.sense()
    assert world.logic.phase == Phase.SUCCEEDED
