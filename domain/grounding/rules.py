"""Grounding rules: each predicate's truth value from geometric and force observations."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from domain.errors import InvalidValue
from domain.grounding.world import ItemShape, SupportSurface


@dataclass(frozen=True)
class RuleParams:
    """Thresholds of the rules: on: bottom within z_tolerance_m [m] of the top and inside the
    top's outline (less margin_m [m]); grasp: gripper closed beyond closed_fraction [-] but short
    of empty_fraction [-] (closed on nothing), item within hold_distance_m [m] of the hand, and a
    held load above min_load_n [N]; a held grasp ends when the fingers open below open_fraction [-]
    (None: closed_fraction; lower, a hysteresis: fingers on an item yield under a knock or a load)
    or close to empty_fraction; poured: a held-weight change beyond pour_change_n [N] from the
    mean of the first settle_samples [-] readings of the item hanging free of every support; a
    gain fills the item only while another held item has lost at least pour_source_fraction [-] of
    pour_change_n (the water changed hands; a push on the hand is no fill; 0: any gain fills). An
    item not held but within occluded_within_m [m] of a hand is hidden by it: its track is not
    trusted (0 turns this off)."""

    z_tolerance_m: float = 0.03
    margin_m: float = 0.0
    closed_fraction: float = 0.5
    empty_fraction: float = 0.8
    open_fraction: float | None = None
    hold_distance_m: float = 0.15
    min_load_n: float = 0.2
    pour_change_n: float = 1.0
    pour_source_fraction: float = 0.5
    settle_samples: int = 5
    occluded_within_m: float = 0.0


    def __post_init__(self) -> None:
        if not 0.0 < self.closed_fraction < self.empty_fraction <= 1.0:
            raise InvalidValue(f"gripper fractions need 0 < closed_fraction ({self.closed_fraction}) < "
                                 f"empty_fraction ({self.empty_fraction}) <= 1")
        if self.open_fraction is not None and not 0.0 <= self.open_fraction <= self.closed_fraction:
            raise InvalidValue(f"open_fraction must be within [0, closed_fraction {self.closed_fraction}], "
                                 f"got {self.open_fraction}")

        if not (math.isfinite(self.pour_source_fraction) and self.pour_source_fraction >= 0.0):
            raise InvalidValue(f"pour_source_fraction must be a finite number >= 0, got {self.pour_source_fraction}")

    @property
    def release_fraction(self) -> float:
        """The closure [-] below which a held grasp ends."""
        return self.closed_fraction if self.open_fraction is None else self.open_fraction


def within_outline(item_position: np.ndarray, support: SupportSurface, margin_m: float = 0.0) -> bool:
    """The item's centre lies over the support's top, `margin_m` [m] inside its outline."""
    return all(abs(float(c) - o) <= h - margin_m
               for c, o, h in zip(item_position[:2], support.center, support.half_extents, strict=True))


def on_support(item_position: np.ndarray, item: ItemShape, support: SupportSurface, p: RuleParams) -> bool:
    """(on item support): the item's bottom rests on the support's top, inside its outline."""
    bottom = float(item_position[2]) - item.bottom_offset_m
    return within_outline(item_position, support, p.margin_m) and abs(bottom - support.top_z) <= p.z_tolerance_m


def sunk_into(item_position: np.ndarray, item: ItemShape, support: SupportSurface, p: RuleParams) -> bool:
    """The item would be inside the support: over its top with its bottom more than z_tolerance_m
    [m] below it (physically impossible, so a track there is not evidence)."""
    bottom = float(item_position[2]) - item.bottom_offset_m
    return within_outline(item_position, support) and bottom < support.top_z - p.z_tolerance_m


def poured_after(previous: bool, load_at_grasp_n: float, load_now_n: float, p: RuleParams,
                 source_loss_n: float | None = None) -> bool:
    """(poured item) for a held item: gaining weight beyond pour_change_n fills it, if another held
    item lost at least pour_source_fraction of that (`source_loss_n` [N], the largest loss of the
    other held items; None: no other held item has a weight); losing weight beyond pour_change_n
    empties it; otherwise it stays as it was."""
    change = load_now_n - load_at_grasp_n
    if change >= p.pour_change_n:
        needed = p.pour_source_fraction * p.pour_change_n
        if needed <= 0.0 or (source_loss_n is not None and source_loss_n >= needed):
            return True
        return previous
    if change <= -p.pour_change_n:
        return False
    return previous
