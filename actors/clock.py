"""The clock actor: publishes a Tick on demo/clock at a fixed period (proves timers and publishing)."""

from __future__ import annotations

import asyncio
from typing import Any, ClassVar

from actors.base import Actor
from actors.runner import main_for
from bus import keys as K
from bus.session import wall_stamp
from domain.messages import Tick


class ClockActor(Actor):
    """Publishes `Tick(seq, period_s)` every `period_s` seconds on `demo/clock`."""

    DEFAULT_PARAMS: ClassVar[dict[str, Any]] = {"period_s": 0.5}

    async def setup(self) -> None:
        self._seq = 0
        self._pub = self.publisher(K.DEMO_CLOCK)
        self.spawn(self._loop(), name="ticks")

    async def _loop(self) -> None:
        while True:
            period = float(self.params["period_s"])
            self._seq += 1
            self._pub.put(Tick(stamp=wall_stamp(), seq=self._seq, period_s=period))
            await asyncio.sleep(period)

    def on_params(self, values: dict[str, Any]) -> dict[str, str]:
        rejected = {}
        period = values.get("period_s")
        if period is not None and (not isinstance(period, int | float) or not 0.001 <= period <= 60):
            rejected["period_s"] = f"must be a number of seconds in [0.001, 60], got {period!r}"
            values = {k: v for k, v in values.items() if k != "period_s"}
        return {**rejected, **super().on_params(values)}


if __name__ == "__main__":
    main_for(ClockActor)
