"""A plan ready to execute and schedule: IK trajectory + joint-trajectory command + predicted quality and duration.

This is what the IK actor answers with: the waypoints as a joint trajectory (names, times from
now [s], positions [rad]) at the requested speed, the planning quality q_M (eq. 7.1) of the
parameters used, the execution quality q_E at that speed (interpolated in a measured q_E
table, if one is given) and the execution duration.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from domain.ik import (
    IkParams,
    IkResult,
    ReachProblem,
    TrajectoryProblem,
    TrajectoryResult,
    load_ik_model,
    solve_reach,
    solve_trajectory,
)
from domain.motion_quality.errors import MotionQualityInputError
from domain.motion_quality.planning_quality import planning_quality
from domain.motion_quality.table import QualityTimeTable
from domain.motion_quality.timing import segment_durations
from domain.robot import talos

COMMANDED_JOINTS: tuple[str, ...] = tuple(
    j for j in talos.ACTUATED_JOINTS if not j.startswith(("gripper_", "head_"))
)
"""Joints an IK plan moves (legs, torso, arms), in ACTUATED_JOINTS order."""


@dataclass(frozen=True)
class MotionPlan:
    """An executable plan with its predictions.

    feasible / reason / message: from the IK (reason is an `Infeasibility` or None).
    joints: names of the commanded joints; times_s: (N,) times after the start [s];
    positions: (N, len(joints)) joint positions [rad]; duration_s: times_s[-1] (0 if infeasible).
    q_m: planning quality of (N_collision, N_traj); q_e: execution quality at speed_fraction,
    None without a q_E table; compute_time_s: IK time [s].
    """

    feasible: bool
    reason: object
    message: str
    joints: tuple[str, ...]
    times_s: np.ndarray
    positions: np.ndarray
    duration_s: float
    speed_fraction: float
    q_m: float
    q_e: float | None
    compute_time_s: float
    ik: IkResult | TrajectoryResult


def interpolate_quality(table: QualityTimeTable, param: str, value: float) -> float:
    """Quality at `param` = value, linear between the table's entries (clamped at the ends)."""
    points = sorted((float(e.params[param]), e.quality) for e in table.entries if param in e.params)
    if not points:
        raise MotionQualityInputError(f"table {table.element!r} has no entries with parameter {param!r}")
    xs, ys = zip(*points, strict=True)
    return float(np.interp(value, xs, ys))


def plan_motion(
    problem: ReachProblem | TrajectoryProblem,
    params: IkParams,
    speed_fraction: float,
    n_traj_min: int = 5,
    n_traj_max: int = 20,
    execution_table: QualityTimeTable | None = None,
) -> MotionPlan:
    """Solve the IK and turn it into a timed joint trajectory with predicted q_M, q_E and duration.

    A reach is one waypoint (q_M then uses N_traj = n_traj_max: a single pose has no path to
    resolve); a trajectory has params.n_traj waypoints. Never raises for bad IK input (the answer
    is infeasible); a speed outside [0.1, 1] raises MotionQualityInputError.
    """
    if not (0.1 - 1e-12 <= speed_fraction <= 1.0):
        raise MotionQualityInputError(f"speed_fraction must be in [0.1, 1], got {speed_fraction}")
    ik = load_ik_model()
    if isinstance(problem, ReachProblem):
        result: IkResult | TrajectoryResult = solve_reach(problem, params)
        feasible, reason, message = result.feasible, result.reason, result.message
        waypoints = result.q[None, :] if result.feasible else np.zeros((0, ik.full.nq))
        n_traj = n_traj_max
    else:
        result = solve_trajectory(problem, params)
        feasible, reason, message = result.feasible, result.reason, result.message
        waypoints = result.q_trajectory if result.feasible else np.zeros((0, ik.full.nq))
        n_traj = params.n_traj
    cols = [int(ik.full.joints[ik.full.getJointId(j)].idx_q) for j in COMMANDED_JOINTS]
    q_m = planning_quality(min(params.n_collision, ik.n_pairs), n_traj, ik.n_pairs, n_traj_min, n_traj_max)
    q_e = None
    if execution_table is not None:
        q_e = interpolate_quality(execution_table, "speed_fraction", speed_fraction)
    if not feasible:
        return MotionPlan(
            False, reason, message, COMMANDED_JOINTS, np.zeros(0), np.zeros((0, len(cols))), 0.0,
            speed_fraction, 0.0, q_e, result.compute_time_s, result,
        )
    start = np.asarray(problem.q_init, dtype=float)
    times = np.cumsum(segment_durations(ik.full, np.vstack([start, waypoints]), speed_fraction))
    return MotionPlan(
        True, None, "", COMMANDED_JOINTS, times, waypoints[:, cols].copy(), float(times[-1]),
        speed_fraction, q_m, q_e, result.compute_time_s, result,
    )
