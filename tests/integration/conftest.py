"""Integration fixtures: a real Zenoh router on a free loopback port and real actor processes."""

from __future__ import annotations

import asyncio
import contextlib
import os
import signal
import socket
import subprocess
import sys
from collections.abc import AsyncIterator, Iterator
from pathlib import Path

import pytest

from bus.config import BusConfig
from bus.session import Bus

REPO = Path(__file__).resolve().parents[2]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture
def endpoint() -> str:
    return f"tcp/127.0.0.1:{free_port()}"


@pytest.fixture
async def router(endpoint: str) -> AsyncIterator[Bus]:
    """A router session in the test process that actor processes connect to."""
    async with Bus(BusConfig(mode="router", connect=(), listen=(endpoint,))) as bus:
        yield bus


@pytest.fixture
async def client(router: Bus, endpoint: str) -> AsyncIterator[Bus]:
    """A second session, as another process would see the bus."""
    async with Bus(BusConfig(mode="peer", connect=(endpoint,))) as bus:
        yield bus


class ActorProcesses:
    """Starts `python -m <module>` actor processes and stops every one of them at the end."""

    def __init__(self, endpoint: str, log_dir: Path) -> None:
        self.endpoint = endpoint
        self.log_dir = log_dir
        self.processes: list[subprocess.Popen[bytes]] = []

    def start(self, module: str, name: str, params: str = "{}") -> subprocess.Popen[bytes]:
        env = {**os.environ, "HYOKA_ZENOH_CONNECT": self.endpoint, "HYOKA_ZENOH_MODE": "peer", "HYOKA_ZENOH_LISTEN": ""}
        log = open(self.log_dir / f"{name}.log", "ab")  # noqa: SIM115 (closed with the process)
        proc = subprocess.Popen(
            [sys.executable, "-m", module, "--name", name, "--params", params],
            cwd=REPO, env=env, stdout=subprocess.DEVNULL, stderr=log,
        )
        log.close()
        self.processes.append(proc)
        return proc

    def stop_all(self) -> None:
        for proc in self.processes:
            if proc.poll() is None:
                proc.send_signal(signal.SIGTERM)
        for proc in self.processes:
            try:
                proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()


@pytest.fixture
def actors(endpoint: str, tmp_path: Path) -> Iterator[ActorProcesses]:
    """Actor processes whose JSON logs go to tmp_path/<name>.log (printed when a test fails)."""
    procs = ActorProcesses(endpoint, tmp_path)
    try:
        yield procs
    finally:
        procs.stop_all()
        for log in sorted(tmp_path.glob("*.log")):
            tail = log.read_text(errors="replace").splitlines()[-15:]
            print(f"--- {log.name} (last lines)", *tail, sep="\n")


async def wait_alive(bus: Bus, name: str, timeout: float = 15.0) -> None:
    """Wait until actor `name` holds its liveliness token."""
    inbox = bus.watch_liveliness(f"alive/{name}")
    async with asyncio.timeout(timeout):
        while True:
            _key, alive = await inbox.get()
            if alive:
                return


async def wait_for(predicate, timeout: float = 10.0, period: float = 0.05) -> None:  # type: ignore[no-untyped-def]
    """Poll an (async or sync) predicate until it is true or the timeout passes."""
    async with asyncio.timeout(timeout):
        while True:
            result = predicate()
            if asyncio.iscoroutine(result):
                result = await result
            if result:
                return
            await asyncio.sleep(period)


@contextlib.contextmanager
def no_leftover(pids: list[int]) -> Iterator[None]:
    yield
    for pid in pids:
        with contextlib.suppress(ProcessLookupError):
            os.kill(pid, signal.SIGKILL)


@contextlib.asynccontextmanager
async def client_bus(endpoint: str, timeout: float = 20.0) -> AsyncIterator[Bus]:
    """A client session to a router that may still be starting: retries until it connects."""
    from bus.errors import BusError

    deadline = asyncio.get_running_loop().time() + timeout
    while True:
        bus = Bus(BusConfig(mode="client", connect=(endpoint,), listen=()))
        try:
            await bus.open()
            break
        except BusError:
            if asyncio.get_running_loop().time() > deadline:
                raise
            await asyncio.sleep(0.2)
    try:
        yield bus
    finally:
        await bus.close()
