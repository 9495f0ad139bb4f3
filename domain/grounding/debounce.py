"""A debouncer for sensed truth values: a value flips only after it was observed several times in a row."""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class Debouncer:
    """Holds one boolean; `observe` flips it after `confirm` consecutive opposite observations."""

    value: bool
    confirm: int = 2
    _streak: int = field(default=0, init=False)

    def observe(self, observed: bool) -> bool:
        """Feed one observation; returns True when the held value changed."""
        if observed == self.value:
            self._streak = 0
            return False
        self._streak += 1
        if self._streak >= self.confirm:
            self.value = observed
            self._streak = 0
            return True
        return False
