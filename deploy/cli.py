"""The `hyoka` command: run a system, inspect it, give it goals, disturb the simulator, echo keys.

  hyoka up [--system FILE]           run the supervisor (router + every actor) until Ctrl-C/SIGTERM
  hyoka status [--json]              each actor's process, liveliness, restarts and counters
  hyoka goal "(poured cup)" [--wait] publish a goal; with --wait print the task's outcome
  hyoka disturb KIND key=value ...   send a disturbance to the simulator (acknowledged)
  hyoka param ACTOR key=value ...    change an actor's parameters at run time
  hyoka echo KEY [--count N]         print the decoded messages on a key expression
  hyoka walk straight|turn|side X    walk from where odometry says the robot is (m or rad)
  hyoka stop                         stop arm motions now and walking at the next breakpoint
  hyoka joints NAME=RAD ... [--time S]  move joints to targets (a trajectory through the sim actor)
  hyoka gripper left|right open|close
  hyoka router [--listen EP]         run a bare Zenoh router (for multi-host set-ups)
"""

from __future__ import annotations

import argparse
import asyncio
import json
import signal
import sys
import time
import uuid
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from actors.logging import configure_logging
from bus import keys as K
from bus.config import DEFAULT_ENDPOINT, BusConfig
from bus.errors import BusError, CodecError, RequestError
from bus.session import Bus, wall_stamp
from deploy.errors import DeployError
from deploy.render import status_table, to_plain
from deploy.supervisor import STATUS_SERVICE, Supervisor
from deploy.system import load_system
from domain.errors import DomainError
from domain.messages import (
    Disturbance,
    Goal,
    GripperCommand,
    JointTrajectoryCommand,
    ParamState,
    ParamUpdate,
    PoseStamped,
    StatusRequest,
    StepTarget,
    StopCommand,
    SupervisorStatus,
    TaskStatus,
    WalkCommand,
)


def parse_value(text: str) -> Any:
    """A command-line value: JSON when it parses (numbers, true/false, lists), else the string."""
    try:
        return json.loads(text)
    except json.JSONDecodeError:
        return text


def parse_assignments(items: Sequence[str]) -> dict[str, Any]:
    """["dx=0.1", "object=bottle"] → {"dx": 0.1, "object": "bottle"}; raises DeployError otherwise."""
    out: dict[str, Any] = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise DeployError(f"expected key=value, got {item!r}")
        out[key] = parse_value(value)
    return out


def client_config(args: argparse.Namespace) -> BusConfig:
    return BusConfig.from_env(mode="client", connect=args.connect, robot=args.robot, listen=[])


async def cmd_up(args: argparse.Namespace) -> int:
    system = load_system(args.system)
    if args.listen:
        from dataclasses import replace

        system = replace(system, listen=tuple(args.listen))
    supervisor = Supervisor(system, log_dir=Path(args.log_dir) if args.log_dir else None)
    stop = asyncio.Event()
    loop = asyncio.get_running_loop()
    for sig in (signal.SIGTERM, signal.SIGINT):
        loop.add_signal_handler(sig, stop.set)
    if args.duration:
        loop.call_later(args.duration, stop.set)
    await supervisor.run(stop)
    return 0


async def cmd_status(args: argparse.Namespace) -> int:
    async with Bus(client_config(args)) as bus:
        status = await bus.request(STATUS_SERVICE, StatusRequest(stamp=wall_stamp(), requester="cli"),
                                   timeout=args.timeout, expected=SupervisorStatus)
    print(json.dumps(to_plain(status)) if args.json else status_table(status))
    return 0


async def cmd_goal(args: argparse.Namespace) -> int:
    goal = Goal(stamp=wall_stamp(), goal_id=args.id or uuid.uuid4().hex[:8], pddl=args.pddl, deadline_s=args.deadline)
    async with Bus(client_config(args)) as bus:
        statuses = bus.subscribe(K.TASK_STATUS) if args.wait else None
        await asyncio.sleep(0.2)  # let the subscription reach the router before the goal goes out
        bus.put(K.TASK_GOAL, goal)
        print(json.dumps({"published": K.TASK_GOAL, "goal_id": goal.goal_id, "pddl": goal.pddl}))
        if statuses is None:
            return 0
        deadline = time.monotonic() + args.timeout
        seen_final = False
        while time.monotonic() < deadline:
            try:
                received = await asyncio.wait_for(statuses.get(), deadline - time.monotonic())
                status = received.decode(TaskStatus)
            except TimeoutError:
                break
            except CodecError as exc:
                print(json.dumps({"malformed_status": str(exc)}), file=sys.stderr)
                continue
            if status.goal_id != goal.goal_id:
                continue
            print(json.dumps(to_plain(status)))
            if status.final:
                seen_final = True
                return 0 if status.state == "succeeded" else 1
        if not seen_final:
            print(json.dumps({"goal_id": goal.goal_id, "outcome": "no final status within timeout",
                              "timeout_s": args.timeout}))
        return 3


async def cmd_disturb(args: argparse.Namespace) -> int:
    disturbance = Disturbance(stamp=wall_stamp(), kind=args.kind, args=parse_assignments(args.args))
    return await ask(args, K.SIM_DISTURB, disturbance)


async def cmd_param(args: argparse.Namespace) -> int:
    update = ParamUpdate(stamp=wall_stamp(), values=parse_assignments(args.values), source="cli")
    async with Bus(client_config(args)) as bus:
        states = bus.subscribe(K.PARAM_STATE.format(actor=args.actor))
        await asyncio.sleep(0.2)
        bus.put(K.PARAM.format(actor=args.actor), update)
        try:
            received = await asyncio.wait_for(states.get(), args.timeout)
        except TimeoutError:
            print(f"no answer from actor {args.actor!r} within {args.timeout} s (is it running?)", file=sys.stderr)
            return 3
    state = received.decode(ParamState)
    print(json.dumps(to_plain(state)))
    return 1 if state.rejected else 0


async def cmd_echo(args: argparse.Namespace) -> int:
    async with Bus(client_config(args)) as bus:
        sub = bus.subscribe(args.key, latest_only=args.latest, capacity=1024)
        count = 0
        end = time.monotonic() + args.duration if args.duration else None
        while args.count is None or count < args.count:
            timeout = None if end is None else end - time.monotonic()
            if timeout is not None and timeout <= 0:
                break
            try:
                received = await asyncio.wait_for(sub.get(), timeout)
            except TimeoutError:
                break
            count += 1
            try:
                body = to_plain(received.decode(), full_arrays=args.full)
            except CodecError as exc:
                body = {"malformed": str(exc), "bytes": len(received.payload)}
            print(json.dumps({"key": received.key, "msg": body}), flush=True)
    return 0


async def cmd_walk(args: argparse.Namespace) -> int:
    import math

    import numpy as np

    from sim.walking import patterns

    async with Bus(client_config(args)) as bus:
        odometry = bus.subscribe(K.ODOMETRY, latest_only=True)
        try:
            pose = (await asyncio.wait_for(odometry.get(), args.timeout)).decode(PoseStamped)
        except TimeoutError:
            print(f"no odometry on {bus.keys.key(K.ODOMETRY)} within {args.timeout} s (is the sim running?)",
                  file=sys.stderr)
            return 3
        x, y = float(pose.pose.position[0]), float(pose.pose.position[1])
        qx, qy, qz, qw = (float(v) for v in pose.pose.orientation)
        yaw = math.atan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz))
        make = {"straight": patterns.straight, "turn": patterns.turn, "side": patterns.side_step}[args.pattern]
        steps = make(args.amount, start=(x, y, yaw))
        targets = []
        for step in steps:
            t = np.eye(4)
            t[:3, :3] = step.rotation
            t[:3, 3] = step.position
            targets.append(StepTarget(side=step.side, pose=t, swing_height_m=step.swing_height_m, duration_s=step.duration_s))
        command = WalkCommand(stamp=wall_stamp(), command_id=uuid.uuid4().hex[:8], steps=tuple(targets),
                              step_duration_s=args.step_duration, double_support_ratio=args.double_support)
        ack = await bus.request(K.ROBOT_WALK, command, timeout=args.timeout)
    print(json.dumps(to_plain(ack)))
    return 0


async def ask(args: argparse.Namespace, topic: str, msg: Any) -> int:
    """Send one request, print the reply as JSON; errors surface as BusError/RequestError (exit 2)."""
    async with Bus(client_config(args)) as bus:
        reply = await bus.request(topic, msg, timeout=args.timeout)
    print(json.dumps(to_plain(reply)))
    return 0


async def cmd_stop(args: argparse.Namespace) -> int:
    return await ask(args, K.ROBOT_STOP, StopCommand(stamp=wall_stamp(), reason=args.reason))


async def cmd_joints(args: argparse.Namespace) -> int:
    import numpy as np

    targets = parse_assignments(args.targets)
    bad = {k: v for k, v in targets.items() if not isinstance(v, int | float)}
    if bad:
        raise DeployError(f"joint targets must be numbers [rad], got {bad}")
    command = JointTrajectoryCommand(stamp=wall_stamp(), command_id=uuid.uuid4().hex[:8], names=tuple(targets),
                                     times_s=np.array([args.time]), positions=np.array([list(targets.values())], float))
    return await ask(args, K.ROBOT_TRAJECTORY, command)


async def cmd_gripper(args: argparse.Namespace) -> int:
    command = GripperCommand(stamp=wall_stamp(), command_id=uuid.uuid4().hex[:8], side=args.side,
                             close=args.action == "close")
    return await ask(args, K.ROBOT_GRIPPER, command)


async def cmd_router(args: argparse.Namespace) -> int:
    config = BusConfig(mode="router", connect=tuple(args.connect or ()), listen=tuple(args.listen or [DEFAULT_ENDPOINT]))
    stop = asyncio.Event()
    loop = asyncio.get_running_loop()
    for sig in (signal.SIGTERM, signal.SIGINT):
        loop.add_signal_handler(sig, stop.set)
    async with Bus(config, zenoh_config_file=args.config) as bus:
        where = {"config": args.config} if args.config else {"listen": list(config.listen), "connect": list(config.connect)}
        print(json.dumps({"router": bus.zid(), **where}), flush=True)
        await stop.wait()
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="hyoka", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)

    def common(p: argparse.ArgumentParser) -> None:
        p.add_argument("--connect", action="append", default=None, help=f"router endpoint (default {DEFAULT_ENDPOINT})")
        p.add_argument("--robot", default=None, help="robot name in keys (default talos)")
        p.add_argument("--timeout", type=float, default=5.0, help="seconds to wait for answers")

    p = sub.add_parser("up", help="run the supervisor with a system description")
    p.add_argument("--system", default=None, help="system TOML (default deploy/system.toml)")
    p.add_argument("--listen", action="append", default=None, help="override the router's listen endpoint")
    p.add_argument("--log-dir", default=None, help="write each actor's log to DIR/<actor>.log")
    p.add_argument("--duration", type=float, default=None, help="stop by itself after this many seconds")
    p.set_defaults(func=cmd_up)

    p = sub.add_parser("status", help="print each actor's health")
    common(p)
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_status)

    p = sub.add_parser("goal", help="publish a PDDL goal")
    common(p)
    p.add_argument("pddl", help='goal in PDDL syntax, e.g. "(poured cup)"')
    p.add_argument("--id", default=None)
    p.add_argument("--deadline", type=float, default=None, help="deadline duration t_d [s]")
    p.add_argument("--wait", action="store_true", help="print task status until a final state")
    p.set_defaults(func=cmd_goal)

    p = sub.add_parser("disturb", help="disturb the simulator: slide, lift, cable, push, drop")
    common(p)
    p.add_argument("kind")
    p.add_argument("args", nargs="*", help="key=value arguments, SI units")
    p.set_defaults(func=cmd_disturb)

    p = sub.add_parser("param", help="change an actor's parameters")
    common(p)
    p.add_argument("actor")
    p.add_argument("values", nargs="+", help="key=value")
    p.set_defaults(func=cmd_param)

    p = sub.add_parser("echo", help="print decoded messages on a key expression")
    common(p)
    p.add_argument("key", help='relative ("sensor/**") or absolute ("hyoka/talos/**") key expression')
    p.add_argument("--count", type=int, default=None)
    p.add_argument("--duration", type=float, default=None)
    p.add_argument("--latest", action="store_true", help="latest-only delivery")
    p.add_argument("--full", action="store_true", help="print arrays in full")
    p.set_defaults(func=cmd_echo)

    p = sub.add_parser("walk", help="walk a simple pattern from the odometry pose")
    common(p)
    p.add_argument("pattern", choices=("straight", "turn", "side"))
    p.add_argument("amount", type=float, help="distance [m] (straight, side) or angle [rad] (turn)")
    p.add_argument("--step-duration", type=float, default=0.9, help="step duration [s]")
    p.add_argument("--double-support", type=float, default=0.2, help="double-support ratio [-]")
    p.set_defaults(func=cmd_walk)

    p = sub.add_parser("stop", help="stop the robot (walking at the next double support)")
    common(p)
    p.add_argument("--reason", default="operator")
    p.set_defaults(func=cmd_stop)

    p = sub.add_parser("joints", help="move joints to targets through the robot interface")
    common(p)
    p.add_argument("targets", nargs="+", help="joint=radians, e.g. head_1_joint=0.7")
    p.add_argument("--time", type=float, default=2.0, help="duration of the motion [s]")
    p.set_defaults(func=cmd_joints)

    p = sub.add_parser("gripper", help="open or close a gripper")
    common(p)
    p.add_argument("side", choices=("left", "right"))
    p.add_argument("action", choices=("open", "close"))
    p.set_defaults(func=cmd_gripper)

    p = sub.add_parser("router", help="run a bare Zenoh router")
    p.add_argument("--config", default=None, help="a Zenoh JSON5 config file (e.g. deploy/configs/*.json5)")
    p.add_argument("--listen", action="append", default=None)
    p.add_argument("--connect", action="append", default=None)
    p.set_defaults(func=cmd_router)
    return parser


def main(argv: Sequence[str] | None = None) -> None:
    args = build_parser().parse_args(argv)
    configure_logging("info")
    try:
        code = asyncio.run(args.func(args))
    except (DeployError, BusError, RequestError, DomainError) as exc:
        print(f"hyoka {args.command}: {exc}", file=sys.stderr)
        code = 2
    except KeyboardInterrupt:
        code = 130
    sys.exit(code)


if __name__ == "__main__":
    main()
