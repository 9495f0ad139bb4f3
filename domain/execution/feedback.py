"""Local feedback (thesis 6.6.1): while an arm moves toward a tracked object, its motion is
re-planned from the latest tracked pose when the object moved more than a threshold."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from domain.execution.errors import ExecutionError


@dataclass(frozen=True)
class FeedbackParams:
    """threshold_m: re-plan when the tracked object is this far [m] from where the current motion
    was planned for; max_replans: at most this many re-plans per action; period_s: how often [s]
    the executor compares."""

    threshold_m: float = 0.02
    max_replans: int = 5
    period_s: float = 0.1

    def __post_init__(self) -> None:
        if not (math.isfinite(self.threshold_m) and self.threshold_m > 0):
            raise ExecutionError(f"FeedbackParams.threshold_m must be > 0 m, got {self.threshold_m}")
        if self.max_replans < 0:
            raise ExecutionError(f"FeedbackParams.max_replans must be >= 0, got {self.max_replans}")
        if not (math.isfinite(self.period_s) and self.period_s > 0):
            raise ExecutionError(f"FeedbackParams.period_s must be > 0 s, got {self.period_s}")


def target_moved(planned_for: np.ndarray, latest: np.ndarray, params: FeedbackParams, replans_done: int) -> bool:
    """True when the motion should be re-planned: the object is more than threshold_m [m] from
    the position [m] the motion was planned for and the re-plan budget is not spent."""
    if replans_done >= params.max_replans:
        return False
    distance = float(np.linalg.norm(np.asarray(latest, dtype=float) - np.asarray(planned_for, dtype=float)))
    return distance > params.threshold_m


def retarget(planned_for: np.ndarray, latest: np.ndarray, above_m: float, below_m: float) -> bool:
    """True when the item has moved by more than `above_m` [m] and less than `below_m` [m] since
    the position [m] the motion was planned for: a move smaller than the re-plan threshold, taken
    up once the hand has reached the pre-grasp pose (a larger one is not trusted there: a track
    jumps when the hand comes between camera and item)."""
    distance = float(np.linalg.norm(np.asarray(latest, dtype=float) - np.asarray(planned_for, dtype=float)))
    return above_m < distance < below_m


def compensated(target: np.ndarray, planned_for: np.ndarray, reached: np.ndarray) -> np.ndarray:
    """The next target for a hand that reached `reached` when sent to `planned_for` (4 x 4 tool
    poses [m]): the target moved by the opposite of the position error. The walking controller
    balances with its own legs, so the hand lands a few cm off the IK's plan; the error is nearly
    the same for nearby postures, so aiming off by it cancels most of it."""
    error = np.asarray(reached, dtype=float)[:3, 3] - np.asarray(planned_for, dtype=float)[:3, 3]
    out = np.array(target, dtype=float)
    out[:3, 3] -= error
    return out
