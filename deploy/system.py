"""The system description: which actors run, with which parameters, on which bus (deploy/system.toml)."""

from __future__ import annotations

import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from bus.config import DEFAULT_ENDPOINT
from deploy.errors import SystemFileError
from domain.restart_policy import RestartPolicy

DEFAULT_SYSTEM = Path(__file__).with_name("system.toml")
_NAME = re.compile(r"^[a-z][a-z0-9_]*$")


@dataclass(frozen=True)
class ActorSpec:
    """One actor process: its unique name, the module run as `python -m <module>`, and parameters."""

    name: str
    module: str
    params: dict[str, Any] = field(default_factory=dict)
    enabled: bool = True


@dataclass(frozen=True)
class SystemDescription:
    """A whole system: robot name, the router's listen endpoints, restart policy, and actors."""

    name: str
    robot: str
    listen: tuple[str, ...]
    actors: tuple[ActorSpec, ...]
    restart: RestartPolicy = RestartPolicy()
    liveliness_grace_s: float = 5.0
    startup_timeout_s: float = 60.0

    def actor(self, name: str) -> ActorSpec:
        for spec in self.actors:
            if spec.name == name:
                return spec
        raise SystemFileError(f"system {self.name!r} has no actor {name!r}")


def parse_system(data: dict[str, Any], source: str = "<dict>") -> SystemDescription:
    """Build a SystemDescription from parsed TOML; raises SystemFileError naming what is wrong."""
    try:
        actors_data = data.get("actor", [])
        if not isinstance(actors_data, list) or not actors_data:
            raise SystemFileError("needs at least one [[actor]] table")
        actors = []
        for i, entry in enumerate(actors_data):
            name, module = entry.get("name"), entry.get("module")
            if not isinstance(name, str) or not _NAME.match(name):
                raise SystemFileError(f"actor #{i + 1}: name {name!r} must match [a-z][a-z0-9_]*")
            if not isinstance(module, str) or not module:
                raise SystemFileError(f"actor {name}: module must be a Python module path")
            params = entry.get("params", {})
            if not isinstance(params, dict):
                raise SystemFileError(f"actor {name}: params must be a table")
            actors.append(ActorSpec(name=name, module=module, params=params, enabled=bool(entry.get("enabled", True))))
        names = [a.name for a in actors]
        duplicates = sorted({n for n in names if names.count(n) > 1})
        if duplicates:
            raise SystemFileError(f"actor names must be unique, repeated: {duplicates}")
        bus = data.get("bus", {})
        listen = bus.get("listen", [DEFAULT_ENDPOINT])
        if isinstance(listen, str):
            listen = [listen]
        restart = RestartPolicy(**data.get("restart", {}))
        return SystemDescription(
            name=str(data.get("name", Path(source).stem)),
            robot=str(bus.get("robot", "talos")),
            listen=tuple(listen),
            actors=tuple(actors),
            restart=restart,
            liveliness_grace_s=float(data.get("supervisor", {}).get("liveliness_grace_s", 5.0)),
            startup_timeout_s=float(data.get("supervisor", {}).get("startup_timeout_s", 60.0)),
        )
    except SystemFileError as exc:
        raise SystemFileError(f"{source}: {exc}") from None
    except (TypeError, ValueError) as exc:
        raise SystemFileError(f"{source}: {exc}") from exc


def load_system(path: str | Path | None = None) -> SystemDescription:
    """Read and check a system TOML file (default deploy/system.toml)."""
    path = Path(path) if path else DEFAULT_SYSTEM
    try:
        data = tomllib.loads(path.read_text())
    except FileNotFoundError:
        raise SystemFileError(f"system file {path} does not exist") from None
    except tomllib.TOMLDecodeError as exc:
        raise SystemFileError(f"{path}: not valid TOML: {exc}") from exc
    return parse_system(data, str(path))
