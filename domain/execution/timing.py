"""The P/M/E split of an action (thesis Fig. 6.22): time spent waiting for perception, in motion
planning, and executing motions [s], accumulated per action."""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field

PHASES = ("perception", "planning", "execution")


@dataclass
class PmeClock:
    """Accumulates seconds per phase; `phase(name)` is a context manager timing one stretch."""

    clock: Callable[[], float] = time.monotonic
    seconds: dict[str, float] = field(default_factory=lambda: dict.fromkeys(PHASES, 0.0))

    @contextmanager
    def phase(self, name: str) -> Iterator[None]:
        """Time the body of a `with` block as `name` (perception, planning, execution)."""
        if name not in PHASES:
            raise ValueError(f"phase must be one of {PHASES}, got {name!r}")
        start = self.clock()
        try:
            yield
        finally:
            self.seconds[name] += self.clock() - start

    @property
    def perception_s(self) -> float:
        return self.seconds["perception"]

    @property
    def planning_s(self) -> float:
        return self.seconds["planning"]

    @property
    def execution_s(self) -> float:
        return self.seconds["execution"]
