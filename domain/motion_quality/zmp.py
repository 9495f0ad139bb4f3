"""Zero-moment point from Pinocchio's centroidal quantities (thesis eq. 7.3-7.4, after Harada et al. [135]).

With no hand contact forces, for a ZMP plane at height z_P:
    x_P = x_G - (z_G - z_P) x''_G / (z''_G + g) - L'_Gy / (M (z''_G + g))
    y_P = y_G - (z_G - z_P) y''_G / (z''_G + g) + L'_Gx / (M (z''_G + g))
where L_G is the angular momentum about the CoM. (The digest of eq. 7.4 prints -L'_Gx; the
moment balance about the CoM gives +L'_Gx, which is used here.)
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

GRAVITY = 9.81


def zmp(model: pin.Model, data: pin.Data, q: np.ndarray, v: np.ndarray, a: np.ndarray, z_plane: float) -> tuple[np.ndarray, np.ndarray]:
    """ZMP (x, y) on the plane z = z_plane [m] and the CoM (3,) [m] at state (q, v, a)."""
    dh = pin.computeCentroidalMomentumTimeVariation(model, data, q, v, a)
    mass = data.mass[0]
    com = data.com[0].copy()
    cdd = dh.linear / mass
    ldot = dh.angular
    denom = cdd[2] + GRAVITY
    px = com[0] - (com[2] - z_plane) * cdd[0] / denom - ldot[1] / (mass * denom)
    py = com[1] - (com[2] - z_plane) * cdd[1] / denom + ldot[0] / (mass * denom)
    return np.array([px, py]), com
