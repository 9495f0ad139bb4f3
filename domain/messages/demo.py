"""Messages of the two runtime-proving actors: the clock's tick and the echo service."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from domain.messages.base import message
from domain.messages.stamp import Stamp


@message("Tick")
@dataclass(frozen=True)
class Tick:
    """A clock tick: sequence number and the period it is published at [s]."""

    stamp: Stamp
    seq: int
    period_s: float


@message("EchoRequest")
@dataclass(frozen=True)
class EchoRequest:
    """Ask the echo service to send `text` and `data` back."""

    stamp: Stamp
    text: str
    data: np.ndarray | None = None


@message("EchoReply")
@dataclass(frozen=True)
class EchoReply:
    """What the echo service sends back, with how many requests it has served."""

    stamp: Stamp
    text: str
    served: int
    data: np.ndarray | None = None
