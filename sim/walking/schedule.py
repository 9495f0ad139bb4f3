"""The phase schedule of a walk: double/single support phases in time, ZMP reference and foot poses.

A walk of footsteps f_0..f_{n-1} from two standing feet is: a start transfer (double support,
ZMP from where it is to the first support foot), then for each step i a single support (the
f_i.side foot swings to f_i) and a double support (ZMP to the next support foot); after the last
step a final transfer brings the ZMP to the middle of the feet, then the robot is standing.
`step_index` of a phase is the footstep being swung (single) or just landed (double), -1 before
the first step. Stops and new footstep lists rewrite the phases after a splice time.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sim.errors import BadCommand
from sim.walking.footstep import SIDES, Footstep, other_side
from sim.walking.params import WalkingParams
from sim.walking.swing import swing_pose

DOUBLE = "double"
SINGLE = "single"
STANDING = "standing"

Pose = tuple[np.ndarray, np.ndarray]
"""A sole pose: position [m] (3,) and rotation matrix (3, 3) in the plan frame."""


@dataclass(frozen=True)
class Phase:
    """One support phase over [t_start, t_end) [s] (t_end = inf when standing).

    feet: both sole poses at the start of the phase; zmp_start/zmp_end [m] (3,) the ZMP
    reference at both ends (linear in between); in single support `swing` is the moving foot,
    `target` its landing pose and `swing_height` [m] its clearance; `footstep` the step swung or
    just landed; `final` marks the transfer that ends a walk; `walk_id` the footstep list it
    belongs to (0 = none).
    """

    kind: str
    t_start: float
    t_end: float
    step_index: int
    feet: dict[str, Pose]
    zmp_start: np.ndarray
    zmp_end: np.ndarray
    swing: str | None = None
    target: Pose | None = None
    swing_height: float = 0.0
    footstep: Footstep | None = None
    final: bool = False
    walk_id: int = 0

    @property
    def support(self) -> str | None:
        """The foot carrying the robot in single support, None otherwise."""
        return None if self.swing is None else other_side(self.swing)

    @property
    def duration(self) -> float:
        """[s]"""
        return self.t_end - self.t_start


def zmp_point(pose: Pose, offset_x: float) -> np.ndarray:
    """The ZMP reference point of one sole: its frame origin shifted `offset_x` [m] forward."""
    position, rotation = pose
    return position + rotation[:, 0] * offset_x


def feet_middle(feet: dict[str, Pose], offset_x: float) -> np.ndarray:
    """Midpoint of the two soles' ZMP points [m]."""
    return 0.5 * (zmp_point(feet["left"], offset_x) + zmp_point(feet["right"], offset_x))


def build_phases(
    t0: float,
    feet: dict[str, Pose],
    zmp_start: np.ndarray,
    footsteps: list[Footstep],
    params: WalkingParams,
    first_transfer_s: float,
    walk_id: int = 0,
    hold_s: float = 0.0,
    first_index: int = 0,
) -> list[Phase]:
    """Phases of a walk starting at t0 [s] with both feet down at `feet` and the ZMP at zmp_start;
    hold_s [s] keeps the ZMP still first, so the preview sees the first move a horizon ahead."""
    off = params.zmp_offset_x_m
    feet = {side: (np.array(p, float), np.array(r, float)) for side, (p, r) in feet.items()}
    phases: list[Phase] = []
    t = t0
    zmp = np.array(zmp_start, dtype=float)
    if hold_s > 0.0 and footsteps:
        phases.append(Phase(DOUBLE, t, t + hold_s, first_index - 1, feet, zmp, zmp, walk_id=walk_id))
        t += hold_s
    if not footsteps:
        end = feet_middle(feet, off)
        phases.append(Phase(DOUBLE, t, t + first_transfer_s, first_index - 1, feet, zmp, end, final=True, walk_id=walk_id))
        t += first_transfer_s
        phases.append(Phase(STANDING, t, math.inf, first_index - 1, feet, end, end, walk_id=walk_id))
        return phases
    first_support = zmp_point(feet[other_side(footsteps[0].side)], off)
    phases.append(Phase(DOUBLE, t, t + first_transfer_s, first_index - 1, feet, zmp, first_support, walk_id=walk_id))
    t += first_transfer_s
    for i, step in enumerate(footsteps):
        index = first_index + i
        duration = step.duration_s if step.duration_s is not None else params.step_duration_s
        t_single = duration * (1.0 - params.double_support_ratio)
        t_double = duration * params.double_support_ratio
        support = other_side(step.side)
        support_point = zmp_point(feet[support], off)
        height = step.swing_height_m if step.swing_height_m is not None else params.swing_height_m
        target = (step.position.copy(), step.rotation.copy())
        phases.append(
            Phase(SINGLE, t, t + t_single, index, feet, support_point, support_point,
                  swing=step.side, target=target, swing_height=height, footstep=step, walk_id=walk_id)
        )
        t += t_single
        feet = {**feet, step.side: target}
        if i + 1 < len(footsteps):
            nxt = zmp_point(feet[other_side(footsteps[i + 1].side)], off)
            phases.append(Phase(DOUBLE, t, t + t_double, index, feet, support_point, nxt, footstep=step, walk_id=walk_id))
            t += t_double
        else:
            end = feet_middle(feet, off)
            final_s = max(params.final_transfer_s, t_double)
            phases.append(Phase(DOUBLE, t, t + final_s, index, feet, support_point, end, footstep=step, final=True, walk_id=walk_id))
            t += final_s
            phases.append(Phase(STANDING, t, math.inf, index, feet, end, end, walk_id=walk_id))
    return phases


class Schedule:
    """The current phase list and lookups by time: phase, ZMP reference, CoM height, foot poses."""

    def __init__(self, phases: list[Phase], params: WalkingParams) -> None:
        if not phases:
            raise BadCommand("a schedule needs at least one phase")
        self.params = params
        self._set(phases)

    @classmethod
    def standing(cls, t0: float, feet: dict[str, Pose], params: WalkingParams) -> Schedule:
        """A robot standing still on `feet` from t0 [s]."""
        mid = feet_middle(feet, params.zmp_offset_x_m)
        return cls([Phase(STANDING, t0, math.inf, -1, feet, mid, mid)], params)

    def _set(self, phases: list[Phase]) -> None:
        self.phases = phases
        self._starts = np.array([p.t_start for p in phases])
        self._ends = np.array([p.t_end for p in phases])
        self._zs = np.array([p.zmp_start for p in phases])
        self._ze = np.array([p.zmp_end for p in phases])

    def index_at(self, t: float) -> int:
        """Index of the phase containing time t [s] (the first one before it starts)."""
        return max(0, int(np.searchsorted(self._starts, t, side="right")) - 1)

    def phase_at(self, t: float) -> Phase:
        """The phase containing time t [s]."""
        return self.phases[self.index_at(t)]

    def zmp_at(self, times: np.ndarray) -> np.ndarray:
        """ZMP reference (N, 3) [m] at times (N,) [s]: a smoothstep (3w^2 - 2w^3) across each phase."""
        times = np.asarray(times, dtype=float)
        idx = np.maximum(0, np.searchsorted(self._starts, times, side="right") - 1)
        start = self._starts[idx]
        length = self._ends[idx] - start
        finite = np.isfinite(length) & (length > 0)
        w = np.where(finite, (times - start) / np.where(finite, length, 1.0), 0.0)
        w = np.clip(w, 0.0, 1.0)
        w = (w * w * (3.0 - 2.0 * w))[:, None]
        return self._zs[idx] + (self._ze[idx] - self._zs[idx]) * w

    def ground_height(self, t: float, window_s: float) -> float:
        """Smoothed height of the ZMP reference around t (triangular window of width
        2 * window_s) [m]: the CoM height follows it, so it rises on stairs before and while the
        weight moves to the upper foot."""
        offsets = np.linspace(-window_s, window_s, 21)
        weights = window_s - np.abs(offsets) + 1e-9
        z = self.zmp_at(t + offsets)[:, 2]
        return float(weights @ z / weights.sum())

    def feet_at(self, t: float) -> dict[str, Pose]:
        """Planned sole poses of both feet at time t [s]."""
        phase = self.phase_at(t)
        if phase.kind != SINGLE:
            return phase.feet
        assert phase.swing is not None and phase.target is not None
        s = (t - phase.t_start) / phase.duration
        p0, r0 = phase.feet[phase.swing]
        p1, r1 = phase.target
        return {**phase.feet, phase.swing: swing_pose(p0, r0, p1, r1, phase.swing_height, s)}

    def swing_progress(self, t: float) -> float:
        """Fraction [0, 1] of the current single support elapsed, 0 outside single support."""
        phase = self.phase_at(t)
        if phase.kind != SINGLE:
            return 0.0
        return min(1.0, max(0.0, (t - phase.t_start) / phase.duration))

    def stop(self, t: float) -> float:
        """Stop at the next breakpoint: at once in double support (no further step starts), at the
        landing of the current swing in single support. The double support under way (or the one
        after the landing) still carries the ZMP to the front foot, which brakes the CoM; a final
        transfer then brings it to the middle of the feet. Returns the time [s] the stop takes
        effect."""
        i = self.index_at(t)
        phase = self.phases[i]
        if phase.kind == STANDING or phase.final:
            return t
        effective = phase.t_end if phase.kind == SINGLE else t
        j = i + 1 if phase.kind == SINGLE else i
        kept = self.phases[: j + 1]
        last = kept[-1]
        if last.kind != DOUBLE or last.final:
            return effective
        feet = last.feet
        end = feet_middle(feet, self.params.zmp_offset_x_m)
        start = last.t_end
        final_s = self.params.final_transfer_s
        kept.append(Phase(DOUBLE, start, start + final_s, last.step_index, feet, last.zmp_end, end,
                          footstep=None, final=True, walk_id=last.walk_id))
        kept.append(Phase(STANDING, start + final_s, math.inf, last.step_index, feet, end, end, walk_id=last.walk_id))
        self._set(kept)
        return effective

    def replace_steps(self, t: float, footsteps: list[Footstep], walk_id: int, first_index: int = 0) -> float:
        """Walk `footsteps` instead of the remaining steps, from the next breakpoint (at once in
        double support or standing, after the current swing lands otherwise). Returns the splice
        time [s]."""
        i = self.index_at(t)
        phase = self.phases[i]
        p = self.params
        if phase.kind == SINGLE:
            assert phase.swing is not None and phase.target is not None
            feet = {**phase.feet, phase.swing: phase.target}
            start = phase.t_end
            kept = self.phases[: i + 1]
            zmp = phase.zmp_end
            first = p.step_duration_s * p.double_support_ratio
            hold = 0.0
        else:
            feet = phase.feet
            start = t
            zmp = self.zmp_at(np.array([t]))[0]
            kept = [q for q in self.phases[:i] if q.t_start < t]
            if phase.t_start < t:
                kept.append(_truncated(phase, t, zmp))
            remaining = phase.t_end - t if math.isfinite(phase.t_end) else math.inf
            if phase.kind == STANDING or phase.final:
                first = max(min(remaining, p.start_transfer_s), p.step_duration_s * p.double_support_ratio)
            else:  # mid-walk: keep the timing the pattern generator already previewed
                first = max(remaining, 0.05)
            hold = p.start_hold_s if phase.kind == STANDING else 0.0
        new = build_phases(start, feet, zmp, footsteps, p, first, walk_id=walk_id, hold_s=hold,
                           first_index=first_index)
        self._set(kept + new)
        return start


def _truncated(phase: Phase, t: float, zmp_now: np.ndarray) -> Phase:
    """The part of `phase` before t, ending at the ZMP value it had at t."""
    return Phase(phase.kind, phase.t_start, t, phase.step_index, phase.feet, phase.zmp_start, zmp_now,
                 swing=phase.swing, target=phase.target, swing_height=phase.swing_height,
                 footstep=phase.footstep, final=phase.final, walk_id=phase.walk_id)


def initial_feet(left: Pose, right: Pose) -> dict[str, Pose]:
    """Both feet as a dict keyed by side."""
    return dict(zip(SIDES, (left, right), strict=True))

