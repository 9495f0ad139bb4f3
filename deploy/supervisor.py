"""The supervisor: runs the Zenoh router and every actor of a system as its own process.

It starts each enabled actor with `python -m <module>`, restarts one that exits (or whose
liveliness token stays gone past a grace period) with exponential backoff, collects each actor's
health, answers `rpc/supervisor/status`, and on stop sends SIGTERM to every child, then SIGKILL
to any still running after `stop_timeout_s`.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import os
import signal
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO

from actors.logging import get_logger
from bus import keys as K
from bus.config import BusConfig
from bus.session import Bus, wall_stamp
from deploy.system import ActorSpec, SystemDescription
from domain.messages import ActorHealth, StatusRequest, SupervisedActor, SupervisorStatus

STATUS_SERVICE = K.RPC.format(service="supervisor/status")


@dataclass
class ActorProcess:
    """The supervisor's live record of one actor."""

    spec: ActorSpec
    process: asyncio.subprocess.Process | None = None
    started_at: float = 0.0
    restarts: int = 0
    consecutive_crashes: int = 0
    last_exit_code: int | None = None
    alive: bool = False
    alive_since: float | None = None
    ever_alive: bool = False
    alive_lost_at: float | None = None
    health: ActorHealth | None = None
    log_file: IO[bytes] | None = field(default=None, repr=False)

    @property
    def running(self) -> bool:
        return self.process is not None and self.process.returncode is None

    def snapshot(self) -> SupervisedActor:
        return SupervisedActor(
            name=self.spec.name,
            module=self.spec.module,
            pid=self.process.pid if self.running and self.process else None,
            running=self.running,
            alive=self.alive,
            restarts=self.restarts,
            last_exit_code=self.last_exit_code,
            health=self.health,
        )


class Supervisor:
    """Starts, watches and stops the actor processes of one system."""

    def __init__(
        self,
        system: SystemDescription,
        python: str = sys.executable,
        log_dir: Path | None = None,
        stop_timeout_s: float = 3.0,
        env: dict[str, str] | None = None,
    ) -> None:
        self.system = system
        self.python = python
        self.log_dir = log_dir
        self.stop_timeout_s = stop_timeout_s
        self.extra_env = dict(env or {})
        self.actors = {spec.name: ActorProcess(spec) for spec in system.actors if spec.enabled}
        self.bus_config = BusConfig(mode="router", connect=(), listen=system.listen, robot=system.robot)
        self.log = get_logger(actor="supervisor", system=system.name)
        self._stopping = False

    # -- public ----------------------------------------------------------------------------------
    def status(self) -> SupervisorStatus:
        """Every actor's process, liveliness, restarts and last health."""
        return SupervisorStatus(
            stamp=wall_stamp(),
            system=self.system.name,
            actors=tuple(a.snapshot() for a in self.actors.values()),
        )

    async def run(self, stop: asyncio.Event) -> None:
        """Run the router and all actors until `stop` is set, then stop every child."""
        async with Bus(self.bus_config) as bus:
            self.log.info("supervisor_router_listening", listen=list(self.system.listen), robot=self.system.robot)
            liveliness = bus.watch_liveliness(K.ALIVE.format(actor="*"))
            health = bus.subscribe(K.HEALTH.format(actor="*"), latest_only=False, capacity=256)
            status_pub = bus.publisher(K.SUPERVISOR_STATUS)

            async def serve_status(_request: StatusRequest) -> SupervisorStatus:
                return self.status()

            bus.serve(STATUS_SERVICE, serve_status)
            tasks = [
                asyncio.create_task(self._watch_liveliness(liveliness, bus)),
                asyncio.create_task(self._collect_health(health)),
                asyncio.create_task(self._publish_status(status_pub)),
                asyncio.create_task(self._watchdog()),
            ]
            keepers = [asyncio.create_task(self._keep_running(a)) for a in self.actors.values()]
            try:
                await stop.wait()
            finally:
                self._stopping = True
                await self._stop_all()
                for task in (*tasks, *keepers):
                    task.cancel()
                await asyncio.gather(*tasks, *keepers, return_exceptions=True)
                for record in self.actors.values():
                    if record.log_file:
                        record.log_file.close()
        self.log.info("supervisor_stopped")

    # -- processes -------------------------------------------------------------------------------
    async def _start(self, record: ActorProcess) -> None:
        spec = record.spec
        env = {
            **os.environ,
            **self.bus_config.env(),
            "HYOKA_ZENOH_MODE": "peer",
            "HYOKA_ZENOH_CONNECT": ",".join(_connectable(self.system.listen)),
            "HYOKA_ZENOH_LISTEN": "",
            "HYOKA_SUPERVISOR_PID": str(os.getpid()),
            **self.extra_env,
        }
        stderr: int | IO[bytes] | None = None
        if self.log_dir is not None:
            self.log_dir.mkdir(parents=True, exist_ok=True)
            if record.log_file is None:
                record.log_file = open(self.log_dir / f"{spec.name}.log", "ab")  # noqa: SIM115 (kept open)
            stderr = record.log_file
        record.process = await asyncio.create_subprocess_exec(
            self.python,
            "-m",
            spec.module,
            "--name",
            spec.name,
            "--params",
            json.dumps(spec.params),
            env=env,
            stdin=asyncio.subprocess.DEVNULL,
            stdout=stderr,
            stderr=stderr,
        )
        record.started_at = time.monotonic()
        record.alive = False
        record.alive_since = None
        record.ever_alive = False
        record.alive_lost_at = None
        self.log.info("actor_started", actor=spec.name, pid=record.process.pid, restarts=record.restarts)

    async def _keep_running(self, record: ActorProcess) -> None:
        policy = self.system.restart
        while not self._stopping:
            try:
                await self._start(record)
            except OSError as exc:
                self.log.error("actor_start_failed", actor=record.spec.name, error=str(exc))
                record.consecutive_crashes += 1
                await asyncio.sleep(policy.delay(record.consecutive_crashes))
                continue
            assert record.process is not None
            code = await record.process.wait()
            record.last_exit_code = code
            record.alive = False
            if self._stopping:
                return
            ran = time.monotonic() - record.started_at
            record.consecutive_crashes = policy.next_crash_count(record.consecutive_crashes, ran)
            delay = policy.delay(record.consecutive_crashes)
            self.log.warning(
                "actor_exited", actor=record.spec.name, code=code, ran_s=round(ran, 3), restart_in_s=delay
            )
            await asyncio.sleep(delay)
            if not self._stopping:
                record.restarts += 1

    async def _stop_all(self) -> None:
        running = [r for r in self.actors.values() if r.running and r.process]
        for record in running:
            with contextlib.suppress(ProcessLookupError):
                record.process.send_signal(signal.SIGTERM)  # type: ignore[union-attr]
        deadline = time.monotonic() + self.stop_timeout_s
        for record in running:
            assert record.process is not None
            try:
                await asyncio.wait_for(record.process.wait(), max(0.01, deadline - time.monotonic()))
            except TimeoutError:
                self.log.warning("actor_kill", actor=record.spec.name, pid=record.process.pid)
                with contextlib.suppress(ProcessLookupError):
                    record.process.kill()
                await record.process.wait()
            record.last_exit_code = record.process.returncode

    # -- watching --------------------------------------------------------------------------------
    async def _watch_liveliness(self, inbox, bus: Bus) -> None:  # type: ignore[no-untyped-def]
        while True:
            key, alive = await inbox.get()
            name = key.rsplit("/", 1)[-1]
            record = self.actors.get(name)
            if record is None:
                continue
            record.alive = alive and record.running
            now = time.monotonic()
            record.alive_since = now if record.alive else None
            record.ever_alive = record.ever_alive or record.alive
            record.alive_lost_at = None if record.alive else now
            self.log.info("actor_liveliness", actor=name, alive=alive)

    async def _collect_health(self, sub) -> None:  # type: ignore[no-untyped-def]
        async for received in sub:
            try:
                health = received.decode(ActorHealth)
            except Exception as exc:
                self.log.warning("malformed_health", key=received.key, error=str(exc))
                continue
            record = self.actors.get(health.actor)
            if record is not None and record.running and record.process and health.pid == record.process.pid:
                record.health = health

    async def _publish_status(self, publisher) -> None:  # type: ignore[no-untyped-def]
        while True:
            publisher.put(self.status())
            await asyncio.sleep(1.0)

    async def _watchdog(self) -> None:
        """Kill a running actor that never declared its liveliness token within the start-up
        timeout, or whose token has been gone longer than the grace period (a hung actor)."""
        grace = self.system.liveliness_grace_s
        startup = self.system.startup_timeout_s
        while True:
            await asyncio.sleep(0.25)
            if self._stopping:
                return
            now = time.monotonic()
            for record in self.actors.values():
                if not (record.running and record.process) or record.alive:
                    continue
                never = not record.ever_alive and now - record.started_at > startup
                lost = record.ever_alive and record.alive_lost_at is not None and now - record.alive_lost_at > grace
                if never or lost:
                    self.log.error("actor_not_alive", actor=record.spec.name, pid=record.process.pid,
                                   reason="never became alive" if never else "liveliness lost",
                                   limit_s=startup if never else grace)
                    with contextlib.suppress(ProcessLookupError):
                        record.process.kill()
                    record.started_at = now  # do not kill twice while it dies
                    record.alive_lost_at = None
                    record.ever_alive = False


def _connectable(listen: tuple[str, ...]) -> tuple[str, ...]:
    """Endpoints children can connect to: a wildcard listen address becomes loopback."""
    out = []
    for endpoint in listen:
        proto, _, address = endpoint.partition("/")
        host, _, port = address.rpartition(":")
        if host in ("0.0.0.0", "[::]", ""):
            host = "127.0.0.1"
        out.append(f"{proto}/{host}:{port}")
    return tuple(out)
