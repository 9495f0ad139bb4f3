"""When the supervisor restarts a crashed actor: exponential backoff that resets after a stable run."""

from __future__ import annotations

from dataclasses import dataclass

from domain.errors import InvalidValue


@dataclass(frozen=True)
class RestartPolicy:
    """Delay before restart number n (n = consecutive crashes, from 1): initial_s * factor**(n-1),
    capped at max_s [s]. A run longer than stable_after_s [s] resets the crash count."""

    initial_s: float = 0.2
    factor: float = 2.0
    max_s: float = 5.0
    stable_after_s: float = 10.0

    def __post_init__(self) -> None:
        if not (self.initial_s >= 0 and self.factor >= 1 and self.max_s >= self.initial_s and self.stable_after_s > 0):
            raise InvalidValue(f"restart policy needs initial_s >= 0, factor >= 1, max_s >= initial_s: {self}")

    def delay(self, consecutive_crashes: int) -> float:
        """Seconds to wait before the next start after `consecutive_crashes` crashes in a row."""
        if consecutive_crashes < 1:
            return 0.0
        return min(self.max_s, self.initial_s * self.factor ** min(consecutive_crashes - 1, 64))

    def next_crash_count(self, previous: int, run_duration_s: float) -> int:
        """The consecutive-crash count after a process that ran `run_duration_s` crashed."""
        return 1 if run_duration_s >= self.stable_after_s else previous + 1
