"""Run-time parameter changes for an actor (the scheduler's knob), and the actor's answer."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from domain.messages.base import message
from domain.messages.stamp import Stamp


@message("ParamUpdate")
@dataclass(frozen=True)
class ParamUpdate:
    """New values for some of an actor's parameters (name → value, SI units as the actor documents)."""

    stamp: Stamp
    values: dict[str, Any] = field(default_factory=dict)
    source: str = ""


@message("ParamState")
@dataclass(frozen=True)
class ParamState:
    """An actor's parameters after an update: all current values, and what was rejected and why."""

    stamp: Stamp
    actor: str
    values: dict[str, Any] = field(default_factory=dict)
    rejected: dict[str, str] = field(default_factory=dict)
