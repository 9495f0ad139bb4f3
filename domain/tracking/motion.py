"""Prediction: resampling and the mixed static / constant-velocity motion model (eq. 5.19-5.20)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from domain.tracking.rotation import wrap_angle


def resample(weights: NDArray[np.floating], n: int, rng: np.random.Generator) -> NDArray[np.int64]:
    """n indices drawn with replacement by systematic (low-variance) resampling of weights."""
    w = np.asarray(weights, dtype=np.float64)
    c = np.cumsum(w)
    c /= c[-1]
    u = (rng.random() + np.arange(n)) / n
    return np.minimum(np.searchsorted(c, u, side="right"), len(w) - 1)


def predict(
    parents: NDArray[np.floating],
    velocity: NDArray[np.floating],
    static_ratio: float,
    sigma: NDArray[np.floating],
    rng: np.random.Generator,
) -> NDArray[np.float64]:
    """Move resampled particles (M, 6): static p' + w, or constant velocity p' + v + w (eq. 5.19).

    Each particle picks the static model with probability static_ratio; velocity (6,) is the
    estimate's displacement expected over this frame; sigma (6,) the noise standard deviations.
    Angles are wrapped to [-pi, pi).
    """
    m = len(parents)
    noise = rng.standard_normal((m, 6)) * sigma
    moving = rng.random(m) >= static_ratio
    out = parents + noise
    out[moving] += velocity
    out[:, 3:] = wrap_angle(out[:, 3:])
    return out
