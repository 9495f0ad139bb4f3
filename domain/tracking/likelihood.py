"""Observation model (eq. 5.25-5.28) and relative normalisation (eq. 5.30-5.34) of particle weights."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray


def pair_likelihood(
    d2: NDArray[np.floating],
    ref_hsv: NDArray[np.floating],
    sensor_hsv: NDArray[np.floating],
    alpha: float,
    beta: float,
    thr_e: float,
) -> NDArray[np.float32]:
    """Per-pair l_j = l_euc * l_color (eq. 5.25-5.27); 0 beyond thr_e [m] or with no neighbour.

    d2: squared pair distances [m^2] (K,); ref_hsv, sensor_hsv: HSV-cone coordinates of both
    ends (K, 3), see `colour.hsv_cone`.
    """
    inlier = d2 <= np.float32(thr_e * thr_e)
    l_euc = 1.0 / (1.0 + np.float32(alpha) * np.where(inlier, d2, 0.0))
    if beta > 0.0:
        dc = np.sum((np.asarray(ref_hsv) - np.asarray(sensor_hsv)) ** 2, axis=-1)
        l_col = 1.0 / (1.0 + np.float32(beta) * dc)
    else:
        l_col = np.float32(1.0)
    return np.where(inlier, l_euc * l_col, 0.0).astype(np.float32)


def relative_normalise(likelihood: NDArray[np.floating], gamma: float) -> NDArray[np.float64]:
    """Weights pi (sum 1) from raw likelihoods L (eq. 5.30-5.34); uniform when all L are equal.

    The best particle gets exp(1), the worst exp(1 - gamma), before normalisation.
    """
    w = -np.asarray(likelihood, dtype=np.float64)
    w_min, w_max = w.min(), w.max()
    if not w_max > w_min:
        return np.full(len(w), 1.0 / len(w))
    p = np.exp(1.0 - gamma * (w - w_min) / (w_max - w_min))
    return p / p.sum()
