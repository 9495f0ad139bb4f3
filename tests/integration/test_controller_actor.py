"""The task controller actor on a real bus: the test plays grounding (symbol/state) and the
executor (exec/status), as those actors would, and checks the controller's side of the protocol."""

from __future__ import annotations

import asyncio
import time
from pathlib import Path

import numpy as np
import pytest

from bus.session import Bus, Subscription, wall_stamp
from domain.messages import ActionCommand, ActionStatus, Goal, StopCommand, SymbolState, TaskStatus
from domain.task.atoms import Atom
from domain.task.model import TaskModel, load_task
from tests.integration.conftest import ActorProcesses, wait_alive

PDDL = Path(__file__).resolve().parents[2] / "pddl" / "tea"


@pytest.fixture(scope="module")
def tea() -> TaskModel:
    return load_task((PDDL / "domain.pddl").read_text(), (PDDL / "problem.pddl").read_text())


def symbols(tea: TaskModel, state: frozenset[Atom]) -> SymbolState:
    atoms = tea.all_atoms()
    return SymbolState(stamp=wall_stamp(), atoms=tuple(map(str, atoms)),
                       values=np.array([a in state for a in atoms]), sensed_time_s=np.zeros(len(atoms)))


async def next_of(sub: Subscription, cls: type, timeout: float = 10.0, where=lambda m: True):  # type: ignore[no-untyped-def]
    async with asyncio.timeout(timeout):
        while True:
            msg = (await sub.get()).decode(cls)
            if where(msg):
                return msg


async def start(router: Bus, actors: ActorProcesses) -> dict[str, Subscription]:
    subs = {name: router.subscribe(key, capacity=512) for name, key in
            (("status", "task/status"), ("command", "exec/command"), ("stop", "exec/stop"))}
    actors.start("actors.controller", "controller")
    await wait_alive(router, "controller", timeout=30)
    await asyncio.sleep(0.3)
    return subs


async def test_tea_task_runs_to_success_through_the_protocol(router: Bus, actors: ActorProcesses, tea: TaskModel) -> None:
    subs = await start(router, actors)
    state = tea.init
    router.put("symbol/state", symbols(tea, state))
    router.put("task/goal", Goal(stamp=wall_stamp(), goal_id="tea", pddl="(poured cup)"))
    executed = []
    for _ in range(8):
        command = await next_of(subs["command"], ActionCommand, timeout=20)
        action = tea.ground(command.name, command.args)
        executed.append(str(action))
        router.put("exec/status", ActionStatus(stamp=wall_stamp(), seq=command.seq, name=command.name, state="running"))
        state = action.apply(state)
        router.put("symbol/state", symbols(tea, state))
        router.put("exec/status", ActionStatus(stamp=wall_stamp(), seq=command.seq, name=command.name, state="succeeded"))
        if Atom("poured", ("cup",)) in state:
            break
    final = await next_of(subs["status"], TaskStatus, where=lambda s: s.state in ("succeeded", "failed"))
    assert final.state == "succeeded" and final.goal_id == "tea"
    assert [a.split()[0] for a in executed] == ["(reach_grasp", "(pick", "(reach_grasp", "(pick", "(pour"]


async def test_bad_goals_are_rejected_on_the_status_key_and_nothing_moves(router: Bus, actors: ActorProcesses,
                                                                        tea: TaskModel) -> None:
    subs = await start(router, actors)
    for goal_id, text, fragment in (("g1", "(fly cup)", "unknown predicate 'fly'"),
                                    ("g2", "(poured teapot)", "unknown object 'teapot'"),
                                    ("g3", "(poured cup", "not valid PDDL"),
                                    ("g3u", "(and (poured cup) (poured plastic_bottle))", "unsatisfiable")):
        router.put("task/goal", Goal(stamp=wall_stamp(), goal_id=goal_id, pddl=text))
        status = await next_of(subs["status"], TaskStatus, where=lambda s, g=goal_id: s.goal_id == g)
        assert status.state == "rejected" and fragment in status.detail
    router.put("symbol/state", symbols(tea, tea.init - {Atom("poured", ("plastic_bottle",))}))
    await asyncio.sleep(0.3)
    router.put("task/goal", Goal(stamp=wall_stamp(), goal_id="g4", pddl="(poured cup)"))
    waiting = await next_of(subs["status"], TaskStatus, where=lambda s: s.goal_id == "g4" and s.state == "waiting")
    assert "no plan" in waiting.detail
    with pytest.raises(TimeoutError):
        await next_of(subs["command"], ActionCommand, timeout=1.0)


async def test_on_condition_violation_stops_then_replans_after_the_bottle_returns(
        router: Bus, actors: ActorProcesses, tea: TaskModel) -> None:
    subs = await start(router, actors)
    state = tea.init
    router.put("symbol/state", symbols(tea, state))
    router.put("task/goal", Goal(stamp=wall_stamp(), goal_id="tea", pddl="(poured cup)"))
    while True:  # run until the arm reaches for the bottle
        command = await next_of(subs["command"], ActionCommand, timeout=20)
        if command.name == "reach_grasp" and command.args[1] == "plastic_bottle":
            break
        action = tea.ground(command.name, command.args)
        state = action.apply(state)
        router.put("symbol/state", symbols(tea, state))
        router.put("exec/status", ActionStatus(stamp=wall_stamp(), seq=command.seq, name=command.name, state="succeeded"))
    lifted = state - {Atom("on", ("plastic_bottle", "table"))}
    sent = time.monotonic()
    router.put("symbol/state", symbols(tea, lifted))
    stop = await next_of(subs["stop"], StopCommand, timeout=5)
    assert time.monotonic() - sent < 1.0
    assert "(on plastic_bottle table)" in stop.reason
    router.put("exec/status", ActionStatus(stamp=wall_stamp(), seq=command.seq, name=command.name, state="stopped"))
    waiting = await next_of(subs["status"], TaskStatus, where=lambda s: s.state == "waiting")
    assert "no plan" in waiting.detail
    router.put("symbol/state", symbols(tea, state))  # the bottle is back on the table
    again = await next_of(subs["command"], ActionCommand, timeout=20)
    assert (again.name, again.args) == (command.name, command.args) and again.seq > command.seq
