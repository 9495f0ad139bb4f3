"""Task-controller benchmark: time from an on-condition violation being sensed to the stop
command, and time to a new plan, through the real controller actor on a real bus.

The benchmark plays grounding and executor (as tests/integration/test_controller_actor.py does):
it starts the tea goal, waits for (reach_grasp ... plastic_bottle table), then publishes a symbol
state without (on plastic_bottle table) and times the StopCommand; then puts the bottle back and
times the next ActionCommand (a replan; first from a new state, then memoised). Prints one JSON
object per line.   .venv/bin/python bench/controller.py [--rounds 10]
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from bus.config import BusConfig  # noqa: E402
from bus.session import Bus, Subscription, wall_stamp  # noqa: E402
from domain.messages import ActionCommand, ActionStatus, Goal, StopCommand, SymbolState, TaskPlan  # noqa: E402
from domain.task.atoms import Atom  # noqa: E402
from domain.task.model import load_task  # noqa: E402

ON = Atom("on", ("plastic_bottle", "table"))


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


async def next_of(sub: Subscription, cls: type, timeout: float = 30.0, where=lambda m: True):  # type: ignore[no-untyped-def]
    async with asyncio.timeout(timeout):
        while True:
            msg = (await sub.get()).decode(cls)
            if where(msg):
                return msg


async def run(rounds: int) -> None:
    tea = load_task((ROOT / "pddl/tea/domain.pddl").read_text(), (ROOT / "pddl/tea/problem.pddl").read_text())
    atoms = tea.all_atoms()

    def symbols(state: frozenset[Atom]) -> SymbolState:
        return SymbolState(stamp=wall_stamp(), atoms=tuple(map(str, atoms)), values=np.array([a in state for a in atoms]),
                           sensed_time_s=np.zeros(len(atoms)))

    endpoint = f"tcp/127.0.0.1:{free_port()}"
    async with Bus(BusConfig(mode="router", connect=(), listen=(endpoint,))) as bus:
        env = {**os.environ, "HYOKA_ZENOH_CONNECT": endpoint, "HYOKA_ZENOH_LISTEN": ""}
        proc = subprocess.Popen([sys.executable, "-m", "actors.controller", "--name", "controller"], cwd=ROOT, env=env,
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            commands = bus.subscribe("exec/command", capacity=256)
            stops = bus.subscribe("exec/stop", capacity=256)
            plans = bus.subscribe("task/plan", capacity=256)
            alive = bus.watch_liveliness("alive/controller")
            async with asyncio.timeout(60):
                while not (await alive.get())[1]:
                    pass
            await asyncio.sleep(0.5)
            state = tea.init
            bus.put("symbol/state", symbols(state))
            bus.put("task/goal", Goal(stamp=wall_stamp(), goal_id="bench", pddl="(poured cup)"))
            while True:
                command = await next_of(commands, ActionCommand)
                if command.name == "reach_grasp" and command.args[1] == "plastic_bottle":
                    break
                state = tea.ground(command.name, command.args).apply(state)
                bus.put("symbol/state", symbols(state))
                bus.put("exec/status", ActionStatus(stamp=wall_stamp(), seq=command.seq, name=command.name,
                                                    state="succeeded"))
            stop_ms, replan_ms, planner_ms = [], [], []
            for _ in range(rounds):
                sent = time.perf_counter()
                bus.put("symbol/state", symbols(state - {ON}))
                await next_of(stops, StopCommand)
                stop_ms.append((time.perf_counter() - sent) * 1e3)
                bus.put("exec/status", ActionStatus(stamp=wall_stamp(), seq=command.seq, name=command.name, state="stopped"))
                plan = await next_of(plans, TaskPlan, where=lambda p: "on-condition" in p.cause)  # none: bottle in the air
                planner_ms.append(plan.planning_time_s * 1e3)
                await asyncio.sleep(0.2)
                sent = time.perf_counter()
                bus.put("symbol/state", symbols(state))
                plan = await next_of(plans, TaskPlan, where=lambda p: "state changed" in p.cause)
                command = await next_of(commands, ActionCommand)
                replan_ms.append((time.perf_counter() - sent) * 1e3)
                planner_ms.append(plan.planning_time_s * 1e3)
            for name, values in (("violation_to_stop_ms", stop_ms), ("state_change_to_new_dispatch_ms", replan_ms),
                                 ("planner_call_ms", planner_ms)):
                arr = np.array(values)
                print(json.dumps({"bench": "controller", "metric": name, "n": len(arr),
                                  "p50": round(float(np.percentile(arr, 50)), 2),
                                  "p95": round(float(np.percentile(arr, 95)), 2),
                                  "first": round(float(arr[0]), 2), "max": round(float(arr.max()), 2)}), flush=True)
        finally:
            proc.terminate()
            proc.wait(timeout=10)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--rounds", type=int, default=10)
    asyncio.run(run(parser.parse_args().rounds))


if __name__ == "__main__":
    main()
