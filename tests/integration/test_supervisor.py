"""The supervisor as a person uses it: `hyoka up`, `hyoka status`, restart after SIGKILL, clean
shutdown on SIGTERM with no process left behind."""

from __future__ import annotations

import asyncio
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from bus.session import Bus, wall_stamp
from deploy.supervisor import STATUS_SERVICE
from domain.messages import StatusRequest, SupervisorStatus
from tests.integration.conftest import REPO, client_bus, wait_for

SYSTEM = """
name = "test"
[bus]
robot = "talos"
listen = ["{endpoint}"]
[restart]
initial_s = 0.2
[[actor]]
name = "clock"
module = "actors.clock"
params = {{ period_s = 0.1 }}
[[actor]]
name = "echo"
module = "actors.echo"
"""


def pid_exists(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # a zombie still answers kill(0); read its state
    try:
        state = Path(f"/proc/{pid}/stat").read_text().split()[2]
    except FileNotFoundError:
        return False
    return state != "Z"


@pytest.fixture
def supervisor(tmp_path: Path, endpoint: str):  # type: ignore[no-untyped-def]
    system = tmp_path / "system.toml"
    system.write_text(SYSTEM.format(endpoint=endpoint))
    proc = subprocess.Popen(
        [sys.executable, "-m", "deploy.cli", "up", "--system", str(system), "--log-dir", str(tmp_path / "logs")],
        cwd=REPO, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
    )
    yield proc
    if proc.poll() is None:
        proc.send_signal(signal.SIGTERM)
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()


async def status(bus: Bus) -> SupervisorStatus:
    return await bus.request(STATUS_SERVICE, StatusRequest(stamp=wall_stamp()), timeout=2.0, expected=SupervisorStatus)


async def all_alive(bus: Bus) -> bool:
    try:
        s = await status(bus)
    except Exception:
        return False
    return all(a.running and a.alive for a in s.actors) and len(s.actors) == 2


async def test_sigkilled_actor_is_restarted_within_2_s_and_status_shows_it(supervisor, endpoint: str) -> None:  # type: ignore[no-untyped-def]
    async with client_bus(endpoint) as bus:
        await wait_for(lambda: all_alive(bus), timeout=20, period=0.2)
        before = {a.name: a for a in (await status(bus)).actors}
        victim = before["echo"].pid
        assert victim is not None
        os.kill(victim, signal.SIGKILL)
        killed_at = time.monotonic()
        restarted: dict[str, float] = {}

        async def restarted_with_new_pid() -> bool:
            echo = {a.name: a for a in (await status(bus)).actors}["echo"]
            if echo.restarts == 1 and echo.running and echo.pid not in (None, victim):
                restarted.setdefault("at", time.monotonic())
                return True
            return False

        await wait_for(restarted_with_new_pid, timeout=5, period=0.05)
        assert restarted["at"] - killed_at < 2.0
        await wait_for(lambda: all_alive(bus), timeout=10, period=0.2)
        after = {a.name: a for a in (await status(bus)).actors}
        assert after["echo"].last_exit_code == -signal.SIGKILL
        assert after["clock"].restarts == 0 and after["clock"].pid == before["clock"].pid

    # the CLI shows the restart too
    out = subprocess.run(
        [sys.executable, "-m", "deploy.cli", "status", "--connect", endpoint],
        cwd=REPO, capture_output=True, text=True, timeout=30,
    )
    assert out.returncode == 0, out.stderr
    echo_row = next(line for line in out.stdout.splitlines() if line.startswith("echo"))
    assert echo_row.split()[4] == "1"  # restarts column


async def test_sigterm_stops_every_child_within_5_s(supervisor, endpoint: str) -> None:  # type: ignore[no-untyped-def]
    async with client_bus(endpoint) as bus:
        await wait_for(lambda: all_alive(bus), timeout=20, period=0.2)
        pids = [a.pid for a in (await status(bus)).actors]
    assert all(pid is not None for pid in pids)
    supervisor.send_signal(signal.SIGTERM)
    start = time.monotonic()
    await asyncio.to_thread(supervisor.wait, 10)
    await wait_for(lambda: not any(pid_exists(pid) for pid in pids), timeout=5)
    assert time.monotonic() - start < 5.0
    assert supervisor.returncode == 0


async def test_status_without_a_supervisor_is_a_clear_error(endpoint: str) -> None:
    out = await asyncio.to_thread(
        subprocess.run,
        [sys.executable, "-m", "deploy.cli", "status", "--connect", endpoint, "--timeout", "1"],
        cwd=REPO, capture_output=True, text=True, timeout=30,
    )
    assert out.returncode == 2
    assert "hyoka status:" in out.stderr
