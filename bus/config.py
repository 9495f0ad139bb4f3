"""Zenoh session configuration: peer mode on loopback by default, multicast scouting off.

Every field can be set from the environment (HYOKA_ZENOH_MODE, HYOKA_ZENOH_CONNECT,
HYOKA_ZENOH_LISTEN as comma-separated endpoints, HYOKA_ROBOT) or the command line.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from dataclasses import dataclass, replace

import zenoh

from bus.errors import BusError

DEFAULT_ENDPOINT = "tcp/127.0.0.1:7447"
"""Where the supervisor's router listens by default, and where actors and the CLI connect."""

MODES = ("peer", "client", "router")


@dataclass(frozen=True)
class BusConfig:
    """How an actor joins the bus.

    mode: zenoh mode (peer, client or router); connect/listen: zenoh endpoints such as
    "tcp/127.0.0.1:7447"; multicast_scouting: off by default so nothing leaves loopback;
    robot: the <robot> chunk of every key.
    """

    mode: str = "peer"
    connect: tuple[str, ...] = (DEFAULT_ENDPOINT,)
    listen: tuple[str, ...] = ()
    multicast_scouting: bool = False
    robot: str = "talos"

    def __post_init__(self) -> None:
        if self.mode not in MODES:
            raise BusError(f"zenoh mode {self.mode!r} is not one of {MODES}")
        for endpoint in (*self.connect, *self.listen):
            if "/" not in endpoint:
                raise BusError(f"endpoint {endpoint!r} must look like tcp/127.0.0.1:7447")

    @classmethod
    def from_env(cls, env: Mapping[str, str] | None = None, **overrides: object) -> BusConfig:
        """Defaults, then HYOKA_* environment variables, then explicit overrides (None = keep)."""
        env = os.environ if env is None else env
        config = cls()
        if "HYOKA_ZENOH_MODE" in env:
            config = replace(config, mode=env["HYOKA_ZENOH_MODE"])
        if "HYOKA_ZENOH_CONNECT" in env:
            config = replace(config, connect=_split(env["HYOKA_ZENOH_CONNECT"]))
        if "HYOKA_ZENOH_LISTEN" in env:
            config = replace(config, listen=_split(env["HYOKA_ZENOH_LISTEN"]))
        if "HYOKA_ROBOT" in env:
            config = replace(config, robot=env["HYOKA_ROBOT"])
        given = {k: (tuple(v) if isinstance(v, list) else v) for k, v in overrides.items() if v is not None}
        return replace(config, **given)

    def to_zenoh(self) -> zenoh.Config:
        """The zenoh.Config for this bus configuration."""
        config = zenoh.Config()
        config.insert_json5("mode", json.dumps(self.mode))
        config.insert_json5("connect/endpoints", json.dumps(list(self.connect)))
        listen = list(self.listen) or (["tcp/127.0.0.1:0"] if self.mode != "client" else [])
        config.insert_json5("listen/endpoints", json.dumps(listen))
        config.insert_json5("scouting/multicast/enabled", json.dumps(self.multicast_scouting))
        return config

    def env(self) -> dict[str, str]:
        """Environment variables that give a child process this configuration."""
        return {
            "HYOKA_ZENOH_MODE": self.mode,
            "HYOKA_ZENOH_CONNECT": ",".join(self.connect),
            "HYOKA_ZENOH_LISTEN": ",".join(self.listen),
            "HYOKA_ROBOT": self.robot,
        }


def _split(text: str) -> tuple[str, ...]:
    return tuple(part.strip() for part in text.split(",") if part.strip())


