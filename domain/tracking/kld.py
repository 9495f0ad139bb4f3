"""KLD-sampling (5.6.4, eq. 5.35-5.36, Alg. 8): how many particles to draw from their histogram spread."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.special import ndtri


def kld_bound(k: NDArray[np.integer] | int, epsilon: float, delta: float) -> NDArray[np.float64]:
    """M(k) of eq. 5.36 (Wilson-Hilferty form of (1/2eps) chi^2_{k-1,1-delta}); 0 for k <= 1."""
    k = np.asarray(k, dtype=np.float64)
    z = float(ndtri(1.0 - delta))
    km1 = np.maximum(k - 1.0, 1.0)
    a = 2.0 / (9.0 * km1)
    m = km1 / (2.0 * epsilon) * (1.0 - a + np.sqrt(a) * z) ** 3
    return np.where(k > 1.0, m, 0.0)


def kld_count(
    states: NDArray[np.floating],
    bin_size: NDArray[np.floating],
    epsilon: float,
    delta: float,
    min_n: int,
) -> int:
    """Particles to keep from candidates drawn in order (M_max, 6), the vectorised Alg. 8 loop.

    The loop draws while n < M_max and (k < 2 or n < M(k)), k being the number of distinct
    histogram bins among the first n draws; the answer is never below min_n.
    """
    m_max = len(states)
    keys = np.floor(states / bin_size).astype(np.int64)
    # one hash per bin row; collisions of distinct bins are negligible for a few thousand rows
    coeff = np.array([73856093, 19349663, 83492791, 2654435761, 97531, 1000003], dtype=np.int64)
    h = keys @ coeff[: keys.shape[1]]
    _, first = np.unique(h, return_index=True)
    is_first = np.zeros(m_max, dtype=np.int64)
    is_first[first] = 1
    k_after = np.cumsum(is_first)  # k after drawing n = index + 1 particles
    n = np.arange(1, m_max + 1)
    stop = (k_after >= 2) & (n >= kld_bound(k_after, epsilon, delta)) & (n >= min_n)
    hit = np.flatnonzero(stop)
    return int(n[hit[0]]) if len(hit) else m_max
