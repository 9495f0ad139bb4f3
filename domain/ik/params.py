"""Solver parameters of the whole-body IK, including the two quality-time knobs N_collision and N_traj."""

from __future__ import annotations

import math
from dataclasses import dataclass

from domain.ik.errors import IkInputError


@dataclass(frozen=True)
class IkParams:
    """Parameters of one IK call; N_collision and N_traj are the thesis's quality-time knobs (7.2.1).

    n_collision: number of self-collision link pairs considered, the most relevant first; values
        above the available 883 are clamped to it [-].
    n_traj: number of waypoints a trajectory is sampled into, both ends included [-].
    n_max: Newton-Raphson iterations allowed per waypoint (thesis N_max = 100) [-].
    margin_m: smallest allowed distance between considered link pairs [m].
    influence_m: distance below which a pair enters the solver as an inequality [m].
    damper_gain: fraction of the remaining clearance a pair may lose per iteration [-].
    position_tolerance_m / rotation_tolerance_rad: hand convergence thresholds [m], [rad];
        iterating stops when they are met.
    accept_position_m / accept_rotation_rad: a best iterate within these (but not within the
        convergence thresholds, e.g. when a collision damper slows the last millimetre) is still
        accepted as feasible [m], [rad].
    feet_tolerance_m: allowed sole displacement [m] (and the same figure in [rad]).
    com_margin_m: the CoM must stay this far inside the support polygon [m].
    com_mode: "interval" (default) lets the CoM move anywhere at least com_margin_m inside the
        support polygon; "hold" keeps its initial ground position (the thesis's test motion).
    max_step_rad: largest joint change per iteration [rad] (base translation in [m]).
    damping: base Levenberg-Marquardt damping added to the hand task [-].
    posture_gain: pull towards the initial posture in the null space, per iteration [-].
    time_limit_s: wall-clock budget of one call; exceeding it gives an infeasible TIMEOUT answer [s].
    leg_weight / torso_weight: cost of moving a leg joint (and the floating base) or a torso joint
        relative to an arm joint in the least-norm metric [-]; higher keeps the body still.
    max_base_shift_m: the pelvis may move at most this far in world x and y from q_init (a task
        interval; None: unbounded). Whole-body sway beyond a few cm is what the simulated
        standing balance cannot follow [m].
    fallback_leg_weight: when a waypoint fails with the legs at leg_weight (balance, unreachable,
        blocked), it is solved again from the same start with this lighter leg weight (None: no
        retry); more sway, more reach [-].
    segment_checks: configurations checked for collision strictly between consecutive waypoints
        of a trajectory (joint-space interpolation; 0: none) [-].
    move_other_arm: let the arm that does not carry the task move too (for balance); off by
        default, which keeps the other arm still and the motion predictable.
    move_torso: let the torso joints move; off, the arm alone does the task (e.g. while the other
        hand holds an item still in the world: a torso turn swings it along).
    hold_other_hand: keep the other hand's tool frame where it is in the world (a hard task, 6
        rows of level 1; its arm then moves, against move_other_arm): the hand that holds an item
        still while this one works, even when the torso turns (a turn of 0.4 rad otherwise swung a
        held cup 25 cm).
    upright_base: keep the pelvis's orientation at q_init (a hard task, 3 rows of level 1), as a
        walking controller that balances with its legs does: a plan that rolls or turns the pelvis
        is not the motion such a robot makes (in the sim, pelvis turns of 4-8 deg in the plan put the
        hand 3-7 cm off). Off by default (the thesis's free whole-body IK).
    restarts: when an answer is infeasible for a reason its start can cause (unreachable, in
        collision, off balance; not bad input or time), solve again up to this many times from
        starts whose torso and arm joints are moved by seeded normal draws of `restart_noise_rad`;
        the first feasible answer is given, else the first answer. Long reaches among held items
        stall in local minima: of 12 starts within 2e-4 rad of one refused in the sim, 9 were
        feasible [-].
    restart_noise_rad: standard deviation of those draws [rad]; the same request gives the same
        answer (draw k is seeded with k).
    """

    n_collision: int = 30
    n_traj: int = 5
    n_max: int = 100
    margin_m: float = 0.01
    influence_m: float = 0.05
    damper_gain: float = 0.5
    position_tolerance_m: float = 1e-3
    rotation_tolerance_rad: float = math.radians(0.5)
    accept_position_m: float = 0.003
    accept_rotation_rad: float = math.radians(1.0)
    feet_tolerance_m: float = 1e-3
    com_margin_m: float = 0.02
    com_mode: str = "interval"
    max_step_rad: float = 0.5
    damping: float = 1e-4
    posture_gain: float = 0.05
    time_limit_s: float = 2.0
    leg_weight: float = 300.0
    torso_weight: float = 3.0
    fallback_leg_weight: float | None = None
    max_base_shift_m: float | None = 0.02
    segment_checks: int = 3
    move_other_arm: bool = False
    move_torso: bool = True
    hold_other_hand: bool = False
    upright_base: bool = False
    restarts: int = 0
    restart_noise_rad: float = 0.002

    def __post_init__(self) -> None:
        if not 0 <= self.restarts <= 20:
            raise IkInputError(f"IkParams.restarts must be in [0, 20], got {self.restarts}")
        if not (math.isfinite(self.restart_noise_rad) and 0 < self.restart_noise_rad <= 0.1):
            raise IkInputError(f"IkParams.restart_noise_rad must be in (0, 0.1] rad, got {self.restart_noise_rad}")
        if self.n_collision < 0:
            raise IkInputError(f"IkParams.n_collision must be >= 0, got {self.n_collision}")
        if self.n_traj < 2:
            raise IkInputError(f"IkParams.n_traj must be >= 2 (both path ends), got {self.n_traj}")
        if not 0 <= self.segment_checks <= 100:
            raise IkInputError(f"IkParams.segment_checks must be in [0, 100], got {self.segment_checks}")
        if not 1 <= self.n_max <= 10_000:
            raise IkInputError(f"IkParams.n_max must be in [1, 10000], got {self.n_max}")
        positive = {
            "margin_m": self.margin_m,
            "position_tolerance_m": self.position_tolerance_m,
            "rotation_tolerance_rad": self.rotation_tolerance_rad,
            "accept_position_m": self.accept_position_m,
            "accept_rotation_rad": self.accept_rotation_rad,
            "feet_tolerance_m": self.feet_tolerance_m,
            "max_step_rad": self.max_step_rad,
            "time_limit_s": self.time_limit_s,
        }
        for name, value in positive.items():
            if not (math.isfinite(value) and value > 0):
                raise IkInputError(f"IkParams.{name} must be a finite positive number, got {value}")
        if not (math.isfinite(self.influence_m) and self.influence_m > self.margin_m):
            raise IkInputError(
                f"IkParams.influence_m must exceed margin_m ({self.margin_m}), got {self.influence_m}"
            )
        if self.com_mode not in ("interval", "hold"):
            raise IkInputError(f"IkParams.com_mode must be 'interval' or 'hold', got {self.com_mode!r}")
        if not 0 < self.damper_gain <= 1:
            raise IkInputError(f"IkParams.damper_gain must be in (0, 1], got {self.damper_gain}")
        for name in ("leg_weight", "torso_weight", "fallback_leg_weight"):
            value = getattr(self, name)
            if value is None and name == "fallback_leg_weight":
                continue
            if not (math.isfinite(value) and value > 0):
                raise IkInputError(f"IkParams.{name} must be a finite positive number, got {value}")
        if self.max_base_shift_m is not None and not (
            math.isfinite(self.max_base_shift_m) and self.max_base_shift_m > 0
        ):
            raise IkInputError(f"IkParams.max_base_shift_m must be None or > 0, got {self.max_base_shift_m}")
        for name in ("com_margin_m", "damping", "posture_gain"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise IkInputError(f"IkParams.{name} must be finite and >= 0, got {value}")
