"""Joint-limit avoidance by weighted least norm (Chan & Dubey 1995, thesis ref. [130]).

Performance criterion H(q) = sum_i (q_max - q_min)^2 / (4 (q_max - q)(q - q_min)); its gradient
grows without bound at a limit. Joint i gets weight w_i = 1 + |dH/dq_i| while it moves towards a
limit (|dH/dq_i| increasing) and w_i = 1 when it moves away, so the solution
dq = W^-1 J^T (J W^-1 J^T)^-1 e slows joints that approach their limits and frees them again.
"""

from __future__ import annotations

import numpy as np

WEIGHT_CAP = 1e6
"""Largest weight, reached at (or numerically beyond) a limit [-]."""


def limit_gradient(q: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """|dH/dq| per bounded joint (0 for unbounded entries) [1/rad]."""
    span = upper - lower
    bounded = np.isfinite(span) & (span > 0)
    out = np.zeros_like(q)
    qb, lo, hi = q[bounded], lower[bounded], upper[bounded]
    to_hi = np.maximum(hi - qb, 1e-9)
    to_lo = np.maximum(qb - lo, 1e-9)
    grad = (hi - lo) ** 2 * (2 * qb - hi - lo) / (4 * to_hi**2 * to_lo**2)
    out[bounded] = np.minimum(np.abs(grad), WEIGHT_CAP)
    return out


def wln_weights(gradient: np.ndarray, previous_gradient: np.ndarray | None) -> np.ndarray:
    """Chan-Dubey weights from the current and previous |dH/dq| (first call: all approaching)."""
    if previous_gradient is None:
        return 1.0 + gradient
    approaching = gradient - previous_gradient >= 0
    return np.where(approaching, 1.0 + gradient, 1.0)
