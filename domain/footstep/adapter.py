"""Conversion between the bus messages (FootstepPlanRequest, FootstepPlan) and the planner's values.

Messages carry poses in the world/odometry frame; the planner works in the frame of its cloud. The
transform `world_to_cloud` [4x4] maps world coordinates into the cloud frame (identity: same frame);
its yaw is applied to headings, and step poses are mapped back to the world with its inverse.
"""

from __future__ import annotations

import math

import numpy as np

from domain.footstep.errors import InvalidRequest
from domain.footstep.params import PlannerParams
from domain.footstep.request import PlanRequest, PlanResult, Pose2D
from domain.messages import FootstepPlan, FootstepPlanRequest, StepTarget
from domain.messages.stamp import Stamp


def _rigid(t: np.ndarray | None) -> np.ndarray:
    if t is None:
        return np.eye(4)
    t = np.asarray(t, dtype=float)
    if t.shape != (4, 4) or not np.isfinite(t).all() or not np.allclose(t[:3, :3] @ t[:3, :3].T, np.eye(3), atol=1e-6):
        raise InvalidRequest("world_to_cloud must be a finite rigid 4x4 transform")
    return t


def _pose_in(t: np.ndarray, p: np.ndarray, name: str) -> Pose2D:
    p = np.asarray(p, dtype=float)
    if p.shape != (3,) or not np.isfinite(p).all():
        raise InvalidRequest(f"FootstepPlanRequest.{name} must be 3 finite numbers (x, y, theta), got {p!r}")
    xy = t[:2, :2] @ p[:2] + t[:2, 3]
    yaw = math.atan2(t[1, 0], t[0, 0])
    return Pose2D(float(xy[0]), float(xy[1]), float(p[2] + yaw))


def request_from_message(msg: FootstepPlanRequest, base: PlannerParams | None = None,
                         world_to_cloud: np.ndarray | None = None) -> PlanRequest:
    """The planner request of a bus message: its params (and time_budget_s) applied to `base`.

    `params` may also hold "first_swing" ("left"/"right") and "start_z" [m]; InvalidRequest or
    InvalidParameter name what is wrong.
    """
    t = _rigid(world_to_cloud)
    changes = dict(msg.params)
    extra = {k: changes.pop(k) for k in ("first_swing", "start_z") if k in changes}
    changes["time_budget"] = float(msg.time_budget_s)
    d = {
        "start_left": list(_pose_in(t, msg.start_left, "start_left").as_tuple()),
        "start_right": list(_pose_in(t, msg.start_right, "start_right").as_tuple()),
        "goal": list(_pose_in(t, msg.goal, "goal").as_tuple()),
        "params": changes,
        **extra,
    }
    if "start_z" in extra and extra["start_z"] is not None:
        d["start_z"] = float(extra["start_z"]) + float(t[2, 3])
    return PlanRequest.from_dict(d, base)


def plan_to_message(result: PlanResult, stamp: Stamp, world_to_cloud: np.ndarray | None = None) -> FootstepPlan:
    """The bus message of a planner result, step poses mapped back into the world frame."""
    inv = np.linalg.inv(_rigid(world_to_cloud))
    steps = tuple(StepTarget(s.side.name.lower(), inv @ s.pose) for s in result.steps)
    stats = {k: float(v) for k, v in vars(result.stats).items()}
    return FootstepPlan(stamp, result.status.value, result.reason, steps, stats)
