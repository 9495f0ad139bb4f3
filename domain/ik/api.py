"""Public entry points of the IK: solve_reach and solve_trajectory; they answer, they do not raise.

Bad input (unknown arm or frame, NaN or malformed target or configuration) and impossible goals
(unreachable, in collision, off balance, out of time) come back as an infeasible result with a
reason, a message and the best residual found. Only a malformed IkParams raises (IkInputError),
at its construction.
"""

from __future__ import annotations

import math
import threading
import time
from dataclasses import replace

import coal
import numpy as np
import pinocchio as pin

from domain.ik.environment import BoxObstacle, Environment, bounding_radii
from domain.ik.errors import IkInputError
from domain.ik.held import HeldItem, HeldItems
from domain.ik.ik_model import ARMS, IkModel, load_ik_model, tool_frame
from domain.ik.params import IkParams
from domain.ik.paths import sample_path
from domain.ik.problem import ReachProblem, TrajectoryProblem
from domain.ik.result import IkResult, Infeasibility, TrajectoryResult
from domain.ik.solver import Constraints, SolveOutcome, WholeBodySolver
from domain.ik.support_polygon import support_polygon
from domain.robot import talos

TARGET_PROBE_RADIUS_M = 0.02
"""A target whose probe sphere of this radius intersects the body (not the moving arm) is in collision [m]."""

_local = threading.local()


def solver() -> WholeBodySolver:
    """This thread's solver (data buffers are per thread; the model is shared)."""
    s = getattr(_local, "solver", None)
    if s is None:
        s = WholeBodySolver(load_ik_model())
        _local.solver = s
    return s


def _arm_chain_joints(model: pin.Model, arm: str) -> set[int]:
    return {jid for jid in range(model.njoints) if model.names[jid].startswith(f"arm_{arm}_")}


def _resolve_frame(ik: IkModel, arm: str, frame: str) -> int:
    if not isinstance(arm, str) or arm not in ARMS:
        raise _Answer(Infeasibility.UNKNOWN_ARM, f"unknown arm {arm!r}; expected one of {ARMS}")
    if not isinstance(frame, str):
        raise _Answer(Infeasibility.UNKNOWN_FRAME, f"frame must be a name, got {type(frame).__name__}")
    name = tool_frame(arm) if frame == "tool" else frame
    if not ik.model.existFrame(name):
        raise _Answer(Infeasibility.UNKNOWN_FRAME, f"unknown frame {frame!r}")
    fid = int(ik.model.getFrameId(name))
    if ik.model.frames[fid].parentJoint not in _arm_chain_joints(ik.model, arm):
        raise _Answer(Infeasibility.UNKNOWN_FRAME, f"frame {frame!r} is not on the {arm} arm")
    return fid


def _check_target(target: object, name: str) -> pin.SE3:
    if not isinstance(target, pin.SE3):
        raise _Answer(Infeasibility.INVALID_INPUT, f"{name} must be a pinocchio.SE3")
    if not (np.all(np.isfinite(target.translation)) and np.all(np.isfinite(target.rotation))):
        raise _Answer(Infeasibility.INVALID_INPUT, f"{name} has NaN or infinite entries")
    r = target.rotation
    if np.abs(r.T @ r - np.eye(3)).max() > 1e-6 or np.linalg.det(r) < 0:
        raise _Answer(Infeasibility.INVALID_INPUT, f"{name}.rotation is not a rotation matrix")
    return target


def _check_q(ik: IkModel, q_init: object) -> np.ndarray:
    try:
        q = np.asarray(q_init, dtype=float) if isinstance(q_init, (np.ndarray, list, tuple)) else None
    except (TypeError, ValueError):
        q = None
    if q is None or q.shape != (ik.full.nq,):
        shape = getattr(q, "shape", type(q_init).__name__)
        raise _Answer(Infeasibility.INVALID_INPUT, f"q_init must have shape ({ik.full.nq},), got {shape}")
    if not np.all(np.isfinite(q)):
        raise _Answer(Infeasibility.INVALID_INPUT, "q_init has NaN or infinite entries")
    norm = float(np.linalg.norm(q[3:7]))
    if abs(norm - 1.0) > 1e-3:
        raise _Answer(Infeasibility.INVALID_INPUT, f"q_init base quaternion has norm {norm:.4f}, not 1")
    q = q.copy()
    q[3:7] /= norm
    return q


class _Answer(Exception):
    """Internal: an early infeasible answer."""

    def __init__(self, reason: Infeasibility, message: str) -> None:
        super().__init__(message)
        self.reason = reason
        self.message = message


def _keep_other_hand(s: WholeBodySolver, arm: str, cons: Constraints, params: IkParams) -> Constraints:
    """With params.hold_other_hand, the other hand's tool pose at the start (the kinematics of
    the start configuration are current) becomes a kept frame."""
    if not params.hold_other_hand:
        return cons
    fid = s.ik.frame_id(tool_frame("right" if arm == "left" else "left"))
    return replace(cons, kept=((fid, s.data.oMf[fid].copy()),))


def _constraints(s: WholeBodySolver, q: np.ndarray, params: IkParams) -> Constraints:
    s.update(q, with_distances=False)
    frames = tuple(s.ik.frame_id(talos.SOLE_FRAMES[side]) for side in ("left", "right"))
    soles = tuple(s.data.oMf[f].copy() for f in frames)
    polygon = support_polygon(list(soles))
    com = s.data.com[0][:2].copy()
    if polygon.signed_distance(com) < params.com_margin_m:
        com = polygon.centroid()
    return Constraints(
        sole_frames=(frames[0], frames[1]),
        sole_targets=(soles[0], soles[1]),
        com_target_xy=com,
        polygon=polygon,
        q_reference=q.copy(),
        base_rotation=s.data.oMi[1].rotation.copy(),
        com_height_m=float(s.data.com[0][2]),
    )


_RADII: dict[int, np.ndarray] = {}


def _radii(s: WholeBodySolver) -> np.ndarray:
    geom = s.ik.collision
    radii = _RADII.get(id(geom))
    if radii is None:
        radii = bounding_radii(geom)
        _RADII[id(geom)] = radii
    return radii


def _target_in_body(s: WholeBodySolver, arm: str, target: pin.SE3) -> str | None:
    """Name of a body geometry (not of the moving arm) that the target point lies in, else None."""
    geom = s.ik.collision
    radii = _radii(s)
    pin.updateGeometryPlacements(s.model, s.data, geom, s.gdata)
    probe = coal.Sphere(TARGET_PROBE_RADIUS_M)
    probe_tf = coal.Transform3s(np.eye(3), target.translation)
    request, result = coal.DistanceRequest(), coal.DistanceResult()
    moving = (f"arm_{arm}_", f"wrist_{arm}_", f"gripper_{arm}_")
    for k, obj in enumerate(geom.geometryObjects):
        placement = s.gdata.oMg[k]
        if np.linalg.norm(placement.translation - target.translation) > radii[k] + TARGET_PROBE_RADIUS_M:
            continue
        if obj.name.startswith(moving):
            continue
        result.clear()
        tf = coal.Transform3s(placement.rotation, placement.translation)
        if coal.distance(probe, probe_tf, obj.geometry, tf, request, result) < 0:
            return obj.name
    return None


def _result(
    s: WholeBodySolver,
    q_full_ref: np.ndarray,
    outcome: SolveOutcome | None,
    reason: Infeasibility | None,
    message: str,
    started: float,
    q_fallback: np.ndarray,
) -> IkResult:
    elapsed = time.perf_counter() - started
    if outcome is None:
        return IkResult(
            feasible=False,
            reason=reason,
            message=message,
            q=np.array(q_fallback, dtype=float),
            position_error_m=math.inf,
            rotation_error_rad=math.inf,
            feet_error_m=math.inf,
            com_margin_m=-math.inf,
            min_distance_m=math.inf,
            closest_pair=("", ""),
            iterations=0,
            compute_time_s=elapsed,
        )
    ev = outcome.evaluation
    pair = s.ik.pair_names[ev.closest_pair] if ev.closest_pair >= 0 else ("", "")
    return IkResult(
        feasible=reason is None,
        reason=reason,
        message=message,
        q=s.ik.expand(outcome.q, q_full_ref),
        position_error_m=ev.position_error_m,
        rotation_error_rad=ev.rotation_error_rad,
        feet_error_m=ev.feet_error_m,
        com_margin_m=ev.com_margin_m,
        min_distance_m=ev.min_distance_m,
        closest_pair=pair,
        iterations=outcome.iterations,
        compute_time_s=elapsed,
        min_obstacle_distance_m=ev.obstacle_distance_m,
        closest_obstacle=ev.closest_obstacle,
        min_held_distance_m=ev.held_distance_m,
        closest_held=ev.closest_held,
    )


def _classify(outcome: SolveOutcome, params: IkParams) -> tuple[Infeasibility | None, str]:
    ev = outcome.evaluation
    residual = f"best residual {ev.position_error_m * 1e3:.1f} mm, {math.degrees(ev.rotation_error_rad):.2f} deg"
    if outcome.converged:
        return None, ""
    if (
        outcome.acceptable
        and ev.position_error_m <= params.accept_position_m
        and ev.rotation_error_rad <= params.accept_rotation_rad
    ):
        return None, ""
    if outcome.timed_out:
        return Infeasibility.TIMEOUT, f"time limit {params.time_limit_s} s reached after {outcome.iterations} iterations; {residual}"
    if ev.min_distance_m < params.margin_m:
        return Infeasibility.SELF_COLLISION, f"a considered pair is {ev.min_distance_m * 1e3:.1f} mm apart (margin {params.margin_m * 1e3:.0f} mm); {residual}"
    if ev.obstacle_distance_m < params.margin_m:
        a, b = ev.closest_obstacle
        return Infeasibility.OBSTACLE_COLLISION, f"{a} is {ev.obstacle_distance_m * 1e3:.1f} mm from obstacle {b} (margin {params.margin_m * 1e3:.0f} mm); {residual}"
    if ev.held_distance_m < params.margin_m:
        a, b = ev.closest_held
        kind = Infeasibility.OBSTACLE_COLLISION if b.startswith("obstacle ") else Infeasibility.SELF_COLLISION
        return kind, f"{a} is {ev.held_distance_m * 1e3:.1f} mm from {b} (margin {params.margin_m * 1e3:.0f} mm); {residual}"
    if ev.kept_error_m > params.accept_position_m:
        return Infeasibility.UNREACHABLE, f"the other hand cannot stay where it is (off by {ev.kept_error_m * 1e3:.1f} mm); {residual}"
    if ev.feet_error_m > params.feet_tolerance_m or ev.com_margin_m < params.com_margin_m - 1e-3:
        return Infeasibility.BALANCE, f"feet or CoM constraint not met (feet {ev.feet_error_m * 1e3:.1f} mm, CoM margin {ev.com_margin_m * 1e3:.1f} mm); {residual}"
    if outcome.blocked_by_collision:
        also = f" (and {ev.closest_held[0]} is against {ev.closest_held[1]})" if outcome.held_blocked else ""
        return Infeasibility.TARGET_IN_COLLISION, f"self-collision avoidance blocks the target{also}; {residual}"
    if outcome.obstacle_blocked:
        return Infeasibility.TARGET_IN_COLLISION, f"obstacle {ev.closest_obstacle[1]} blocks the target; {residual}"
    if outcome.held_blocked:
        a, b = ev.closest_held
        return Infeasibility.TARGET_IN_COLLISION, f"{a} against {b} blocks the target; {residual}"
    if outcome.balance_bound:
        return Infeasibility.BALANCE, f"reaching further would move the CoM out of the support polygon; {residual}"
    if outcome.base_bound:
        return Infeasibility.BALANCE, f"reaching further would move the pelvis more than {params.max_base_shift_m} m; {residual}"
    return Infeasibility.UNREACHABLE, f"target not reached in {outcome.iterations} iterations; {residual}"


def _solve_one(
    s: WholeBodySolver,
    q_red: np.ndarray,
    q_full_ref: np.ndarray,
    hand: int,
    arm: str,
    target: pin.SE3,
    cons: Constraints,
    params: IkParams,
    deadline: float,
    started: float,
    env: Environment | None = None,
    held: HeldItems | None = None,
) -> IkResult:
    hit = _target_in_body(s, arm, target) if s.ik.model.frames[hand].name == tool_frame(arm) else None
    if hit is None and env:
        inside = env.contains(target.translation, TARGET_PROBE_RADIUS_M)
        hit = f"obstacle {inside}" if inside is not None else None
    if hit is not None:
        distances = s.update(q_red, with_distances=True, placements=True)
        outcome = SolveOutcome(
            q=q_red, evaluation=s.evaluate(q_red, hand, target, cons, distances), iterations=0,
            converged=False, timed_out=False, blocked_by_collision=True, acceptable=False,
        )
        return _result(
            s, q_full_ref, outcome, Infeasibility.TARGET_IN_COLLISION,
            f"target position lies inside {hit}; residual at the start "
            f"{outcome.evaluation.position_error_m * 1e3:.1f} mm", started, q_full_ref,
        )
    frozen_joints: set[int] = set()
    if not params.move_other_arm and not params.hold_other_hand:
        frozen_joints |= _arm_chain_joints(s.model, "right" if arm == "left" else "left")
    if not params.move_torso:
        frozen_joints |= {j for j in range(s.model.njoints) if s.model.names[j].startswith("torso_")}
    frozen = np.array([s.model.joints[j].idx_v for j in sorted(frozen_joints)], dtype=int) if frozen_joints else None
    outcome = s.solve_pose(q_red, hand, target, cons, params, deadline, frozen, env, held)
    reason, message = _classify(outcome, params)
    fallback = params.fallback_leg_weight
    if reason in _RETRIABLE and fallback is not None and fallback < params.leg_weight:
        # the still-legs metric failed: let the legs move more (hips back, lean) and try again
        retry_params = replace(params, leg_weight=fallback)
        retry = s.solve_pose(q_red, hand, target, cons, retry_params, deadline, frozen, env, held)
        retry = replace(retry, iterations=retry.iterations + outcome.iterations)
        retry_reason, retry_message = _classify(retry, retry_params)
        if retry_reason is None or retry.evaluation.position_error_m < outcome.evaluation.position_error_m:
            outcome, reason, message = retry, retry_reason, retry_message
    return _result(s, q_full_ref, outcome, reason, message, started, q_full_ref)


_RETRIABLE = (Infeasibility.BALANCE, Infeasibility.UNREACHABLE, Infeasibility.TARGET_IN_COLLISION)


def _sequence_of(value: object, kind: type, field: str) -> tuple:
    """`value` as a tuple of `kind` (None and () give ()); else an invalid-input answer naming `field`."""
    if value is None or value == ():
        return ()
    try:
        items = tuple(value)  # type: ignore[call-overload]
    except TypeError:
        items = None
    if items is None or not all(isinstance(v, kind) for v in items):
        raise _Answer(Infeasibility.INVALID_INPUT, f"{field} must be a sequence of {kind.__name__}")
    return items


def _environment(s: WholeBodySolver, obstacles: object) -> Environment | None:
    items = _sequence_of(obstacles, BoxObstacle, "obstacles")
    return Environment(items, s.ik.collision, _radii(s)) if items else None


def _held_items(s: WholeBodySolver, held: object, env: Environment | None, held_obstacles: object = ()) -> HeldItems | None:
    items = _sequence_of(held, HeldItem, "held")
    boxes = (*(env.obstacles if env else ()), *_sequence_of(held_obstacles, BoxObstacle, "held_obstacles"))
    try:
        return HeldItems(items, s.ik, _radii(s), boxes) if items else None
    except IkInputError as err:
        raise _Answer(Infeasibility.INVALID_INPUT, str(err)) from None


def _prepare(ik: IkModel, arm: str, frame: str, q_init: object) -> tuple[int, np.ndarray]:
    hand = _resolve_frame(ik, arm, frame)
    q = _check_q(ik, q_init)
    return hand, q


def _clip_to_limits(ik: IkModel, q_red: np.ndarray) -> np.ndarray:
    q = q_red.copy()
    q[7:] = np.clip(q[7:], ik.q_lower[7:], ik.q_upper[7:])
    return q


RESTARTABLE = frozenset((Infeasibility.UNREACHABLE, Infeasibility.TARGET_IN_COLLISION, Infeasibility.SELF_COLLISION,
                         Infeasibility.OBSTACLE_COLLISION, Infeasibility.BALANCE))
"""Reasons a nearby start may not have (IkParams.restarts); bad input and time are not."""


def _with_restarts(problem, params: IkParams, once):  # type: ignore[no-untyped-def]
    """`once(problem, params)`, then (IkParams.restarts) again from perturbed upper-body starts
    while infeasible for a RESTARTABLE reason; compute_time_s covers every try."""
    first = once(problem, params)
    if first.feasible or params.restarts == 0 or first.reason not in RESTARTABLE:
        return first
    full = solver().ik.full
    upper = [int(full.joints[full.getJointId(n)].idx_q) for n in talos.UPPER_BODY_JOINTS]
    q0 = np.asarray(problem.q_init, dtype=float)
    spent = first.compute_time_s
    for k in range(1, params.restarts + 1):
        q = q0.copy()
        q[upper] = np.clip(q[upper] + np.random.default_rng(k).normal(0.0, params.restart_noise_rad, len(upper)),
                           full.lowerPositionLimit[upper], full.upperPositionLimit[upper])
        retry = once(replace(problem, q_init=q), params)
        spent += retry.compute_time_s
        if retry.feasible:
            return replace(retry, compute_time_s=spent)
    return replace(first, compute_time_s=spent)


def solve_reach(problem: ReachProblem, params: IkParams | None = None) -> IkResult:
    """Whole-body IK for one hand pose from the robot state `problem.q_init`; never raises for bad input."""
    return _with_restarts(problem, params or IkParams(), _solve_reach_once)


def _solve_reach_once(problem: ReachProblem, params: IkParams) -> IkResult:
    s = solver()
    started = time.perf_counter()
    try:
        hand, q_full = _prepare(s.ik, problem.arm, problem.frame, problem.q_init)
        target = _check_target(problem.target, "target")
        env = _environment(s, problem.obstacles)
        held = _held_items(s, getattr(problem, "held", ()), env, getattr(problem, "held_obstacles", ()))
    except _Answer as answer:
        try:
            fallback = _check_q(s.ik, problem.q_init)
        except _Answer:
            fallback = np.full(s.ik.full.nq, np.nan)  # no valid configuration to give back
        return _result(s, fallback, None, answer.reason, answer.message, started, fallback)
    q_red = _clip_to_limits(s.ik, s.ik.reduce(q_full))
    cons = _keep_other_hand(s, problem.arm, _constraints(s, q_red, params), params)
    if held:
        held.skip_touching(s.data, params.margin_m)
    return _solve_one(
        s, q_red, q_full, hand, problem.arm, target, cons, params, started + params.time_limit_s, started, env, held
    )


def solve_trajectory(problem: TrajectoryProblem, params: IkParams | None = None) -> TrajectoryResult:
    """IK for N_traj = params.n_traj waypoints along `problem.path`, each warm-started from the last."""
    return _with_restarts(problem, params or IkParams(), _solve_trajectory_once)


def _solve_trajectory_once(problem: TrajectoryProblem, params: IkParams) -> TrajectoryResult:
    s = solver()
    started = time.perf_counter()
    empty = np.zeros((0, 4, 4))
    try:
        hand, q_full = _prepare(s.ik, problem.arm, problem.frame, problem.q_init)
        env = _environment(s, problem.obstacles)
        held = _held_items(s, getattr(problem, "held", ()), env, getattr(problem, "held_obstacles", ()))
        try:
            targets = sample_path(problem.path, params.n_traj)
        except (IkInputError, AttributeError, TypeError, ValueError) as err:
            raise _Answer(Infeasibility.INVALID_INPUT, f"path could not be sampled: {err}") from err
        for k, t in enumerate(targets):
            _check_target(t, f"waypoint {k}")
    except _Answer as answer:
        return TrajectoryResult(
            feasible=False, reason=answer.reason, message=answer.message, targets=empty,
            waypoints=(), q_trajectory=np.zeros((0, s.ik.full.nq)),
            compute_time_s=time.perf_counter() - started,
        )
    q_red = _clip_to_limits(s.ik, s.ik.reduce(q_full))
    cons = _keep_other_hand(s, problem.arm, _constraints(s, q_red, params), params)
    if held:
        held.skip_touching(s.data, params.margin_m)
    deadline = started + params.time_limit_s
    results: list[IkResult] = []
    clearances: list[float] = []
    reason: Infeasibility | None = None
    message = ""
    for k, target in enumerate(targets):
        t0 = time.perf_counter()
        res = _solve_one(s, q_red, q_full, hand, problem.arm, target, cons, params, deadline, t0, env, held)
        results.append(res)
        if not res.feasible:
            reason, message = res.reason, f"waypoint {k} of {len(targets)}: {res.message}"
            break
        q_next = s.ik.reduce(res.q)
        if params.segment_checks > 0:
            clearance, kind = _segment_clearance(s, q_red, q_next, params, env, held)
            clearances.append(clearance)
            if clearance < 0.0:
                reason = kind
                message = (
                    f"the joint-space motion into waypoint {k} of {len(targets)} passes "
                    f"{-clearance * 1e3:.1f} mm into {'an obstacle' if kind is Infeasibility.OBSTACLE_COLLISION else 'the body'}"
                )
                break
        q_red = q_next
    return TrajectoryResult(
        feasible=reason is None,
        reason=reason,
        message=message,
        targets=np.array([t.homogeneous for t in targets]),
        waypoints=tuple(results),
        q_trajectory=np.array([r.q for r in results if r.feasible]).reshape(-1, s.ik.full.nq),
        compute_time_s=time.perf_counter() - started,
        segment_clearance_m=tuple(clearances),
    )


def _segment_clearance(
    s: WholeBodySolver, q_a: np.ndarray, q_b: np.ndarray, params: IkParams, env: Environment | None,
    held: HeldItems | None = None,
) -> tuple[float, Infeasibility]:
    """Smallest distance (considered pairs, obstacles, held items) at `segment_checks` configurations
    interpolated in joint space strictly between two waypoints [m], and which kind it was."""
    best, kind = math.inf, Infeasibility.SELF_COLLISION
    m = params.segment_checks
    for i in range(1, m + 1):
        q = pin.interpolate(s.model, q_a, q_b, i / (m + 1))
        distances = s.update(q, with_distances=True, placements=bool(env) or bool(held))
        if distances.size and float(distances.min()) < best:
            best, kind = float(distances.min()), Infeasibility.SELF_COLLISION
        if env:
            _, d_env, _ = env.hits(s.gdata.oMg, params.influence_m)
            if d_env < best:
                best, kind = d_env, Infeasibility.OBSTACLE_COLLISION
        if held:
            _, d_held, _ = held.hits(s.data, s.gdata, params.influence_m)
            if d_held < best:
                best, kind = d_held, Infeasibility.SELF_COLLISION
    return best, kind


def frame_pose(q_full: np.ndarray, arm: str, frame: str = "tool") -> pin.SE3:
    """Forward kinematics: world pose of an arm's frame at a full configuration [m, rad]."""
    s = solver()
    try:
        fid = _resolve_frame(s.ik, arm, frame)
    except _Answer as answer:
        raise IkInputError(answer.message) from None
    q = s.ik.reduce(np.asarray(q_full, dtype=float))
    pin.framesForwardKinematics(s.model, s.data, q)
    return s.data.oMf[fid].copy()


def actuated_positions(q_full: np.ndarray) -> np.ndarray:
    """Joint positions in `talos.ACTUATED_JOINTS` order, taken from a full configuration [rad]."""
    robot = load_ik_model().full
    q = np.asarray(q_full, dtype=float)
    if q.shape != (robot.nq,):
        raise IkInputError(f"configuration must have shape ({robot.nq},), got {q.shape}")
    return np.array([q[robot.joints[robot.getJointId(n)].idx_q] for n in talos.ACTUATED_JOINTS])
