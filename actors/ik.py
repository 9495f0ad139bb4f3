"""The IK actor: plans arm motions for the latest robot state (whole-body IK with self-collision
avoidance, `domain.ik`) and answers with a timed joint trajectory and its predicted quality
(q_M of its parameters, eq. 7.1) and duration, on rpc/ik/plan.

Kinds: "reach" (the hand's tool frame to `target`), "approach" (straight in to `target` along the
tool's approach axis from a pre-grasp 10 cm back), "pour" (lift the held object by `lift_m` and tilt it
by `tilt_rad` about `tilt_axis` around the pivot point `target.position`). Parameters N_collision, N_traj and
speed change at run time on param/ik; a request may override them for itself.

The IK plans the motion the walking controller will make of it: that controller keeps the CoM
(ground position and height) where it is and the pelvis upright, balancing with its legs, so the
IK does too (`com_mode` "hold", `upright_base`); with the IK's free whole-body balance (CoM anywhere
in the support polygon, pelvis free to roll and turn) hands landed 18-40 mm off in the sim, with
these 4-7 mm. Items the hands hold (`ArmMotionRequest.held`) are collision bodies of the IK;
obstacles (`ArmMotionRequest.obstacles`) are kept off every link and held item, or with
`obstacles_for` "held" off the held items only.
"""

from __future__ import annotations

import math
from typing import Any, ClassVar

import numpy as np
import pinocchio as pin

from actors.base import Actor
from actors.runner import main_for
from bus import keys as K
from bus.session import wall_stamp
from domain.errors import DomainError
from domain.ik import (
    BoxObstacle,
    HeldItem,
    IkInputError,
    IkParams,
    frame_pose,
    load_ik_model,
)
from domain.ik.requests import KINDS, motion_problem
from domain.messages import (
    ArmMotionPlan,
    ArmMotionRequest,
    BoxShape,
    ErrorReply,
    HeldItemShape,
    JointState,
    PoseStamped,
)
from domain.motion_quality.motion_plan import plan_motion
from domain.perception.clouds import pose_matrix
from domain.robot.kinematics import configuration
from domain.robot.model import load_talos

PLAN_SERVICE = K.RPC.format(service="ik/plan")
OVERRIDES = ("n_collision", "n_traj", "n_max", "margin_m", "time_limit_s", "torso_weight", "move_torso",
             "hold_other_hand", "com_mode",
             "upright_base", "max_base_shift_m", "accept_position_m", "accept_rotation_rad", "restarts")
"""IkParams fields a request may set for itself (docs/ik.md)."""
OBSTACLES_FOR = ("all", "held")
"""What a request's obstacles are kept off (its `obstacles_for` parameter): every robot link and
held item ("all", the default), or the held items only ("held": a hand may reach down to a table
a held cup must not be set down on)."""


class IkActor(Actor):
    """Serves ArmMotionRequest → ArmMotionPlan from the latest joint state and odometry."""

    DEFAULT_PARAMS: ClassVar[dict[str, Any]] = {"n_collision": 30, "n_traj": 10, "speed": 0.5, "com_mode": "hold",
                                                "upright_base": True, "max_base_shift_m": 0.06, "restarts": 2}

    async def setup(self) -> None:
        self.robot = await self.run_blocking(load_talos)
        await self.run_blocking(load_ik_model)  # build hulls and pair ranking before serving
        self.joints: JointState | None = None
        self.base: PoseStamped | None = None
        self.subscribe(K.SENSOR_JOINT_STATE, JointState, self._on_joints, latest_only=True)
        self.subscribe(K.ODOMETRY, PoseStamped, self._on_base, latest_only=True)
        self.serve(PLAN_SERVICE, ArmMotionRequest, self._plan)

    def on_params(self, values: dict[str, Any]) -> dict[str, str]:
        rejected = {}
        try:
            self._ik_params(values)
        except DomainError as exc:
            return {k: str(exc) for k in values}
        if "speed" in values and not 0.1 <= float(values["speed"]) <= 1.0:
            rejected["speed"] = f"speed must be a fraction of the maximum in [0.1, 1], got {values['speed']}"
            values = {k: v for k, v in values.items() if k != "speed"}
        return {**rejected, **super().on_params(values)}

    def _on_joints(self, joints: JointState) -> None:
        self.joints = joints

    def _on_base(self, base: PoseStamped) -> None:
        self.base = base

    def _ik_params(self, overrides: dict[str, Any]) -> IkParams:
        values = {k: self.params[k] for k in ("n_collision", "n_traj", "com_mode", "upright_base", "max_base_shift_m",
                                              "restarts")}
        values.update({k: v for k, v in overrides.items() if k in OVERRIDES})
        try:
            return IkParams(**values)
        except TypeError as exc:
            raise IkInputError(f"bad IK parameter: {exc}") from None

    async def _plan(self, request: ArmMotionRequest) -> ArmMotionPlan | ErrorReply:
        def bad(message: str) -> ErrorReply:
            return ErrorReply(stamp=wall_stamp(), code="bad_request", message=message, service=PLAN_SERVICE)

        if request.kind not in KINDS:
            return bad(f"unknown motion kind {request.kind!r}; kinds: {', '.join(KINDS)}")
        if request.frame != "world":
            return bad(f"targets must be given in the world frame, got frame {request.frame!r}")
        if self.joints is None or self.base is None:
            return self._infeasible("no robot state yet (joint state and odometry)")
        try:
            params = self._ik_params(dict(request.params))
        except DomainError as exc:
            return bad(str(exc))
        speed = float(request.params.get("speed", self.params["speed"]))
        if not 0.1 <= speed <= 1.0:
            return bad(f"speed must be a fraction of the maximum in [0.1, 1], got {speed}")
        obstacles_for = request.params.get("obstacles_for", "all")
        if obstacles_for not in OBSTACLES_FOR:
            return bad(f"obstacles_for must be one of {', '.join(OBSTACLES_FOR)}, got {obstacles_for!r}")
        try:
            held = tuple(_held_item(h) for h in request.held)
            obstacles = tuple(_obstacle(b) for b in request.obstacles)
        except DomainError as exc:
            return bad(str(exc))
        q_init = configuration(self.robot, self.joints.names, self.joints.position, self.base.pose.position,
                               self.base.pose.orientation)
        target = pin.SE3(pose_matrix(request.target.position, request.target.orientation))
        plan = await self.run_blocking(self._solve, request, q_init, target, params, speed, held, obstacles,
                                       obstacles_for == "held")
        if isinstance(plan, str):
            return self._infeasible(plan)
        self.counters["plans_feasible" if plan.feasible else "plans_infeasible"] += 1
        ik = plan.ik
        if not plan.feasible:  # what was asked, for the operator (and the logs of a failed task)
            last = ik.waypoints[-1] if hasattr(ik, "waypoints") and ik.waypoints else ik
            self.log.info("plan_infeasible", kind=request.kind, arm=request.arm, reason=plan.message,
                          target=[round(float(v), 3) for v in request.target.position],
                          hand=[round(float(v), 3) for v in frame_pose(q_init, request.arm).translation],
                          held=[h.name for h in held], obstacles=[o.name for o in obstacles],
                          overrides={k: v for k, v in request.params.items() if k in OVERRIDES},
                          closest_pair=list(getattr(last, "closest_pair", ())),
                          closest_held=list(getattr(last, "closest_held", ())),
                          closest_obstacle=list(getattr(last, "closest_obstacle", ())),
                          # enough to solve the same problem again offline
                          q_init=[round(float(v), 5) for v in q_init],
                          target_orientation=[round(float(v), 5) for v in request.target.orientation],
                          held_in_tool={h.name: [h.arm, *(round(float(v), 5) for v in (*h.in_tool.position, *h.in_tool.orientation))]
                                        for h in request.held},
                          params=dict(request.params))
        return ArmMotionPlan(
            stamp=wall_stamp(), feasible=plan.feasible, reason=(str(plan.reason.value) if plan.reason else "") +
            (f": {plan.message}" if plan.message else ""),
            names=plan.joints, times_s=plan.times_s, positions=plan.positions,
            residual_m=_finite(getattr(ik, "position_error_m", math.nan)),
            residual_rad=_finite(getattr(ik, "rotation_error_rad", math.nan)),
            min_distance_m=_finite(getattr(ik, "min_distance_m", math.nan)),
            iterations=int(getattr(ik, "iterations", 0) or 0), compute_time_s=plan.compute_time_s,
            quality=plan.q_m, duration_s=plan.duration_s)

    def _solve(self, request: ArmMotionRequest, q_init: np.ndarray, target: pin.SE3, params: IkParams,
               speed: float, held: tuple[HeldItem, ...] = (),
               obstacles: tuple[BoxObstacle, ...] = (), held_only: bool = False):  # type: ignore[no-untyped-def]
        try:
            problem = motion_problem(request.kind, request.arm, target, q_init, held, () if held_only else obstacles,
                                     tilt_axis=request.params.get("tilt_axis"),
                                     lift_m=float(request.params.get("lift_m", 0.05)),
                                     tilt_rad=float(request.params.get("tilt_rad", 1.2)),
                                     held_obstacles=obstacles if held_only else ())
            return plan_motion(problem, params, speed)
        except DomainError as exc:
            return str(exc)

    def _infeasible(self, reason: str) -> ArmMotionPlan:
        self.counters["plans_infeasible"] += 1
        return ArmMotionPlan(stamp=wall_stamp(), feasible=False, reason=reason, names=(), times_s=np.zeros(0),
                             positions=np.zeros((0, 0)), residual_m=0.0, residual_rad=0.0, min_distance_m=0.0,
                             iterations=0, compute_time_s=0.0)


def _held_item(shape: HeldItemShape) -> HeldItem:
    """The IK's held item of a request's shape (raises IkInputError when it is malformed)."""
    return HeldItem(shape.arm, float(shape.radius_m), float(shape.half_height_m),
                    pin.SE3(pose_matrix(shape.in_tool.position, shape.in_tool.orientation)), shape.name)


def _obstacle(shape: BoxShape) -> BoxObstacle:
    """The IK's box obstacle of a request's shape (raises IkInputError when it is malformed)."""
    return BoxObstacle(pin.SE3(pose_matrix(shape.pose.position, shape.pose.orientation)),
                       tuple(float(v) for v in shape.half_extents), shape.name)  # type: ignore[arg-type]


def _finite(value: object) -> float:
    try:
        v = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return 0.0
    return v if math.isfinite(v) else 0.0


if __name__ == "__main__":
    main_for(IkActor)
