"""The executor's walk to a stand location: the footstep planner's plan (rpc/footstep/plan) from
the soles' poses to the stand pose of a support (`domain.execution.stand`), walked by the walking
controller (rpc/robot/walk) until it reports standing (robot/walk/phase).

A stop (rpc/robot/stop, sent by the executor's stop) ends the walk at the next double-support
breakpoint; the walk then ends without arriving and the caller's task is cancelled.
"""

from __future__ import annotations

import asyncio
import math
from collections.abc import Awaitable, Callable
from dataclasses import dataclass

import numpy as np

from bus import keys as K
from bus.session import wall_stamp
from bus.waiting import at_most
from domain.execution.stand import (
    arrived,
    feet_pose,
    levelled,
    squared_up,
    stance_steps,
    stand_pose,
)
from domain.footstep.successors import SuccessorSet
from domain.grounding.world import SupportSurface
from domain.messages import (
    CommandAck,
    FootstepPlan,
    FootstepPlanRequest,
    StepTarget,
    WalkCommand,
    WalkPhase,
)

FOOTSTEP_PLAN = K.RPC.format(service="footstep/plan")


class WalkFailed(Exception):
    """No walk to the stand location: no footstep plan, a refused walk, or not arrived."""


@dataclass(frozen=True)
class StandWalkParams:
    """standoff_m [m]: from the support's edge to the stand pose; near_m [m], near_rad [rad]: a
    robot this near the stand pose does not walk (the base sways a few cm as the arms move), and
    a walk that ends further off fails; arrive_m [m], arrive_rad [rad]: a walk that ends further
    off than this is planned again from there (unless the planner has the feet at the goal within
    its own goal tolerance); attempts: walks tried (each re-planned from where
    the robot stands); plan_budget_s [s]: the footstep planner's time; walk_timeout_s [s]: the
    longest a walk may take; map_wait_s [s]: how long a refused plan is asked again (the rolling
    laser's sweep fills the map in over seconds: "no map yet", "goal outside the map", holes that
    leave the goal unreachable); max_stride_m [m], max_turn_rad [rad]: the footstep planner's
    successors are cut to strides and turns the walking controller takes in its stride (its
    straight pattern puts footsteps 0.2 m apart; 0.3 m strides made it fall); stance_width_m [m],
    stance_tolerance_m [m], stance_tolerance_rad [rad]: after the planned walk, feet whose midpoint
    is further than this from the stand pose step straight to the stand stance (both soles side by
    side stance_width_m apart): the planner's lattice (4 cm cells, 10 cm goal tolerance) ended its
    walks 2-3 cm short, and a smaller tolerance made it run out of time; level_below_rad [rad],
    level_within_m [m]: planned soles within this of level and of the standing soles' height are
    put level at that height (the heightmap's plane fits tilted them 0.2-3.2 deg and 3-9 mm down
    on the flat floor; two walks to the table fell after a sole planned 3.1-3.2 deg tilted, above
    the 0.05 rad this was, and the same plan with that sole tilted 3.1 deg fell in 6 of 8 walks of
    bench/planned_tilt.py, level in none); stagger_m [m]: feet further apart
    than this along the front foot's heading are squared up first (the rear foot beside the front one)."""

    standoff_m: float = 0.47
    near_m: float = 0.15
    near_rad: float = 0.3
    arrive_m: float = 0.06
    arrive_rad: float = 0.1
    attempts: int = 3
    plan_budget_s: float = 2.0
    walk_timeout_s: float = 60.0
    map_wait_s: float = 15.0
    max_stride_m: float = 0.2
    max_turn_rad: float = 0.15
    stance_width_m: float = 0.17
    stance_tolerance_m: float = 0.012
    stance_tolerance_rad: float = 0.03
    level_below_rad: float = 0.1
    stagger_m: float = 0.05
    level_within_m: float = 0.02

    def successors(self) -> list[list[float]]:
        """The default TALOS successor offsets (x, y, theta) within the stride and turn limits."""
        offsets = SuccessorSet.talos_default().offsets
        keep = (np.abs(offsets[:, 0]) <= self.max_stride_m + 1e-9) & (np.abs(offsets[:, 2]) <= self.max_turn_rad + 1e-9)
        return offsets[keep].tolist()


class StandWalk:
    """Walks the robot to the stand pose of a support. `request` is the actor's bus request,
    `base_pose` gives the planar base pose (x, y, yaw) from odometry, `soles` the planar sole
    poses keyed left/right and their height [m] (where the map does not cover the feet: the
    laser does not see under the robot); `on_phase` must be fed every WalkPhase."""

    def __init__(self, request: Callable[..., Awaitable[object]], base_pose: Callable[[], np.ndarray],
                 soles: Callable[[], tuple[dict[str, np.ndarray], float]], log: Callable[..., object]) -> None:
        self._request, self._base_pose, self._soles, self._log = request, base_pose, soles, log
        self._standing = asyncio.Event()
        self._standing.set()

    @property
    def standing(self) -> bool:
        """No walk is under way."""
        return self._standing.is_set()

    def on_phase(self, phase: WalkPhase) -> None:
        if phase.phase == "standing":
            self._standing.set()
        else:
            self._standing.clear()

    def goal(self, support: SupportSurface, p: StandWalkParams) -> np.ndarray:
        """The stand pose (x, y, yaw) for `support` seen from where the robot is."""
        return stand_pose(support, self._base_pose()[:2], p.standoff_m)

    async def _plan(self, goal: np.ndarray, p: StandWalkParams, perception: Callable[[], object],
                    planning: Callable[[], object]) -> FootstepPlan:
        """The footstep plan to `goal`; asked again while the map does not cover the way yet."""
        deadline = asyncio.get_running_loop().time() + p.map_wait_s
        while True:
            soles, sole_z = self._soles()
            with planning():  # type: ignore[attr-defined]
                plan = await self._request(FOOTSTEP_PLAN, FootstepPlanRequest(
                    stamp=wall_stamp(), start_left=soles["left"], start_right=soles["right"], goal=goal,
                    time_budget_s=p.plan_budget_s, params={"start_z": sole_z, "successors": p.successors()}), timeout=p.plan_budget_s + 10.0,
                    expected=FootstepPlan)
            self._log("footstep_plan", status=plan.status, reason=plan.reason, steps=len(plan.steps),  # type: ignore[attr-defined]
                      left=np.round(soles["left"], 3).tolist(), right=np.round(soles["right"], 3).tolist(),
                      goal=np.round(goal, 3).tolist(),
                      footsteps=[[s.side[0], *np.round(s.pose[:3, 3], 3).tolist(),
                                  round(float(np.degrees(np.arccos(np.clip(s.pose[2, 2], -1.0, 1.0)))), 1)]
                                 for s in plan.steps])  # side, x, y, z [m], tilt [deg]
            # the map is the rolling laser's sweep still filling in: holes and edges move each sweep
            if plan.status == "reached" or asyncio.get_running_loop().time() > deadline:
                return plan  # type: ignore[return-value]
            with perception():  # type: ignore[attr-defined]
                await asyncio.sleep(0.5)

    async def _walk(self, footsteps: tuple[StepTarget, ...], command_id: str, p: StandWalkParams,
                    execution: Callable[[], object]) -> None:
        """Send the footsteps and wait until the robot stands again."""
        with execution():  # type: ignore[attr-defined]
            self._standing.clear()
            ack = await self._request(K.ROBOT_WALK, WalkCommand(stamp=wall_stamp(), command_id=command_id,
                                                                steps=footsteps), timeout=5.0, expected=CommandAck)
            if not ack.accepted:  # type: ignore[attr-defined]
                self._standing.set()
                raise WalkFailed(f"the walk was refused: {ack.detail}")  # type: ignore[attr-defined]
            try:
                await at_most(self._standing.wait(), p.walk_timeout_s)  # a stop's cancellation is never lost
            except TimeoutError as exc:
                raise WalkFailed(f"the walk {command_id} did not end in {p.walk_timeout_s} s") from exc
            await asyncio.sleep(0.5)  # the odometry settles with the robot standing

    async def _square_up(self, p: StandWalkParams, execution: Callable[[], object]) -> int:
        """A robot standing with one foot ahead (a walk stopped at a breakpoint) first brings the
        rear foot beside the front one: walks planned from the staggered stance, whose first swing
        passes the other foot by 0.4 m, fell in 3 of 5 trials. Returns the steps taken (0 or 1)."""
        soles, sole_z = self._soles()
        step = squared_up(soles, p.stance_width_m, sole_z, p.stagger_m)
        if step is None:
            return 0
        rear, target, ahead = step
        self._log("squared_up", rear=rear, ahead_m=round(ahead, 3))  # type: ignore[attr-defined]
        await self._walk((StepTarget(side=rear, pose=target),), "square-up", p, execution)
        return 1

    async def _adjust_stance(self, goal: np.ndarray, p: StandWalkParams, execution: Callable[[], object]) -> int:
        """Step both feet to the stand stance when their midpoint is off the stand pose; returns the
        steps taken (0 or 2)."""
        soles, sole_z = self._soles()
        steps = stance_steps(soles, goal, p.stance_width_m, sole_z, p.stance_tolerance_m, p.stance_tolerance_rad)
        if not steps:
            return 0
        self._log("stance_adjusted", feet_mid=np.round(feet_pose(soles), 3).tolist(),  # type: ignore[attr-defined]
                  goal=np.round(goal, 3).tolist(), first=steps[0][0])
        await self._walk(tuple(StepTarget(side=side, pose=pose) for side, pose in steps), "stance", p, execution)
        return 2

    async def walk_to(self, support: SupportSurface, p: StandWalkParams, perception: Callable[[], object],
                      planning: Callable[[], object], execution: Callable[[], object]) -> tuple[int, np.ndarray]:
        """Walk until the base is at the stand pose; returns the steps walked and the goal pose.
        `perception` / `planning` / `execution` give context managers timing the phases (PmeClock)."""
        goal = self.goal(support, p)
        steps = 0
        if arrived(self._base_pose(), goal, p.near_m, p.near_rad):
            return steps, goal
        steps += await self._square_up(p, execution)
        for _attempt in range(p.attempts):
            if steps and arrived(self._base_pose(), goal, p.arrive_m, p.arrive_rad):
                break
            plan = await self._plan(goal, p, perception, planning)
            if plan.status == "reached" and not plan.steps:
                break  # the planner has the feet at the goal already (within its goal tolerance)
            if plan.status != "reached":
                raise WalkFailed(f"no footstep plan to the stand pose {np.round(goal, 3).tolist()} of {support.name}: "
                                 f"{plan.status} ({plan.reason})")
            _, floor_z = self._soles()
            footsteps = tuple(StepTarget(side=st.side, pose=levelled(st.pose, floor_z, p.level_below_rad, p.level_within_m),
                                         swing_height_m=st.swing_height_m, duration_s=st.duration_s) for st in plan.steps)
            await self._walk(footsteps, f"walk-{support.name}", p, execution)
            steps += len(plan.steps)
        if steps:
            steps += await self._adjust_stance(goal, p, execution)
        base = self._base_pose()
        if not arrived(base, goal, p.near_m, p.near_rad):
            miss = float(np.hypot(*(base[:2] - goal[:2])))
            raise WalkFailed(f"not at the stand pose of {support.name} after {p.attempts} walks: {miss * 1e3:.0f} mm, "
                             f"{math.degrees(abs(base[2] - goal[2])):.0f} deg off")
        return steps, goal
