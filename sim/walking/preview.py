"""ZMP preview control on the linear inverted pendulum (cart-table model), after Kajita et al. 2003.

State per horizontal axis x = (c, dc, ddc) [m, m/s, m/s^2], input the CoM jerk u [m/s^3],
output the ZMP p = c - (z_c / g) ddc. The servo form of Katayama et al. adds the integral of the
ZMP error; the gains come from the discrete algebraic Riccati equation.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from sim.errors import BadCommand

GRAVITY = 9.81
"""[m/s^2]"""


@dataclass(frozen=True)
class PreviewGains:
    """Gains of the preview servo for one (dt, z_c, horizon): u_k = -gi * sum(e) - gx @ x_k
    - gd @ p_ref[k+1 : k+1+N]. dt [s], com_height [m]; a, b, c the discrete cart-table model."""

    dt: float
    com_height: float
    gi: float
    gx: np.ndarray
    gd: np.ndarray
    a: np.ndarray
    b: np.ndarray
    c: np.ndarray

    @property
    def horizon(self) -> int:
        """Number of previewed samples."""
        return len(self.gd)


def cart_table(dt: float, com_height: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Discrete cart-table model (A, B, C) at period dt [s] for CoM height com_height [m]."""
    a = np.array([[1.0, dt, dt * dt / 2.0], [0.0, 1.0, dt], [0.0, 0.0, 1.0]])
    b = np.array([dt**3 / 6.0, dt * dt / 2.0, dt])
    c = np.array([1.0, 0.0, -com_height / GRAVITY])
    return a, b, c


def preview_gains(
    dt: float, com_height: float, preview_s: float, q_error: float = 1.0, r_jerk: float = 1e-6
) -> PreviewGains:
    """Solve the Riccati equation of the augmented (integral) system and return the preview gains."""
    if dt <= 0 or com_height <= 0 or preview_s < dt:
        raise BadCommand(f"preview gains need dt > 0, com_height > 0, preview >= dt (got {dt}, {com_height}, {preview_s})")
    a, b, c = cart_table(dt, com_height)
    a_t = np.zeros((4, 4))
    a_t[0, 0] = 1.0
    a_t[0, 1:] = c @ a
    a_t[1:, 1:] = a
    b_t = np.concatenate([[c @ b], b]).reshape(4, 1)
    q_t = np.zeros((4, 4))
    q_t[0, 0] = q_error
    r = np.array([[r_jerk]])
    p = scipy.linalg.solve_discrete_are(a_t, b_t, q_t, r)
    inv = 1.0 / float(r[0, 0] + (b_t.T @ p @ b_t)[0, 0])
    k = inv * (b_t.T @ p @ a_t)  # (1, 4)
    gi = float(k[0, 0])
    gx = k[0, 1:].copy()
    ac = a_t - b_t @ k
    n = max(1, int(round(preview_s / dt)))
    gd = np.empty(n)
    i_t = np.array([1.0, 0.0, 0.0, 0.0])
    x_vec = -ac.T @ p @ i_t
    for j in range(n):
        gd[j] = inv * float(b_t[:, 0] @ x_vec)
        x_vec = ac.T @ x_vec
    return PreviewGains(dt=dt, com_height=com_height, gi=gi, gx=gx, gd=gd, a=a, b=b, c=c)


class PreviewServo:
    """The preview servo for the two horizontal axes at once: state (3, 2), columns x and y."""

    def __init__(self, gains: PreviewGains, com_xy: np.ndarray) -> None:
        self.gains = gains
        self.state = np.zeros((3, 2))
        self.state[0] = np.asarray(com_xy, dtype=float)[:2]
        self.error_sum = np.zeros(2)

    def reset(self, state: np.ndarray) -> None:
        """Set the CoM state (3, 2) [m, m/s, m/s^2] and clear the integral."""
        self.state = np.array(state, dtype=float).reshape(3, 2)
        self.error_sum = np.zeros(2)

    def zmp(self) -> np.ndarray:
        """Current ZMP of the cart-table model (2,) [m]."""
        return self.gains.c @ self.state

    def step(self, zmp_ref_now: np.ndarray, zmp_ref_future: np.ndarray) -> np.ndarray:
        """Advance one period. zmp_ref_now (2,), zmp_ref_future (N, 2) the next N references
        [m]; returns the new state (3, 2)."""
        g = self.gains
        self.error_sum += self.zmp() - zmp_ref_now
        u = -g.gi * self.error_sum - g.gx @ self.state - g.gd @ zmp_ref_future
        self.state = g.a @ self.state + np.outer(g.b, u)
        return self.state
