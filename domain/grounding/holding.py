"""What each hand holds, from proprioception: the grasp is sensed once (gripper closed on
something, load, an item seen near the hand), then the held item moves with the hand.

A held item is hidden by the hand and its track drifts; a real robot knows where the item it
holds is from its own kinematics. So the item's position while held is the hand's pose composed
with the offset seen at the grasp, and the hold ends only when the gripper opens or closes on
nothing (the item slipped out). Its weight baseline for (poured ...) is taken once it hangs free
of every support (pressing on a table is not weight).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from domain.grounding.rules import RuleParams


@dataclass(frozen=True)
class Hold:
    """One hand holding one item: the item's centre in the hand frame [m] seen at the grasp, the
    load baseline [N] of the item hanging free (None until it has been lifted off; `samples`
    counts the free-hanging readings averaged into it) and the latest free-hanging load [N] read
    after the baseline was complete (None before)."""

    item: str
    offset_in_hand: np.ndarray
    baseline_n: float | None = None
    samples: int = 0
    load_n: float | None = None

    def item_position(self, hand_position: np.ndarray, hand_rotation: np.ndarray) -> np.ndarray:
        """Where the held item's centre is now [m] (world), from the hand's pose."""
        return np.asarray(hand_position, dtype=float) + np.asarray(hand_rotation, dtype=float) @ self.offset_in_hand

    def with_free_load(self, load_n: float, settle_samples: int) -> Hold:
        """Fold one free-hanging load reading [N] into the baseline (the first `settle_samples`
        readings are averaged; later ones leave it)."""
        if self.samples >= settle_samples:
            return self
        mean = load_n if self.baseline_n is None else (self.baseline_n * self.samples + load_n) / (self.samples + 1)
        return replace(self, baseline_n=mean, samples=self.samples + 1)

    def baseline_ready(self, settle_samples: int) -> bool:
        """Whether the free-hanging baseline is complete."""
        return self.samples >= settle_samples

    def with_reading(self, load_n: float) -> Hold:
        """The latest free-hanging load reading [N] (after the baseline)."""
        return replace(self, load_n=float(load_n))

    @property
    def change_n(self) -> float | None:
        """The held weight's change [N] from the baseline at the latest reading (None before one)."""
        if self.baseline_n is None or self.load_n is None:
            return None
        return self.load_n - self.baseline_n


def gripper_holds_something(closed: float, p: RuleParams) -> bool:
    """The fingers are closed beyond `closed_fraction` but stopped short of `empty_fraction`:
    something is between them (an empty gripper closes all the way)."""
    return p.closed_fraction <= closed < p.empty_fraction


def gripper_keeps_holding(closed: float, p: RuleParams) -> bool:
    """A held grasp goes on: the fingers are not opened below `release_fraction` and not closed
    to `empty_fraction` (the item slipped out)."""
    return p.release_fraction <= closed < p.empty_fraction


def grasp_begins(closed: float, load_n: float, hand_to_item_m: float, p: RuleParams) -> bool:
    """A grasp is sensed: fingers stopped on something, the wrist carries load, and the item was
    last seen within `hold_distance_m` of the hand."""
    return gripper_holds_something(closed, p) and load_n >= p.min_load_n and hand_to_item_m <= p.hold_distance_m


def nearest_item(hand_position: np.ndarray, items: dict[str, np.ndarray], taken: set[str]) -> tuple[str, float] | None:
    """The item (not held by another hand) nearest to the hand, with its distance [m]."""
    best: tuple[str, float] | None = None
    for name, position in items.items():
        if name in taken:
            continue
        d = float(np.linalg.norm(np.asarray(position) - np.asarray(hand_position)))
        if best is None or d < best[1]:
            best = (name, d)
    return best
