"""The grounded symbolic state: each ground atom's truth value and when it was sensed."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from domain.errors import InvalidValue
from domain.messages.arrays import frozen_array
from domain.messages.base import message
from domain.messages.stamp import Stamp


@message("SymbolState")
@dataclass(frozen=True)
class SymbolState:
    """Every ground atom ("(on plastic_bottle table)") with its truth value and the robot time it
    was last sensed [s] (NaN: never sensed, the value is the problem's initial one); `changed`
    lists the atoms that changed in this update."""

    stamp: Stamp
    atoms: tuple[str, ...]
    values: np.ndarray
    sensed_time_s: np.ndarray
    changed: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "atoms", tuple(self.atoms))
        object.__setattr__(self, "changed", tuple(self.changed))
        n = len(self.atoms)
        object.__setattr__(self, "values", frozen_array(self.values, np.bool_, (n,), "SymbolState.values"))
        object.__setattr__(self, "sensed_time_s", frozen_array(self.sensed_time_s, np.float64, (n,), "SymbolState.sensed_time_s",
                                        finite=False))
        if not set(self.changed) <= set(self.atoms):
            raise InvalidValue("SymbolState.changed names atoms that are not in SymbolState.atoms")

    def true_atoms(self) -> tuple[str, ...]:
        """The atoms that hold."""
        return tuple(a for a, v in zip(self.atoms, self.values, strict=True) if v)
