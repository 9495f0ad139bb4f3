"""The tea task end to end (thesis 6.7): sim, sensors, tracker, grounding, IK, task controller and
executor as real processes on a real bus. The goal "(poured cup)" is given on task/goal; the task
must succeed, the executed plan must be Fig. 6.22's (grasp and pick the bottle and the cup,
pour), no action may fail, and the cup must be held above the table at the end (ground truth,
read by the test only; masses are not on the bus, so the water is seen only through the
grounding's (poured cup)).

The system is the one of deploy/systems/tea.toml (without the footstep planner: no walking here).
"""

from __future__ import annotations

import asyncio
import json
import os
import time
import tomllib
from pathlib import Path

import pytest

from bus.session import Bus, Subscription, wall_stamp
from domain.messages import (
    ActionCommand,
    ActionStatus,
    Disturbance,
    Goal,
    SimTruth,
    SymbolState,
    TaskStatus,
)
from tests.integration.conftest import ActorProcesses, wait_alive

REPO = Path(__file__).resolve().parents[2]
FIG_6_22 = [
    "reach_grasp larm plastic_bottle table",
    "pick larm plastic_bottle table",
    "reach_grasp rarm cup table",
    "pick rarm cup table",
    "pour larm rarm plastic_bottle cup",
]
"""Thesis Fig. 6.22: the bottle with the left hand, the cup with the right, then pour. Grasping
the cup first is an equivalent plan."""
TASK_TIMEOUT_S = 150.0

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(
        not os.environ.get("HYOKA_TEA_E2E"),
        reason="the tea task does not complete yet (docs/executor.md, 'State'): grasps land 1-7 cm off "
               "under the walking controller and the tracker loses or misplaces held items; run with "
               "HYOKA_TEA_E2E=1",
    ),
]


def tea_system() -> dict[str, dict]:
    system = tomllib.loads((REPO / "deploy" / "systems" / "tea.toml").read_text())
    return {a["name"]: a for a in system["actor"]}


def equivalent_to_fig_6_22(executed: list[str]) -> bool:
    """Fig. 6.22 up to the order of the two grasps and which arm takes which item: each item is
    grasped and picked by one arm from the table, then the bottle's arm pours into the cup's arm."""
    steps = [s.split() for s in executed]
    if [s[0] for s in steps] not in (["reach_grasp", "pick", "reach_grasp", "pick", "pour"],):
        return False
    arm_of = {}
    for (_g, *g_args), (_p, *p_args) in ((steps[0], steps[1]), (steps[2], steps[3])):
        if g_args != p_args or g_args[2] != "table":
            return False
        arm_of[g_args[1]] = g_args[0]
    return (set(arm_of) == {"plastic_bottle", "cup"} and arm_of["plastic_bottle"] != arm_of["cup"]
            and steps[4][1:] == [arm_of["plastic_bottle"], arm_of["cup"], "plastic_bottle", "cup"])


async def start_tea(router: Bus, actors: ActorProcesses) -> None:
    system = tea_system()
    for name in ("sim", "sensors", "tracker", "grounding", "ik", "controller", "executor"):
        actor = system[name]
        actors.start(actor["module"], name, json.dumps(actor.get("params", {})))
    for name in ("sim", "sensors", "tracker", "grounding", "ik", "controller", "executor"):
        await wait_alive(router, name, timeout=90)


async def wait_tracked(symbols: Subscription, timeout: float = 60.0) -> SymbolState:
    """Until the grounding has sensed (on item table) for both items from tracked poses."""
    async with asyncio.timeout(timeout):
        while True:
            state = (await symbols.get()).decode(SymbolState)
            sensed = dict(zip(state.atoms, state.sensed_time_s, strict=True))
            values = dict(zip(state.atoms, state.values, strict=True))
            keys = ("(on plastic_bottle table)", "(on cup table)")
            if all(sensed[k] == sensed[k] and values[k] for k in keys):  # sensed (not NaN) and true
                return state


async def run_task(router: Bus, statuses: Subscription, commands: Subscription, actions: Subscription,
                   on_action=None) -> tuple[TaskStatus, list[str], list[ActionStatus], list[TaskStatus]]:  # type: ignore[no-untyped-def]
    router.put("task/goal", Goal(stamp=wall_stamp(), goal_id="tea", pddl="(poured cup)"))
    executed: list[str] = []
    reports: list[ActionStatus] = []
    history: list[TaskStatus] = []
    final: TaskStatus | None = None

    async def collect_commands() -> None:
        while True:
            cmd = (await commands.get()).decode(ActionCommand)
            executed.append(" ".join((cmd.name, *cmd.args)))
            if on_action is not None:
                await on_action(cmd)

    async def collect_actions() -> None:
        while True:
            reports.append((await actions.get()).decode(ActionStatus))

    tasks = [asyncio.ensure_future(collect_commands()), asyncio.ensure_future(collect_actions())]
    try:
        async with asyncio.timeout(TASK_TIMEOUT_S):
            while final is None:
                status = (await statuses.get()).decode(TaskStatus)
                history.append(status)
                if status.goal_id == "tea" and status.final:
                    final = status
    except TimeoutError:
        pytest.fail(f"the tea task did not finish in {TASK_TIMEOUT_S} s; executed {len(executed)} actions, the last {executed[-6:]}; "
                    f"task statuses {[(s.state, s.detail) for s in history][-8:]}; "
                    f"last action reports {[(r.name, r.state, r.detail) for r in reports][-5:]}")
    finally:
        await asyncio.sleep(0.5)
        for t in tasks:
            t.cancel()
    return final, executed, reports, history


def timeline(reports: list[ActionStatus]) -> list[dict]:
    done = [r for r in reports if r.state in ("succeeded", "failed", "stopped")]
    return [{"seq": r.seq, "action": r.name, "state": r.state, "P_s": round(r.t_perception_s, 2),
             "M_s": round(r.t_planning_s, 2), "E_s": round(r.t_execution_s, 2), "detail": r.detail} for r in done]


async def test_tea_task_pours_water_into_the_cup_with_the_thesis_plan(router: Bus, actors: ActorProcesses) -> None:
    subs = {k: router.subscribe(key, capacity=1024) for k, key in
            (("status", "task/status"), ("command", "exec/command"), ("action", "exec/status"))}
    symbols = router.subscribe("symbol/state", latest_only=True)
    truths = router.subscribe("sim/truth/world", latest_only=True)
    await start_tea(router, actors)
    await wait_tracked(symbols)
    started = time.monotonic()
    final, executed, reports, history = await run_task(router, subs["status"], subs["command"], subs["action"])
    print(json.dumps({"total_s": round(time.monotonic() - started, 1), "actions": timeline(reports)}, indent=1))
    assert final.state == "succeeded", (f"task {final.state}: {final.detail}; executed {executed}; "
                                        f"replans {[s.replan_cause for s in history if s.replan_cause]}")
    assert equivalent_to_fig_6_22(executed), f"executed {executed}, not the plan of Fig. 6.22"
    assert all(r.state != "failed" for r in reports), timeline(reports)
    truth = (await truths.get()).decode(SimTruth)
    assert truth.objects["cup"].position[2] > 0.7, "the cup is not held above the table at the end"


async def test_bottle_slid_during_reach_is_followed_without_replanning(router: Bus, actors: ActorProcesses) -> None:
    subs = {k: router.subscribe(key, capacity=1024) for k, key in
            (("status", "task/status"), ("command", "exec/command"), ("action", "exec/status"))}
    symbols = router.subscribe("symbol/state", latest_only=True)
    await start_tea(router, actors)
    await wait_tracked(symbols)
    slid = []

    async def slide_bottle(cmd: ActionCommand) -> None:
        if cmd.name == "reach_grasp" and "plastic_bottle" in cmd.args and not slid:
            await asyncio.sleep(0.8)  # the arm is on its way
            for _ in range(5):  # a person slides the bottle 10 cm toward the robot's centre, 2 cm at a time
                await router.request("rpc/sim/disturb", Disturbance(
                    stamp=wall_stamp(), kind="slide", args={"object": "plastic_bottle", "dx": 0.0, "dy": -0.02}),
                    timeout=10)
                await asyncio.sleep(0.1)
            slid.append(time.monotonic())

    final, executed, reports, history = await run_task(router, subs["status"], subs["command"], subs["action"],
                                                       on_action=slide_bottle)
    print(json.dumps({"actions": timeline(reports)}, indent=1))
    assert slid, "the bottle was never slid"
    assert final.state == "succeeded", (f"task {final.state}: {final.detail}; executed {executed}")
    assert not [s for s in history if s.replan_cause], [s.replan_cause for s in history if s.replan_cause]
    assert equivalent_to_fig_6_22(executed), executed
    grasp = next(r for r in reports if r.name == "reach_grasp" and r.state == "succeeded")
    assert "after 0 re-plans" not in grasp.detail, f"the executor did not follow the slid bottle: {grasp.detail}"
