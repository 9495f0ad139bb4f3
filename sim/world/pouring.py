"""Pouring in the simulator: water leaves a tilted bottle and, when the bottle's top is over the
cup's opening, fills the cup. Water is only mass here (no fluid): the rule moves mass between the
two bodies with `SimWorld.set_mass`, so the hands' wrist force sensors feel the change.

Rule (checked every `period_s` of sim time): while the source's axis is tilted more than
`tilt_min_rad` from vertical, water flows out at `rate_kg_s` until the source is empty; it lands
in the target when the source's top (centre + half height along its axis) is within the target's
radius plus `margin_m` of the target's axis horizontally and above the target's rim, else it is
spilled (lost). Only an upright target (axis within `target_tilt_max_rad`) catches water.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PourRule:
    """Which bodies pour into which, their shapes [m], the empty source mass [kg], and the rule's
    thresholds [rad], rate [kg/s], margin [m] and period [s]."""

    source: str
    target: str
    source_half_height_m: float
    target_radius_m: float
    target_half_height_m: float
    source_empty_kg: float
    tilt_min_rad: float = math.radians(60.0)
    target_tilt_max_rad: float = math.radians(30.0)
    rate_kg_s: float = 0.5
    margin_m: float = 0.02
    period_s: float = 0.02


def tilt_rad(rotation: np.ndarray) -> float:
    """Angle between a body's z axis and the world's vertical [rad]."""
    return float(math.acos(float(np.clip(np.asarray(rotation)[2, 2], -1.0, 1.0))))


def pour_target_hit(rule: PourRule, source_pos: np.ndarray, source_rot: np.ndarray, target_pos: np.ndarray,
                    target_rot: np.ndarray) -> tuple[bool, bool]:
    """(flowing, caught): water flows out of the source, and the target catches it."""
    flowing = tilt_rad(source_rot) > rule.tilt_min_rad
    if not flowing:
        return False, False
    top = np.asarray(source_pos) + np.asarray(source_rot)[:, 2] * rule.source_half_height_m
    rim_z = float(target_pos[2]) + rule.target_half_height_m * float(np.asarray(target_rot)[2, 2])
    horizontal = float(np.linalg.norm(top[:2] - np.asarray(target_pos)[:2]))
    caught = (tilt_rad(target_rot) < rule.target_tilt_max_rad and horizontal <= rule.target_radius_m + rule.margin_m
              and float(top[2]) > rim_z)
    return True, caught


@dataclass
class PourState:
    """The rule's bookkeeping: the next check time [s] and the water moved so far [kg]."""

    next_check_s: float = 0.0
    poured_kg: float = 0.0
    spilled_kg: float = 0.0


def scene_rules() -> dict[str, tuple[PourRule, ...]]:
    """The pour rules of each scene: in "table", the water bottle pours into the cup."""
    from sim.scenes.catalog import (
        BOTTLE_EMPTY_KG,
        BOTTLE_HALF_HEIGHT_M,
        CUP_HALF_HEIGHT_M,
        CUP_RADIUS_M,
    )

    return {"table": (PourRule("plastic_bottle", "cup", BOTTLE_HALF_HEIGHT_M, CUP_RADIUS_M, CUP_HALF_HEIGHT_M,
                               BOTTLE_EMPTY_KG),)}
