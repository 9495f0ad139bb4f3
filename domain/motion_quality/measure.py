"""Measure t_M per (N_collision, N_traj) by running the real IK, and build the planning quality-time table.

t_M of a combination is the median wall-clock time of `repeats` runs of `solve_trajectory`
(the thesis's t_M); q_M is eq. 7.1. An infeasible combination keeps its time but gets quality 0
and feasible = False, so the frontier skips it.
"""

from __future__ import annotations

import statistics
from collections.abc import Sequence
from dataclasses import dataclass, replace

from domain.ik import IkParams, TrajectoryProblem, load_ik_model, solve_trajectory
from domain.motion_quality.errors import MotionQualityInputError
from domain.motion_quality.planning_quality import planning_quality
from domain.motion_quality.table import QualityTimeEntry, QualityTimeTable


@dataclass(frozen=True)
class PlanningMeasurement:
    """One measured combination: parameters, median time [s], per-waypoint times [s], feasibility."""

    n_collision: int
    n_traj: int
    time_s: float
    waypoint_times_s: tuple[float, ...]
    iterations: int
    feasible: bool
    quality: float


def measure_planning(
    problem: TrajectoryProblem,
    n_collisions: Sequence[int],
    n_trajs: Sequence[int],
    n_traj_min: int,
    n_traj_max: int,
    params: IkParams | None = None,
    repeats: int = 3,
) -> tuple[PlanningMeasurement, ...]:
    """Run the solver for every combination and return the measurements (the clock is the only side input)."""
    if repeats < 1:
        raise MotionQualityInputError(f"repeats must be >= 1, got {repeats}")
    base = params or IkParams()
    n_max = load_ik_model().n_pairs
    out = []
    for n_traj in n_trajs:
        for n_col in n_collisions:
            p = replace(base, n_collision=int(n_col), n_traj=int(n_traj))
            times, wp_times, result = [], [], None
            for _ in range(repeats):
                result = solve_trajectory(problem, p)
                times.append(result.compute_time_s)
                wp_times.extend(w.compute_time_s for w in result.waypoints)
            assert result is not None
            q = planning_quality(min(n_col, n_max), n_traj, n_max, n_traj_min, n_traj_max)
            out.append(
                PlanningMeasurement(
                    n_collision=min(int(n_col), n_max),
                    n_traj=int(n_traj),
                    time_s=statistics.median(times),
                    waypoint_times_s=tuple(wp_times),
                    iterations=result.iterations,
                    feasible=result.feasible,
                    quality=q if result.feasible else 0.0,
                )
            )
    return tuple(out)


def planning_table(element: str, measurements: Sequence[PlanningMeasurement], notes: str = "") -> QualityTimeTable:
    """Quality-time table of motion planning from measurements (frontier = monotone chain, Fig. 7.4)."""
    entries = tuple(
        QualityTimeEntry(
            params={"n_collision": m.n_collision, "n_traj": m.n_traj},
            time_s=m.time_s,
            quality=m.quality,
            feasible=m.feasible,
        )
        for m in measurements
    )
    return QualityTimeTable(element=element, entries=entries, notes=notes or "q_M of thesis eq. 7.1")
