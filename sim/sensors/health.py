"""Simulated robot health signals: actuator temperatures, battery voltage, absolute-vs-relative encoders.

Thesis Table 3.2 lists the signals an operator watches; these models give them plausible dynamics:
- temperature: first-order thermal model per actuator heated by tau^2 (copper loss),
  C dT/dt = c_heat tau^2 - (T - T_ambient) / R_th;
- battery: open-circuit voltage falling linearly with state of charge, minus an internal
  resistance drop; current = (mechanical power / efficiency + electronics power) / voltage;
- encoders: the relative (motor-side, incremental) encoder sees the joint through the gear's
  compliance (q + tau / k_gear); the absolute (output-side, Hall) encoder is quantised and noisy;
  their difference is what the operator's view shows.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class HealthParams:
    """ambient_c [°C]; thermal_tau_s: time constant R_th C [s]; heat_k_per_nm2: steady rise per
    tau^2 [K/(N m)^2]; battery: full/empty open-circuit voltage [V], capacity [A h], internal
    resistance [ohm], drive efficiency [-], electronics power [W]; encoders: gear stiffness
    [N m/rad], absolute encoder bits, absolute encoder noise [rad]."""

    ambient_c: float = 25.0
    thermal_tau_s: float = 300.0
    heat_k_per_nm2: float = 0.004
    v_full: float = 54.6
    v_empty: float = 42.0
    capacity_ah: float = 15.0
    r_internal_ohm: float = 0.08
    efficiency: float = 0.6
    electronics_w: float = 150.0
    gear_stiffness_nm_rad: float = 20000.0
    abs_encoder_bits: int = 14
    abs_encoder_noise_rad: float = 2e-4


@dataclass(frozen=True)
class HealthReading:
    """Actuator temperatures [°C] (ACTUATED_JOINTS order), battery voltage [V], current [A] and
    state of charge [0-1], absolute and relative encoder angles [rad] and their difference [rad]."""

    temperatures_c: np.ndarray
    battery_voltage_v: float
    battery_current_a: float
    battery_soc: float
    encoder_absolute: np.ndarray
    encoder_relative: np.ndarray
    encoder_difference: np.ndarray


class HealthModel:
    """Integrates the health signals from joint torques and velocities at the control rate."""

    def __init__(
        self, n_joints: int, rng: np.random.Generator, params: HealthParams | None = None
    ) -> None:
        self.params = params or HealthParams()
        self._rng = rng
        self._temp = np.full(n_joints, self.params.ambient_c)
        self._soc = 1.0
        self._current = 0.0
        self._q = np.zeros(n_joints)
        self._tau = np.zeros(n_joints)

    def update(self, dt: float, q: np.ndarray, dq: np.ndarray, tau: np.ndarray) -> None:
        """Advance by dt [s] given joint positions [rad], velocities [rad/s], torques [N m]."""
        p = self.params
        steady = p.ambient_c + p.heat_k_per_nm2 * tau * tau
        self._temp += (steady - self._temp) * (dt / p.thermal_tau_s)
        power = float(np.sum(np.abs(tau * dq))) / p.efficiency + p.electronics_w
        v = self._voltage()
        self._current = power / max(v, 1.0)
        self._soc = max(0.0, self._soc - self._current * dt / (p.capacity_ah * 3600.0))
        self._q = np.array(q, dtype=float)
        self._tau = np.array(tau, dtype=float)

    def _voltage(self) -> float:
        p = self.params
        return p.v_empty + (p.v_full - p.v_empty) * self._soc - p.r_internal_ohm * self._current

    def drain(self, fraction: float) -> None:
        """Remove `fraction` [0-1] of the full charge at once (for tests and scenarios)."""
        self._soc = float(np.clip(self._soc - fraction, 0.0, 1.0))

    def reading(self) -> HealthReading:
        """The signals now."""
        p = self.params
        step = 2 * np.pi / (1 << p.abs_encoder_bits)
        absolute = (
            np.round(
                (self._q + self._rng.normal(0.0, p.abs_encoder_noise_rad, self._q.shape)) / step
            )
            * step
        )
        relative = self._q + self._tau / p.gear_stiffness_nm_rad
        return HealthReading(
            temperatures_c=self._temp.copy(),
            battery_voltage_v=self._voltage(),
            battery_current_a=self._current,
            battery_soc=self._soc,
            encoder_absolute=absolute,
            encoder_relative=relative,
            encoder_difference=absolute - relative,
        )
