"""Whole-body damped-least-squares Newton-Raphson IK with feet, CoM, hand, joint limits and self-collision.

One iteration at configuration q (reduced model, nv = 34):
1. level 1 (hard): both soles at their initial poses (12 rows), CoM ground position at its
   target (2 rows), plus the self-collision velocity dampers that the trial step would violate
   (Faverjon-Tournassoud style: d' >= -xi (d - d_s) for every considered pair closer than the
   influence distance, after Sugiura et al. [131][132] who treat near pairs as extra tasks);
2. level 2: the hand pose (6 rows, log6 error), damped least squares with the Sugihara
   Levenberg-Marquardt damping E + w (E = LM_FACTOR |e|^2), in the null space of level 1;
3. level 3: a small pull to the initial posture in the null space of levels 1 and 2.
The CoM is either held at its initial ground position (com_mode "hold", the thesis's test motion)
or kept inside the support polygon shrunk by com_margin (com_mode "interval", default: a task
interval after Gienger et al. [129], whose edges enter level 1 as inequalities like the dampers).
All levels are solved in a weighted-least-norm metric: a fixed group weight (legs and floating
base `leg_weight`, torso `torso_weight`, arms 1, so the arm does the reaching and the legs only
what balance needs) times the Chan & Dubey joint-limit weights ([130]); the step is scaled to `max_step_rad`, integrated on the configuration manifold and
clipped to the joint limits. Dampers enter level 1 by a small active set: solve, add the rows the
step would violate, solve again (at most ACTIVE_SET_ROUNDS times).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace

import numpy as np
import pinocchio as pin

from domain.ik.environment import Environment, ObstacleHit
from domain.ik.held import HeldHit, HeldItems
from domain.ik.ik_model import IkModel
from domain.ik.joint_limits import limit_gradient, wln_weights
from domain.ik.params import IkParams
from domain.ik.support_polygon import SupportPolygon
from domain.ik.tasks import frame_error, frame_task_jacobian

ACTIVE_SET_ROUNDS = 4
COM_INFLUENCE_M = 0.03
"""Support-polygon edges closer than com_margin + this to the CoM enter the active set [m]."""
BASE_INFLUENCE_M = 0.02
OBSTACLE_KEY = 10_000
"""Active-set keys from here on are robot-obstacle pairs (below: self-collision pairs)."""
HELD_KEY = 20_000
"""Active-set keys from here on are held-item pairs."""
"""The pelvis bound enters the active set when the base is within this of it [m]."""
LM_FACTOR = 0.02
"""Sugihara damping E = LM_FACTOR |e|^2 (thesis-era LM uses 1/2; measured: 0.02 converges in fewer iterations) [-]."""
DAMPER_BUFFER_M = 0.002
"""The dampers keep pairs this much above the margin, so that linearisation error stays safe [m]."""
STALL_ITERATIONS = 10
"""Stop early when the best hand residual has not improved by 1 % for this many iterations [-]."""


@dataclass(frozen=True)
class Constraints:
    """What stays fixed while the hand moves: sole poses, CoM ground target and support polygon."""

    sole_frames: tuple[int, int]
    sole_targets: tuple[pin.SE3, pin.SE3]
    com_target_xy: np.ndarray
    polygon: SupportPolygon
    q_reference: np.ndarray
    base_rotation: np.ndarray = field(default_factory=lambda: np.eye(3))
    """The pelvis's world orientation at the start (held when IkParams.upright_base)."""
    com_height_m: float = 0.0
    """The CoM's height at the start [m] (held when IkParams.upright_base)."""
    kept: tuple[tuple[int, pin.SE3], ...] = ()
    """Frames kept at their world pose like the soles (the other hand, holding an item still)."""


@dataclass(frozen=True)
class Evaluation:
    """Residuals of one configuration (reduced model)."""

    position_error_m: float
    rotation_error_rad: float
    feet_error_m: float
    com_margin_m: float
    min_distance_m: float
    closest_pair: int
    obstacle_distance_m: float = math.inf
    closest_obstacle: tuple[str, str] = ("", "")
    held_distance_m: float = math.inf
    closest_held: tuple[str, str] = ("", "")
    kept_error_m: float = 0.0


@dataclass(frozen=True)
class SolveOutcome:
    """Raw outcome of `solve_pose`: best reduced configuration and how it was reached."""

    q: np.ndarray
    evaluation: Evaluation
    iterations: int
    converged: bool
    timed_out: bool
    blocked_by_collision: bool
    acceptable: bool
    balance_bound: bool = False
    base_bound: bool = False
    obstacle_blocked: bool = False
    held_blocked: bool = False


_GJK_GUESS = np.array([1.0, 0.0, 0.0])
_SUPPORT_GUESS = np.zeros(2, dtype=np.int32)
EXACT_DAMPING = 1e-10
"""Regularisation of the hard levels' pseudo-inverse (keeps it defined when rows are dependent)."""


def _norm(v: np.ndarray) -> float:
    return math.sqrt(float(v @ v))


def _damped_pinv(a: np.ndarray, damping2: float) -> np.ndarray:
    """A^T (A A^T + damping2 I)^-1."""
    gram = a @ a.T
    gram.flat[:: gram.shape[0] + 1] += damping2
    return np.linalg.solve(gram, a).T


class WholeBodySolver:
    """Holds the reduced model's data buffers; one instance per thread (not thread-safe)."""

    def __init__(self, ik_model: IkModel) -> None:
        self.ik = ik_model
        self.model = ik_model.model
        self.data = self.model.createData()
        self.gdata = pin.GeometryData(ik_model.collision)
        self._active_pairs = -1
        # pairs with a forearm or hand body: when one of these blocks, the target is behind/in the body
        distal = ("arm_left_4", "arm_left_5", "arm_left_6", "arm_left_7", "wrist_", "gripper_")
        distal += tuple(d.replace("left", "right") for d in distal[:4])
        self._distal = [any(n.startswith(distal) for n in names) for names in ik_model.pair_names]
        self._jcom = np.zeros((3, self.model.nv))
        self._jcache = {}
        self._pair_joints = [
            (
                ik_model.collision.geometryObjects[a].parentJoint,
                ik_model.collision.geometryObjects[b].parentJoint,
            )
            for a, b in ik_model.pairs
        ]
        nv = self.model.nv
        self._joint_v = np.arange(6, nv)
        self._joint_q = np.arange(7, self.model.nq)
        self._lower = ik_model.q_lower[self._joint_q]
        self._groups: dict[str, np.ndarray] = {"base": np.arange(6)}
        for group in ("leg", "torso"):
            self._groups[group] = np.array(
                [
                    self.model.joints[j].idx_v
                    for j in range(2, self.model.njoints)
                    if self.model.names[j].startswith(f"{group}_")
                ],
                dtype=int,
            )
        self._weights_for: tuple[float, float] | None = None
        self._weights = np.ones(nv)
        self._upper = ik_model.q_upper[self._joint_q]
        self._base_rotation_rows = np.zeros((3, nv))
        self._base_rotation_rows[:, 3:6] = np.eye(3)

    def _group_weights(self, params: IkParams) -> np.ndarray:
        """Joint-space metric: legs (and the floating base they carry) and torso cost more than arms."""
        key = (params.leg_weight, params.torso_weight)
        if key != self._weights_for:
            w = np.ones(self.model.nv)
            w[self._groups["base"]] = params.leg_weight
            w[self._groups["leg"]] = params.leg_weight
            w[self._groups["torso"]] = params.torso_weight
            self._weights, self._weights_for = w, key
        return self._weights

    # ------------------------------------------------------------------ kinematics
    def set_pairs(self, n: int) -> int:
        """Activate the first n ranked pairs (clamped to the available count); returns n used."""
        n = max(0, min(n, self.ik.n_pairs))
        if n != self._active_pairs:
            self.gdata.deactivateAllCollisionPairs()
            for k in range(n):
                self.gdata.activateCollisionPair(k)
            self._active_pairs = n
        return n

    def reset_distance_guesses(self, n: int) -> None:
        """Reset coal's warm-start guesses of the first n pairs, so that a solve does not depend on
        earlier calls (GJK warm starts halve the distance cost, but make results history-dependent)."""
        requests = self.gdata.distanceRequests
        for k in range(n):
            request = requests[k]
            request.cached_gjk_guess = _GJK_GUESS
            request.cached_support_func_guess = _SUPPORT_GUESS

    def update(self, q: np.ndarray, with_distances: bool, placements: bool = False) -> np.ndarray:
        """Kinematics, Jacobians and (optionally) the distances of the active pairs at q.

        placements: also update the hull placements (needed for obstacle distances).
        """
        pin.computeJointJacobians(self.model, self.data, q)
        pin.updateFramePlacements(self.model, self.data)
        self._jcache: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        self._jcom = pin.jacobianCenterOfMass(self.model, self.data, True)
        if placements or (with_distances and self._active_pairs > 0):
            pin.updateGeometryPlacements(self.model, self.data, self.ik.collision, self.gdata)
        if with_distances and self._active_pairs > 0:
            pin.computeDistances(self.ik.collision, self.gdata)
            results = self.gdata.distanceResults
            return np.array([results[k].min_distance for k in range(self._active_pairs)])
        return np.zeros(0)

    def _joint_jacobian(self, joint: int) -> tuple[np.ndarray, np.ndarray]:
        cached = self._jcache.get(joint)
        if cached is None:
            j = pin.getJointJacobian(self.model, self.data, joint, pin.LOCAL_WORLD_ALIGNED)
            cached = (j, self.data.oMi[joint].translation.copy())
            self._jcache[joint] = cached
        return cached

    def point_row(self, joint: int, point: np.ndarray, normal: np.ndarray) -> np.ndarray:
        """Row n . v_point (nv,) for a point attached to `joint` (0: the world, a zero row)."""
        row = np.zeros(self.model.nv)
        if joint == 0:
            return row
        jac, origin = self._joint_jacobian(joint)
        r = point - origin
        r_x_n = np.array(
            [r[1] * normal[2] - r[2] * normal[1], r[2] * normal[0] - r[0] * normal[2], r[0] * normal[1] - r[1] * normal[0]]
        )
        return normal @ jac[:3] + r_x_n @ jac[3:]

    def distance_row(self, k: int) -> np.ndarray:
        """Jacobian row of pair k's distance at the last `update` (distances on).

        d' = n . (v_p2 - v_p1), with v_p = J_v - [p - o]x J_w for a point p of a body whose joint
        origin is o (see `tasks.distance_jacobian`, against which this cached form is tested).
        """
        res = self.gdata.distanceResults[k]
        j1, j2 = self._pair_joints[k]
        n = res.normal
        row = np.zeros(self.model.nv)
        for joint, point, sign in ((j2, res.getNearestPoint2(), 1.0), (j1, res.getNearestPoint1(), -1.0)):
            if joint == 0:
                continue
            jac, origin = self._joint_jacobian(joint)
            # n . (J_v - [r]x J_w) = n . J_v + (r x n) . J_w   since n.(w x r) = w.(r x n)
            r = point - origin
            r_x_n = np.array(
                [r[1] * n[2] - r[2] * n[1], r[2] * n[0] - r[0] * n[2], r[0] * n[1] - r[1] * n[0]]
            )
            row += sign * (n @ jac[:3] + r_x_n @ jac[3:])
        return row

    def evaluate(
        self, q: np.ndarray, hand: int, target: pin.SE3, cons: Constraints, distances: np.ndarray
    ) -> Evaluation:
        """Residuals at q; assumes `update(q, ...)` was just called and gave `distances`."""
        m = self.data.oMf[hand]
        pos = _norm(target.translation - m.translation)
        rot = _norm(pin.log3(m.rotation.T @ target.rotation))
        feet = 0.0
        for fid, sole in zip(cons.sole_frames, cons.sole_targets, strict=True):
            s = self.data.oMf[fid]
            feet = max(
                feet,
                _norm(s.translation - sole.translation),
                _norm(pin.log3(s.rotation.T @ sole.rotation)),
            )
        margin = cons.polygon.signed_distance(self.data.com[0][:2])
        kept = 0.0
        for fid, pose in cons.kept:
            f = self.data.oMf[fid]
            kept = max(kept, _norm(f.translation - pose.translation), 0.1 * _norm(pin.log3(f.rotation.T @ pose.rotation)))
        if distances.size:
            k = int(np.argmin(distances))
            return Evaluation(pos, rot, feet, margin, float(distances[k]), k, kept_error_m=kept)
        return Evaluation(pos, rot, feet, margin, math.inf, -1, kept_error_m=kept)

    # ------------------------------------------------------------------ solve
    def solve_pose(
        self,
        q0: np.ndarray,
        hand: int,
        target: pin.SE3,
        cons: Constraints,
        params: IkParams,
        deadline: float,
        frozen_v: np.ndarray | None = None,
        env: Environment | None = None,
        held: HeldItems | None = None,
    ) -> SolveOutcome:
        """Iterate from reduced configuration q0 towards `target` for frame `hand`.

        frozen_v: velocity indices that must not move (e.g. the other arm's joints).
        held: items in the hands, kept clear of the body and of each other like link pairs.
        """
        model = self.model
        nv = model.nv
        self.reset_distance_guesses(self.set_pairs(params.n_collision))
        safe = params.margin_m + DAMPER_BUFFER_M
        q = q0.copy()
        prev_grad: np.ndarray | None = None
        best: tuple[float, np.ndarray, Evaluation] | None = None
        stall = 0
        blocked = False
        balance_bound = False
        base_bound = False
        obstacle_blocked = False
        held_blocked = False
        timed_out = False
        converged = False
        iterations = 0
        identity = np.eye(nv)
        while True:
            distances = self.update(q, with_distances=True, placements=bool(env) or bool(held))
            ev = self.evaluate(q, hand, target, cons, distances)
            hits: list[ObstacleHit] = []
            held_hits: list[HeldHit] = []
            if env:
                hits, env_min, env_names = env.hits(self.gdata.oMg, params.influence_m)
                ev = replace(ev, obstacle_distance_m=env_min, closest_obstacle=env_names)
            if held:
                held_hits, held_min, held_names = held.hits(self.data, self.gdata, params.influence_m)
                ev = replace(ev, held_distance_m=held_min, closest_held=held_names)
            score = ev.position_error_m + 0.1 * ev.rotation_error_rad
            ok_constraints = (
                ev.feet_error_m <= params.feet_tolerance_m
                and ev.com_margin_m >= params.com_margin_m - 1e-3
                and ev.min_distance_m >= params.margin_m
                and ev.obstacle_distance_m >= params.margin_m
                and ev.held_distance_m >= params.margin_m
                and ev.kept_error_m <= params.accept_position_m
            )
            improved = best is None or score < 0.99 * best[0]
            if ok_constraints and (best is None or score < best[0]):
                best = (score, q.copy(), ev)
            if (
                ok_constraints
                and ev.position_error_m <= params.position_tolerance_m
                and ev.rotation_error_rad <= params.rotation_tolerance_rad
            ):
                converged = True
                break
            if iterations >= params.n_max:
                break
            if time.perf_counter() > deadline:
                timed_out = True
                break
            stall = 0 if improved else stall + 1
            if stall >= STALL_ITERATIONS:
                break
            iterations += 1

            # weights (Chan-Dubey WLN) as a change of variables dq = S x
            grad = limit_gradient(q[self._joint_q], self._lower, self._upper)
            w = self._group_weights(params).copy()
            w[self._joint_v] *= wln_weights(grad, prev_grad)
            prev_grad = grad
            s = 1.0 / np.sqrt(w)
            if frozen_v is not None:
                s[frozen_v] = 0.0

            # level 1: feet + CoM
            rows, rhs = [], []
            for fid, sole in (*zip(cons.sole_frames, cons.sole_targets, strict=True), *cons.kept):
                e, mt = frame_error(self.data, fid, sole)
                rows.append(frame_task_jacobian(model, self.data, fid, mt))
                rhs.append(e)
            if params.com_mode == "hold":
                rows.append(self._jcom[:2])
                rhs.append(cons.com_target_xy - self.data.com[0][:2])
            if params.upright_base:
                # the free flyer's angular velocity is in the pelvis frame: R_next = R exp(w)
                rows.append(self._base_rotation_rows)
                rhs.append(pin.log3(self.data.oMi[1].rotation.T @ cons.base_rotation))
                # and the CoM's height, which such a controller regulates (a raised arm lowers the pelvis)
                rows.append(self._jcom[2:3])
                rhs.append(np.array([cons.com_height_m - self.data.com[0][2]]))
            a1 = np.vstack(rows)
            b1 = np.concatenate(rhs)

            # hand task
            e2, mt2 = frame_error(self.data, hand, target)
            a2 = frame_task_jacobian(model, self.data, hand, mt2)
            lm = LM_FACTOR * float(e2 @ e2) + params.damping

            # posture (joints only)
            dq_post = np.zeros(nv)
            dq_post[self._joint_v] = params.posture_gain * (
                cons.q_reference[self._joint_q] - q[self._joint_q]
            )

            near = np.flatnonzero(distances < params.influence_m)
            near_rows = {int(k): self.distance_row(int(k)) for k in near}
            near_rhs = {int(k): -params.damper_gain * (distances[k] - safe) for k in near}
            active: list[int] = [k for k in near_rhs if distances[k] < safe]
            joints_of = self.ik.collision.geometryObjects
            for i, hit in enumerate(hits):
                # static obstacle: d' = -n . v_robot_point (coal's normal points from robot to box)
                key = OBSTACLE_KEY + i
                near_rows[key] = -self.point_row(joints_of[hit.geometry].parentJoint, hit.robot_point, hit.normal)
                near_rhs[key] = -params.damper_gain * (hit.distance_m - safe)
                if hit.distance_m < safe:
                    active.append(key)
            for i, pair in enumerate(held_hits):
                # a held item and a body that may move too: d' = n . (v_p2 - v_p1); entered only when
                # the step would violate it (as an equality it held a cup 12 mm over the table: no lift)
                key = HELD_KEY + i
                near_rows[key] = self.point_row(pair.joint2, pair.point2, pair.normal) - self.point_row(
                    pair.joint1, pair.point1, pair.normal)
                near_rhs[key] = -params.damper_gain * (pair.distance_m - safe)
            if params.max_base_shift_m is not None:
                # pelvis task interval: the base may move at most max_base_shift_m in x and y
                rot = self.data.oMi[1].rotation
                shift = q[:2] - cons.q_reference[:2]
                for axis in (0, 1):
                    for sign in (1.0, -1.0):
                        slack = params.max_base_shift_m - sign * float(shift[axis])
                        if slack < BASE_INFLUENCE_M:
                            key = -100 - 2 * axis - (0 if sign > 0 else 1)
                            row = np.zeros(nv)
                            row[:3] = -sign * rot[axis]
                            near_rows[key] = row
                            near_rhs[key] = -slack
                            if slack < 0:
                                active.append(key)
            if params.com_mode == "interval":
                # task interval (Gienger et al. [129]): the CoM may move freely inside the support
                # polygon shrunk by com_margin; edges it comes near become inequality rows
                edge_d = cons.polygon.edge_distances(self.data.com[0][:2])
                jc = self._jcom[:2]
                for e in np.flatnonzero(edge_d < params.com_margin_m + COM_INFLUENCE_M):
                    key = -1 - int(e)
                    near_rows[key] = cons.polygon.inward_normals[e] @ jc
                    near_rhs[key] = params.com_margin_m - float(edge_d[e])
                    if edge_d[e] < params.com_margin_m:
                        active.append(key)
            dq = np.zeros(nv)
            for _round in range(ACTIVE_SET_ROUNDS + 1):
                if active:
                    a1x = np.vstack([a1] + [near_rows[k] for k in active]) * s
                    b1x = np.concatenate([b1, [near_rhs[k] for k in active]])
                else:
                    a1x, b1x = a1 * s, b1
                p1 = _damped_pinv(a1x, EXACT_DAMPING)
                x = p1 @ b1x
                n1 = identity - p1 @ a1x
                a2s = a2 * s
                a2n = a2s @ n1
                # hand in the null space of level 1, regularised towards the posture step: as the
                # damping vanishes near convergence this is the posture task in the hand's null space
                post = n1 @ (dq_post * s)
                x = x + post + n1 @ (_damped_pinv(a2n, lm) @ (e2 - a2s @ x - a2n @ post))
                dq = s * x
                violated = [
                    k
                    for k in near_rows
                    if k not in active and near_rows[k] @ dq < near_rhs[k] - 1e-9
                ]
                if not violated:
                    break
                active.extend(violated)
            blocked = any(0 <= k < OBSTACLE_KEY and self._distal[k] for k in active)
            obstacle_blocked = any(OBSTACLE_KEY <= k < HELD_KEY for k in active)
            held_blocked = any(k >= HELD_KEY for k in active)
            balance_bound = any(-100 < k < 0 for k in active)
            base_bound = any(k <= -100 for k in active)
            peak = float(np.abs(dq).max())
            if peak > params.max_step_rad:
                dq *= params.max_step_rad / peak
            q = pin.integrate(model, q, dq)
            q[self._joint_q] = np.clip(q[self._joint_q], self._lower, self._upper)

        if best is None:  # no iterate met the constraints: give the last one (ev is of this q)
            best = (math.inf, q.copy(), ev)
        return SolveOutcome(
            q=best[1],
            evaluation=best[2],
            iterations=iterations,
            converged=converged,
            timed_out=timed_out,
            blocked_by_collision=blocked,
            acceptable=best[0] < math.inf,
            balance_bound=balance_bound,
            base_bound=base_bound,
            obstacle_blocked=obstacle_blocked,
            held_blocked=held_blocked,
        )
