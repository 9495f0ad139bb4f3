"""The symbol grounder: keeps every ground atom's truth value from the latest perception.

Inputs are plain observations (tracked item positions and states, each hand's position, gripper
closure and wrist load); the grounder applies the rules, debounces each atom, and reports the
atoms that changed with the time they were sensed. A lost track leaves the item's atoms as they
were (unknown is not false), so an occluded object does not fake a violation.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from domain.grounding.debounce import Debouncer
from domain.grounding.rules import RuleParams, holds, on_support, poured_after
from domain.grounding.world import GroundingWorld
from domain.task.atoms import Atom


@dataclass(frozen=True)
class ItemObservation:
    """A tracked item: position [m] (world) and whether the track is trustworthy (not lost)."""

    position: np.ndarray
    valid: bool = True


@dataclass(frozen=True)
class HandObservation:
    """One hand: position [m] (world, from kinematics), gripper closure 0..1 [-], and the wrist
    load [N] above the unloaded hand's reading."""

    position: np.ndarray
    gripper_closed: float
    load_n: float


@dataclass(frozen=True)
class Observation:
    """Everything the rules need at one time [s]: items by name and hands by PDDL arm name."""

    time_s: float
    items: dict[str, ItemObservation]
    hands: dict[str, HandObservation]


@dataclass
class SymbolGrounder:
    """Truth values of all ground atoms of a task, kept from observations."""

    world: GroundingWorld
    atoms: tuple[Atom, ...]
    initial: frozenset[Atom]
    params: RuleParams = field(default_factory=RuleParams)
    confirm: int = 2
    _values: dict[Atom, Debouncer] = field(init=False)
    _sensed: dict[Atom, float] = field(init=False)
    _load_at_grasp: dict[tuple[str, str], float] = field(init=False)

    def __post_init__(self) -> None:
        self._values = {a: Debouncer(a in self.initial, self.confirm) for a in self.atoms}
        self._sensed = {a: float("nan") for a in self.atoms}
        self._load_at_grasp = {}

    @property
    def state(self) -> frozenset[Atom]:
        """The atoms that hold now."""
        return frozenset(a for a, d in self._values.items() if d.value)

    def sensed_time(self, atom: Atom) -> float:
        """When the atom's truth value was last confirmed by an observation [s] (nan: never)."""
        return self._sensed[atom]

    def update(self, obs: Observation) -> tuple[Atom, ...]:
        """Apply the rules to one observation; returns the atoms whose value changed."""
        observed = self._evaluate(obs)
        changed = []
        for atom, value in observed.items():
            if atom not in self._values:
                continue
            self._sensed[atom] = obs.time_s
            if self._values[atom].observe(value):
                changed.append(atom)
        return tuple(changed)

    def _evaluate(self, obs: Observation) -> dict[Atom, bool]:
        out: dict[Atom, bool] = {}
        p = self.params
        for atom in self.atoms:
            if atom.predicate == "on":
                item, support = atom.args
                seen = obs.items.get(item)
                if seen is not None and seen.valid and item in self.world.items and support in self.world.supports:
                    out[atom] = on_support(seen.position, self.world.items[item], self.world.supports[support], p)
        grasped: dict[str, list[str]] = {arm: [] for arm in obs.hands}
        for atom in self.atoms:
            if atom.predicate != "grasp":
                continue
            arm, item = atom.args
            hand, seen = obs.hands.get(arm), obs.items.get(item)
            if hand is None or seen is None or not seen.valid:
                continue
            distance = float(np.linalg.norm(np.asarray(hand.position) - np.asarray(seen.position)))
            value = holds(hand.gripper_closed, distance, hand.load_n, p)
            out[atom] = value
            if value:
                grasped[arm].append(item)
                self._load_at_grasp.setdefault((arm, item), hand.load_n)
            else:
                self._load_at_grasp.pop((arm, item), None)
        # a held item the camera does not see (the hand hides it) stays held: its grasp atom is not
        # evaluated, so the hand is not empty and its load still tells whether it was poured into
        for atom in self.atoms:
            if atom.predicate == "grasp" and atom not in out and self._values[atom].value:
                arm, item = atom.args
                if arm in grasped and (arm, item) in self._load_at_grasp:
                    grasped[arm].append(item)
        for atom in self.atoms:
            if atom.predicate == "handempty" and atom.args[0] in obs.hands:
                # empty = holding none of the items (wrist noise alone never fills it)
                out[atom] = not grasped.get(atom.args[0])
        for atom in self.atoms:
            if atom.predicate != "poured":
                continue
            item = atom.args[0]
            for arm, items in grasped.items():
                if item in items:
                    previous = self._values[atom].value
                    out[atom] = poured_after(previous, self._load_at_grasp[(arm, item)], obs.hands[arm].load_n, p)
        return out
