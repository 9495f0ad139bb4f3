"""Health of actors and of the supervisor that runs them."""

from __future__ import annotations

from dataclasses import dataclass, field

from domain.messages.base import message
from domain.messages.stamp import Stamp


@message("ActorHealth")
@dataclass(frozen=True)
class ActorHealth:
    """An actor's periodic report: lifecycle state, uptime [s], and message counters
    (received, handled, published, malformed, dropped, handler_errors, ...)."""

    stamp: Stamp
    actor: str
    state: str
    pid: int
    uptime_s: float
    counters: dict[str, int] = field(default_factory=dict)


@message("SupervisedActor")
@dataclass(frozen=True)
class SupervisedActor:
    """One actor as the supervisor sees it: process id, alive (liveliness token present),
    restart count, last exit code, and the last health report received."""

    name: str
    module: str
    pid: int | None
    running: bool
    alive: bool
    restarts: int
    last_exit_code: int | None = None
    health: ActorHealth | None = None


@message("SupervisorStatus")
@dataclass(frozen=True)
class SupervisorStatus:
    """The supervisor's view of every actor it runs."""

    stamp: Stamp
    system: str
    actors: tuple[SupervisedActor, ...]


@message("StatusRequest")
@dataclass(frozen=True)
class StatusRequest:
    """Ask a service (e.g. the supervisor) for its current status."""

    stamp: Stamp
    requester: str = ""
