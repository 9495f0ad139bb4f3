"""The footstep actor: keeps the heightmap from the sensors' world-frame clouds and serves
footstep plans (thesis chapter 4) on rpc/footstep/plan.

The map is kept in the robot's ground frame at the time of the latest cloud (x, y, yaw of the
estimated base pose on state/odometry, z from the ground), integrating older clouds through the
motion between frames (Alg. 7). Requests and answers are in the world (odometry) frame. Planner
parameters (quantisation, successor set, time budget, ...) change at run time on param/footstep.
"""

from __future__ import annotations

import time
from typing import Any, ClassVar

import numpy as np

from actors.base import Actor
from actors.runner import main_for
from bus import keys as K
from bus.session import wall_stamp
from domain.errors import DomainError
from domain.footstep import (
    FootstepError,
    LocalPerceiver,
    PlannerParams,
    plan,
)
from domain.footstep.adapter import plan_to_message, request_from_message
from domain.heightmap import HeightmapParams, update
from domain.messages import (
    ErrorReply,
    FootstepPlan,
    FootstepPlanRequest,
    PointCloud,
    PoseStamped,
)
from domain.perception.clouds import ground_frame

PLAN_SERVICE = K.RPC.format(service="footstep/plan")
LAST_PLAN = "percept/footstep/plan"


class FootstepActor(Actor):
    """Serves FootstepPlanRequest → FootstepPlan; publishes the last plan on percept/footstep/plan."""

    DEFAULT_PARAMS: ClassVar[dict[str, Any]] = {
        "cloud": "laser",
        "resolution": 0.02,
        "half_size": 3.5,
        "kernel": 2,
        "planner": {},
    }

    async def setup(self) -> None:
        self.map_params = HeightmapParams(resolution=float(self.params["resolution"]),
                                          half_size=float(self.params["half_size"]), kernel=int(self.params["kernel"]))
        self.planner_params = PlannerParams().updated(dict(self.params["planner"]))
        self.model = None
        self.model_frame = np.eye(4)
        self.perceiver: LocalPerceiver | None = None
        self.odometry: PoseStamped | None = None
        self.map_time_s = 0.0
        self._last = self.publisher(LAST_PLAN)
        self.subscribe(K.ODOMETRY, PoseStamped, self._on_odometry, latest_only=True)
        self.subscribe(K.PERCEPT_CLOUD.format(sensor=self.params["cloud"]), PointCloud, self._on_cloud, latest_only=True)
        self.serve(PLAN_SERVICE, FootstepPlanRequest, self._plan)

    def on_params(self, values: dict[str, Any]) -> dict[str, str]:
        rejected: dict[str, str] = {}
        planner_changes = {k: v for k, v in values.items() if k not in self.DEFAULT_PARAMS}
        if planner_changes:
            try:
                self.planner_params = self.planner_params.updated(planner_changes)
            except DomainError as exc:
                rejected.update({k: str(exc) for k in planner_changes})
        rest = {k: v for k, v in values.items() if k in self.DEFAULT_PARAMS}
        return {**rejected, **super().on_params(rest)}

    def _on_odometry(self, odometry: PoseStamped) -> None:
        self.odometry = odometry

    async def _on_cloud(self, cloud: PointCloud) -> None:
        frame = np.eye(4) if self.odometry is None else ground_frame(self.odometry.pose.position,
                                                                    self.odometry.pose.orientation)
        points = np.asarray(cloud.points, dtype=np.float64)
        local = (np.linalg.inv(frame) @ np.c_[points, np.ones(len(points))].T).T[:, :3] if len(points) else points
        motion = np.linalg.inv(frame) @ self.model_frame if self.model is not None else None
        start = time.perf_counter()
        try:
            model = await self.run_blocking(update, self.model, local, motion, self.map_params)
            perceiver = await self.run_blocking(LocalPerceiver, model.points(), self.planner_params)
        except DomainError as exc:
            self.counters["clouds_rejected"] += 1
            self.log.warning("cloud_rejected", error=str(exc), points=len(points))
            return
        self.model, self.model_frame, self.perceiver = model, frame, perceiver
        self.map_time_s = cloud.stamp.robot_time_s
        self.counters["maps"] += 1
        self.counters["map_update_ms"] = int((time.perf_counter() - start) * 1000)

    async def _plan(self, request: FootstepPlanRequest) -> FootstepPlan | ErrorReply:
        if self.perceiver is None:
            return self._answer("no_plan", "no map yet: no cloud received on "
                                f"{K.PERCEPT_CLOUD.format(sensor=self.params['cloud'])}", None)
        world_to_map = np.linalg.inv(self.model_frame)
        try:
            plan_request = request_from_message(request, self.planner_params, world_to_map)
        except FootstepError as exc:
            return ErrorReply(stamp=wall_stamp(), code="bad_request", message=str(exc), service=PLAN_SERVICE)
        result = await self.run_blocking(plan, plan_request, self.perceiver)
        return self._publish(plan_to_message(result, wall_stamp(), world_to_map))

    def _answer(self, status: str, reason: str, result: None) -> FootstepPlan:
        return self._publish(FootstepPlan(stamp=wall_stamp(), status=status, reason=reason, steps=()))

    def _publish(self, answer: FootstepPlan) -> FootstepPlan:
        self.counters[f"plans_{answer.status}"] += 1
        self._last.put(answer)
        return answer


if __name__ == "__main__":
    main_for(FootstepActor)
