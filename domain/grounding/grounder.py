"""The symbol grounder: keeps every ground atom's truth value from the latest perception.

Inputs are plain observations (tracked item positions and states, each hand's pose, gripper
closure and wrist load); the grounder applies the rules, debounces each atom, and reports the
atoms that changed with the time they were sensed. A lost track leaves the item's atoms as they
were (unknown is not false), so an occluded object does not fake a violation. A held item is
placed by the hand that holds it (`domain.grounding.holding`), not by its track.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from domain.grounding.debounce import Debouncer
from domain.grounding.holding import Hold, grasp_begins, gripper_keeps_holding, nearest_item
from domain.grounding.rules import RuleParams, on_support, poured_after, sunk_into
from domain.grounding.world import GroundingWorld
from domain.task.atoms import Atom


@dataclass(frozen=True)
class ItemObservation:
    """A tracked item: position [m] (world) and whether the track is trustworthy (not lost)."""

    position: np.ndarray
    valid: bool = True


@dataclass(frozen=True)
class HandObservation:
    """One hand: position [m] and rotation (world, from kinematics), gripper closure 0..1 [-], the
    wrist load [N] above the unloaded hand's reading, and whether the arm is moving (its load is
    then not a weight: accelerations add to it)."""

    position: np.ndarray
    gripper_closed: float
    load_n: float
    rotation: np.ndarray = field(default_factory=lambda: np.eye(3))
    moving: bool = False


@dataclass(frozen=True)
class Observation:
    """Everything the rules need at one time [s]: items by name and hands by PDDL arm name."""

    time_s: float
    items: dict[str, ItemObservation]
    hands: dict[str, HandObservation]


@dataclass
class SymbolGrounder:
    """Truth values of all ground atoms of a task, kept from observations.

    `confirm` consecutive observations flip an atom; (poured ...) atoms need `confirm_poured`
    (a weight reading is noisier than a pose)."""

    world: GroundingWorld
    atoms: tuple[Atom, ...]
    initial: frozenset[Atom]
    params: RuleParams = field(default_factory=RuleParams)
    confirm: int = 2
    confirm_poured: int = 4
    _values: dict[Atom, Debouncer] = field(init=False)
    _sensed: dict[Atom, float] = field(init=False)
    _last_seen: dict[str, np.ndarray] = field(init=False)
    _holds: dict[str, Hold] = field(init=False)

    def __post_init__(self) -> None:
        self._values = {a: Debouncer(a in self.initial, self.confirm_poured if a.predicate == "poured" else self.confirm)
                        for a in self.atoms}
        self._sensed = {a: float("nan") for a in self.atoms}
        self._last_seen = {}
        self._holds = {}

    @property
    def state(self) -> frozenset[Atom]:
        """The atoms that hold now."""
        return frozenset(a for a, d in self._values.items() if d.value)

    @property
    def holds(self) -> dict[str, Hold]:
        """What each hand (PDDL arm name) holds now, by proprioception."""
        return dict(self._holds)

    @property
    def last_seen(self) -> dict[str, np.ndarray]:
        """Where each item was last seen by a trusted track [m] (held items: where the hand has them)."""
        return {name: position.copy() for name, position in self._last_seen.items()}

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

    def _update_holds(self, obs: Observation) -> None:
        """End holds whose gripper opened or closed on nothing; begin one where a gripper closed
        on the item last seen near it."""
        p = self.params
        for arm, hand in obs.hands.items():
            if arm in self._holds and not gripper_keeps_holding(hand.gripper_closed, p):
                del self._holds[arm]
        taken = {h.item for h in self._holds.values()}
        for arm, hand in obs.hands.items():
            if arm in self._holds:
                continue
            nearest = nearest_item(hand.position, self._last_seen, taken)
            if nearest is not None and grasp_begins(hand.gripper_closed, hand.load_n, nearest[1], p):
                item = nearest[0]
                offset = np.asarray(hand.rotation).T @ (self._last_seen[item] - np.asarray(hand.position))
                self._holds[arm] = Hold(item, offset)
                taken.add(item)

    def _occluded(self, name: str, position: np.ndarray, obs: Observation) -> bool:
        """An item seen, or last trusted, within `occluded_within_m` of a hand that holds nothing:
        the hand hides the item from the camera and its track sinks or jumps off (onto the arm),
        so the observation is not evidence."""
        r = self.params.occluded_within_m
        if r <= 0:
            return False
        places = [position] + ([self._last_seen[name]] if name in self._last_seen else [])
        return any(arm not in self._holds and float(np.linalg.norm(p - np.asarray(h.position))) < r
                   for arm, h in obs.hands.items() for p in places)

    def _inside_a_support(self, name: str, position: np.ndarray) -> bool:
        """A track whose item would be sunk into a support is physically impossible: the track slid
        onto what hides the item (an arm in the line of sight), so it is not evidence."""
        return any(sunk_into(position, self.world.items[name], s, self.params) for s in self.world.supports.values())

    def _evaluate(self, obs: Observation) -> dict[Atom, bool]:
        p = self.params
        trusted = {name: np.asarray(seen.position, dtype=float) for name, seen in obs.items.items()
                   if seen.valid and name in self.world.items
                   and not self._occluded(name, np.asarray(seen.position, dtype=float), obs)
                   and not self._inside_a_support(name, np.asarray(seen.position, dtype=float))}
        self._last_seen.update(trusted)
        self._update_holds(obs)
        positions = dict(trusted)
        held_by = {}
        for arm, hold in self._holds.items():  # a held item is where the hand has it, whatever the camera says
            hand = obs.hands.get(arm)
            if hand is not None:
                self._last_seen[hold.item] = hold.item_position(hand.position, hand.rotation)
            positions[hold.item] = self._last_seen[hold.item]
            held_by[hold.item] = arm
        out: dict[Atom, bool] = {}
        for atom in self.atoms:
            if atom.predicate == "on":
                item, support = atom.args
                if item in positions and item in self.world.items and support in self.world.supports:
                    out[atom] = on_support(positions[item], self.world.items[item], self.world.supports[support], p)
            elif atom.predicate == "grasp" and atom.args[0] in obs.hands:
                arm, item = atom.args
                out[atom] = held_by.get(item) == arm
            elif atom.predicate == "handempty" and atom.args[0] in obs.hands:
                out[atom] = atom.args[0] not in self._holds
        weighed = []  # the hands whose held item was weighed in this observation
        for arm, hold in list(self._holds.items()):
            if arm not in obs.hands:
                continue
            free = not any(on_support(positions[hold.item], self.world.items[hold.item], s, p)
                           for s in self.world.supports.values()) if hold.item in self.world.items else False
            if not free or obs.hands[arm].moving:  # on (or pressed against) a support, or accelerated: no weight
                continue
            load = obs.hands[arm].load_n
            if not hold.baseline_ready(p.settle_samples):
                self._holds[arm] = hold.with_free_load(load, p.settle_samples)
                continue
            self._holds[arm] = hold.with_reading(load)
            weighed.append(arm)
        for arm in weighed:
            hold = self._holds[arm]
            atom = Atom("poured", (hold.item,))
            if atom in self._values:
                losses = [-float(h.change_n) for a, h in self._holds.items() if a != arm and h.change_n is not None]
                out[atom] = poured_after(self._values[atom].value, float(hold.baseline_n), float(hold.load_n), p,
                                         max(losses) if losses else None)
        return out
