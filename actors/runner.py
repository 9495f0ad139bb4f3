"""Command-line entry of every actor process: `python -m actors.<name> --name N --params JSON`.

Parses the common options, configures JSON logging, runs the actor until SIGTERM/SIGINT, and
exits 0 on a clean stop, 2 on bad options or parameters, 1 when setup or the run fails.
"""

from __future__ import annotations

import argparse
import asyncio
import ctypes
import json
import os
import signal
import sys
from collections.abc import Sequence

from actors.base import Actor, ActorError
from actors.logging import configure_logging, get_logger
from bus.config import BusConfig
from bus.errors import BusError


def parse_args(actor_cls: type[Actor], argv: Sequence[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog=f"python -m {actor_cls.__module__}", description=actor_cls.__doc__)
    parser.add_argument("--name", default=actor_cls.__module__.rsplit(".", 1)[-1], help="actor name (keys, logs)")
    parser.add_argument("--params", default="{}", help="parameters as a JSON object")
    parser.add_argument("--robot", default=None, help="robot name in keys (env HYOKA_ROBOT)")
    parser.add_argument("--mode", default=None, choices=("peer", "client", "router"), help="zenoh mode")
    parser.add_argument("--connect", action="append", default=None, help="zenoh endpoint to connect to")
    parser.add_argument("--listen", action="append", default=None, help="zenoh endpoint to listen on")
    parser.add_argument("--log-level", default="info", choices=("debug", "info", "warning", "error"))
    return parser.parse_args(argv)


def die_with_supervisor() -> None:
    """When started by a supervisor (HYOKA_SUPERVISOR_PID), ask Linux to SIGTERM this process if the
    supervisor dies, so no actor outlives it; exits at once if the supervisor is already gone."""
    expected = os.environ.get("HYOKA_SUPERVISOR_PID")
    if not expected or not sys.platform.startswith("linux"):
        return
    pr_set_pdeathsig = 1
    libc = ctypes.CDLL(None, use_errno=True)
    libc.prctl(pr_set_pdeathsig, signal.SIGTERM, 0, 0, 0)
    if str(os.getppid()) != expected:
        sys.exit(0)


def run_actor(actor_cls: type[Actor], argv: Sequence[str] | None = None) -> int:
    """Build the actor from the command line and run it; returns the process exit code."""
    die_with_supervisor()
    args = parse_args(actor_cls, argv)
    configure_logging(args.log_level)
    log = get_logger(actor=args.name)
    try:
        params = json.loads(args.params)
        if not isinstance(params, dict):
            raise ValueError("--params must be a JSON object")
        config = BusConfig.from_env(robot=args.robot, mode=args.mode, connect=args.connect, listen=args.listen)
        actor = actor_cls(args.name, params, config)
    except (ValueError, ActorError, BusError) as exc:
        log.error("actor_bad_configuration", error=str(exc))
        return 2

    async def main() -> None:
        stop = asyncio.Event()
        loop = asyncio.get_running_loop()
        for sig in (signal.SIGTERM, signal.SIGINT):
            loop.add_signal_handler(sig, stop.set)
        await actor.run(stop)

    try:
        asyncio.run(main())
    except Exception as exc:
        log.error("actor_failed", error=f"{type(exc).__name__}: {exc}")
        return 1
    return 0


def main_for(actor_cls: type[Actor]) -> None:
    """`if __name__ == "__main__": main_for(MyActor)` in each actor module."""
    sys.exit(run_actor(actor_cls))
