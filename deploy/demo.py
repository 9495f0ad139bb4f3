"""`make demo`: start the default system under the supervisor, give it a goal, show what each actor did.

Until the tea-task scenario exists, the default system is the clock and echo actors; the demo
publishes the goal "(poured cup)", prints every task status it sees, calls the echo service, and
prints the supervisor's table of actors with their message counters before stopping everything.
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
from deploy.render import status_table, to_plain
from deploy.supervisor import STATUS_SERVICE, Supervisor
from deploy.system import load_system
from domain.messages import (
    EchoReply,
    EchoRequest,
    Goal,
    StatusRequest,
    SupervisorStatus,
    TaskStatus,
)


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
            await wait_until_all_alive(bus, 20.0)
            statuses = bus.subscribe(K.TASK_STATUS)
            await asyncio.sleep(0.2)
            goal = Goal(stamp=wall_stamp(), goal_id="demo-1", pddl=goal_text)
            bus.put(K.TASK_GOAL, goal)
            print(f"== published goal {goal.pddl!r} on {bus.keys.key(K.TASK_GOAL)}", flush=True)
            reply = await bus.request(K.RPC.format(service="echo"), EchoRequest(stamp=wall_stamp(), text="hello"),
                                      expected=EchoReply)
            print(f"== rpc/echo answered {reply.text!r} (served {reply.served})", flush=True)
            end = time.monotonic() + seconds
            while time.monotonic() < end:
                try:
                    received = await asyncio.wait_for(statuses.get(), end - time.monotonic())
                except TimeoutError:
                    break
                status = received.decode(TaskStatus)
                print("== task status:", json.dumps(to_plain(status)), flush=True)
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
