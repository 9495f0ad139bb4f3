"""`make demo`: start a system under the supervisor, give it a goal, show what each actor did.

`make demo` runs the tea task (deploy/systems/tea.toml: the simulated TALOS at the table, its
sensors, tracker, grounding, IK, footstep planner, task controller and executor: the robot walks
to the table, grasps both items and pours); without --system the system is the clock and echo
actors. The demo waits for the grounded state, publishes the goal "(poured cup)",
prints every task status it sees, calls the echo service if there is one, records every action's
perception/planning/execution times from exec/status into a timeline (JSON and PNG under
out/demo/), and prints the supervisor's table of actors with their counters before stopping.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import sys
import time
from pathlib import Path

from actors.logging import configure_logging
from bus import keys as K
from bus.config import BusConfig
from bus.errors import BusError, RequestError
from bus.session import Bus, wall_stamp
from deploy.png import write_png
from deploy.render import status_table, to_plain
from deploy.supervisor import STATUS_SERVICE, Supervisor
from deploy.system import load_system
from domain.messages import (
    ActionStatus,
    EchoReply,
    EchoRequest,
    Goal,
    StatusRequest,
    SupervisorStatus,
    SymbolState,
    TaskStatus,
)
from domain.report.timeline import ActionTiming, render, totals


async def wait_until_all_alive(bus: Bus, timeout_s: float) -> SupervisorStatus:
    deadline = time.monotonic() + timeout_s
    while True:
        try:
            status = await bus.request(STATUS_SERVICE, StatusRequest(stamp=wall_stamp()), expected=SupervisorStatus)
            if all(a.alive for a in status.actors):
                return status
        except RequestError:
            pass
        if time.monotonic() > deadline:
            raise TimeoutError(f"actors not all alive after {timeout_s} s")
        await asyncio.sleep(0.2)


async def demo(system_path: str | None, goal_text: str, seconds: float, log_dir: Path) -> int:
    system = load_system(system_path)
    supervisor = Supervisor(system, log_dir=log_dir)
    stop = asyncio.Event()
    running = asyncio.create_task(supervisor.run(stop))
    await asyncio.sleep(0.3)
    if running.done():  # e.g. the router port is taken
        running.result()
    config = BusConfig(mode="peer", connect=tuple(system.listen), listen=(), robot=system.robot)
    try:
        async with Bus(config) as bus:
            print(f"== system {system.name!r}: starting {[a.name for a in system.actors]}", flush=True)
            await wait_until_all_alive(bus, 180.0)
            if any(a.module == "actors.grounding" for a in system.actors):
                await _wait_until_grounded(bus, 90.0)
            statuses = bus.subscribe(K.TASK_STATUS)
            actions = bus.subscribe(K.EXEC_STATUS, capacity=1024)
            await asyncio.sleep(0.2)
            goal = Goal(stamp=wall_stamp(), goal_id="demo-1", pddl=goal_text)
            started = time.time()
            bus.put(K.TASK_GOAL, goal)
            print(f"== published goal {goal.pddl!r} on {bus.keys.key(K.TASK_GOAL)}", flush=True)
            if any(a.module == "actors.echo" for a in system.actors):
                reply = await bus.request(K.RPC.format(service="echo"), EchoRequest(stamp=wall_stamp(), text="hello"),
                                          expected=EchoReply)
                print(f"== rpc/echo answered {reply.text!r} (served {reply.served})", flush=True)
            timeline = asyncio.create_task(_record_actions(actions, started))
            end = time.monotonic() + seconds
            while time.monotonic() < end:
                try:
                    received = await asyncio.wait_for(statuses.get(), end - time.monotonic())
                except TimeoutError:
                    break
                status = received.decode(TaskStatus)
                print("== task status:", json.dumps(to_plain(status)), flush=True)
                if status.goal_id == goal.goal_id and status.final:
                    break
            timeline.cancel()
            timings = await _finished(timeline)
            _save_timeline(timings, log_dir.parent)
            await asyncio.sleep(1.2)  # one more health period so the counters are current
            final = await bus.request(STATUS_SERVICE, StatusRequest(stamp=wall_stamp()), expected=SupervisorStatus)
            print("== what each actor did:")
            print(status_table(final), flush=True)
            print(f"== each actor's JSON log: {log_dir}/<actor>.log", flush=True)
    finally:
        stop.set()
        await running
    print("== stopped cleanly")
    return 0


async def _wait_until_grounded(bus: Bus, timeout_s: float) -> None:
    """Until the grounding publishes the symbolic state, so the task starts from it; prints which
    atoms hold and which of them the sensors have confirmed (a robot away from the table sees the
    items only once it has walked there: until then the task's initial state stands)."""
    symbols = bus.subscribe(K.SYMBOL_STATE, latest_only=True)
    state = (await asyncio.wait_for(symbols.get(), timeout_s)).decode(SymbolState)
    held = [(a, t) for a, v, t in zip(state.atoms, state.values, state.sensed_time_s, strict=True) if v]
    sensed = [a for a, t in held if t == t]  # not NaN
    print(f"== the grounding holds {', '.join(a for a, _t in held)}; sensed so far: {', '.join(sensed) or 'none'}",
          flush=True)


async def _record_actions(sub, started: float) -> list[ActionTiming]:  # type: ignore[no-untyped-def]
    """ActionTiming of every action that ended, from the executor's statuses on exec/status."""
    timings: list[ActionTiming] = []
    first_seen: dict[int, float] = {}
    try:
        async for received in sub:
            status = received.decode(ActionStatus)
            first_seen.setdefault(status.seq, status.stamp.wall_time_s)
            if status.state in ("succeeded", "failed", "stopped"):
                timings.append(ActionTiming(
                    action=status.name, start_s=max(0.0, first_seen[status.seq] - started),
                    perception_s=status.t_perception_s, planning_s=status.t_planning_s,
                    execution_s=status.t_execution_s, outcome=status.state))
    except asyncio.CancelledError:
        pass
    return timings


async def _finished(task: asyncio.Task[list[ActionTiming]]) -> list[ActionTiming]:
    try:
        return await task
    except asyncio.CancelledError:
        return []


def _save_timeline(timings: list[ActionTiming], out_dir: Path) -> None:
    out_dir.mkdir(parents=True, exist_ok=True)
    record = {"actions": [vars(t) for t in timings], "totals_s": totals(timings)}
    (out_dir / "timeline.json").write_text(json.dumps(record, indent=2))
    write_png(out_dir / "timeline.png", render(timings))
    print(f"== P/M/E timeline of {len(timings)} action(s): {json.dumps(record['totals_s'])}")
    for t in timings:
        print(f"   {t.action:<14} start {t.start_s:7.2f} s  P {t.perception_s:6.2f}  M {t.planning_s:6.2f}  "
              f"E {t.execution_s:6.2f}  {t.outcome}")
    print(f"== saved {out_dir / 'timeline.json'} and {out_dir / 'timeline.png'}", flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--system", default=None)
    parser.add_argument("--goal", default="(poured cup)")
    parser.add_argument("--seconds", type=float, default=3.0)
    parser.add_argument("--log-dir", default="out/demo/logs")
    args = parser.parse_args()
    configure_logging("warning")
    try:
        sys.exit(asyncio.run(demo(args.system, args.goal, args.seconds, Path(args.log_dir))))
    except (BusError, RequestError, TimeoutError) as exc:
        print(f"demo failed: {exc}", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
