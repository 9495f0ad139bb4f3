"""The footstep actor on a real bus: a world-frame cloud and odometry in, plans out over
request/reply; bad requests and unreachable goals get clear answers; the actor keeps serving."""

from __future__ import annotations

import asyncio
import math

import numpy as np
import pytest

from bus.errors import ServiceError
from bus.session import Bus, wall_stamp
from domain.footstep import terrain
from domain.messages import (
    FootstepPlan,
    FootstepPlanRequest,
    ParamState,
    ParamUpdate,
    PointCloud,
    Pose,
    PoseStamped,
)
from tests.integration.conftest import ActorProcesses, wait_alive


def yaw_quat(yaw: float) -> np.ndarray:
    return np.array([0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)])


async def feed(bus: Bus, cloud: np.ndarray, base_xy_yaw: tuple[float, float, float]) -> None:
    x, y, yaw = base_xy_yaw
    bus.put("state/odometry", PoseStamped(wall_stamp(), "odom", "base_link", Pose(np.array([x, y, 1.0]), yaw_quat(yaw))))
    await asyncio.sleep(0.2)
    colors = np.zeros((len(cloud), 3), np.uint8)
    bus.put("percept/cloud/laser", PointCloud(wall_stamp(), "world", "laser", cloud.astype(np.float32), colors))


async def request(bus: Bus, start: tuple[float, float, float], goal: tuple[float, float, float], **params) -> FootstepPlan:  # type: ignore[no-untyped-def]
    x, y, th = start
    c, s = math.cos(th), math.sin(th)
    left = np.array([x - s * 0.1, y + c * 0.1, th])
    right = np.array([x + s * 0.1, y - c * 0.1, th])
    msg = FootstepPlanRequest(stamp=wall_stamp(), start_left=left, start_right=right, goal=np.array(goal),
                              time_budget_s=1.0, params=params)
    return await bus.request("rpc/footstep/plan", msg, timeout=10.0, expected=FootstepPlan)


async def map_ready(bus: Bus) -> None:
    async with asyncio.timeout(20):
        while True:
            answer = await request(bus, (0.0, 0.0, 0.0), (0.2, 0.0, 0.0))
            if "no map yet" not in answer.reason:
                return
            await asyncio.sleep(0.2)


@pytest.mark.parametrize("base", [(0.0, 0.0, 0.0), (0.3, -0.2, 0.4)])
async def test_plans_on_a_world_frame_cloud_reach_the_goal(router: Bus, actors: ActorProcesses, base) -> None:  # type: ignore[no-untyped-def]
    actors.start("actors.footstep", "footstep")
    await wait_alive(router, "footstep", timeout=30)
    await feed(router, terrain.flat(length=4.0, width=2.5).points, base)
    await map_ready(router)
    answer = await request(router, (0.0, 0.0, 0.0), (2.0, 0.3, 0.0))
    assert answer.status == "reached", answer.reason
    sides = [s.side for s in answer.steps]
    assert all(a != b for a, b in zip(sides, sides[1:], strict=False))
    last_two = np.array([s.pose[:3, 3] for s in answer.steps[-2:]]).mean(axis=0)
    assert np.hypot(last_two[0] - 2.0, last_two[1] - 0.3) <= 0.1
    assert all(abs(s.pose[2, 3]) < 0.02 for s in answer.steps)  # soles on the floor (z = 0)
    assert answer.stats["t_total"] > 0 and answer.stats["expanded"] > 0


async def test_cut_off_goals_bad_params_and_run_time_changes(router: Bus, actors: ActorProcesses) -> None:
    actors.start("actors.footstep", "footstep")
    states = router.subscribe("param/footstep/state")
    await wait_alive(router, "footstep", timeout=30)
    await feed(router, terrain.gap().points, (0.0, 0.0, 0.0))
    await map_ready(router)
    cut_off = await request(router, (0.0, 0.0, 0.0), (2.5, 0.0, 0.0))
    assert cut_off.status in ("no_plan", "partial") and cut_off.status != "reached"
    outside = await request(router, (0.0, 0.0, 0.0), (9.0, 0.0, 0.0))
    assert outside.status == "no_plan" and outside.reason
    with pytest.raises(ServiceError) as info:
        await request(router, (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), dx=0.0)
    assert info.value.code == "bad_request" and "dx" in info.value.message
    router.put("param/footstep", ParamUpdate(stamp=wall_stamp(), values={"dx": -1.0}))
    rejected = (await asyncio.wait_for(states.get(), 5)).decode(ParamState)
    assert "dx" in rejected.rejected
    router.put("param/footstep", ParamUpdate(stamp=wall_stamp(), values={"dx": 0.08, "mode": "lazy"}))
    accepted = (await asyncio.wait_for(states.get(), 5)).decode(ParamState)
    assert accepted.rejected == {}
    still = await request(router, (0.0, 0.0, 0.0), (1.0, 0.0, 0.0))
    assert still.status == "reached"
