"""The executor actor: carries out one symbolic action at a time (exec/command, by name and
symbol arguments, never coordinates), always from the latest geometric state, and reports it on
exec/status with its perception/planning/execution times (thesis 6.6, Fig. 6.22).

Actions of the tea domain: reach_grasp (side grasp computed from the tracked item pose, IK
approach, arm trajectory, gripper closed, then a small settling lift so the wrist carries the
load), pick (lift), reach_put (down onto the support) and release (open, withdraw), pour (the
pour hand brings the bottle upright in front of the body, the hold hand brings the cup under the
spot where the tilted bottle's top will be, then the IK's pour path tilts the bottle about the
pour hand's approach axis, holds, and tilts it back; `domain.execution.pouring`). Every IK request
carries the items the hands hold, as collision bodies. While the arm moves
toward a tracked item the motion is re-planned from the latest tracked pose when the item moved
more than `replan_threshold_m` (local feedback, thesis 6.6.1; `domain.execution.feedback`).

exec/stop stops at once: the running action is cancelled, rpc/robot/stop is sent and the arm and
torso joints are held where they are; the executor reports "stopped".

A reach at a support first walks the robot to the support's stand location unless it stands there
(footstep planner + walking controller, `actors.stand_walk`). Once it stands there it points the
head at the table and asks the tracker to follow every item of `track` (the first view near the
given point is the item: prior knowledge, like the grounding's table). The pure parts are
`domain.execution`.
"""

from __future__ import annotations

import asyncio
import math
import time
from collections.abc import Callable
from typing import Any, ClassVar

import numpy as np
from scipy.spatial.transform import Rotation

from actors.base import Actor
from actors.runner import main_for
from actors.stand_walk import StandWalk, StandWalkParams, WalkFailed
from bus import keys as K
from bus.errors import BusError
from bus.session import wall_stamp
from domain.errors import DomainError
from domain.execution import (
    ARM_SIDES,
    ITEMS,
    FeedbackParams,
    Pick,
    PmeClock,
    Pour,
    ReachGrasp,
    ReachPut,
    Release,
    SymbolicAction,
    hold_in_tool,
    lifted,
    nominal_hold,
    parse_action,
    retarget,
    side_grasp,
    standing_on,
    target_moved,
    translated,
)
from domain.execution.gaze import gaze_at, gazes_along
from domain.execution.heading import heading_axes, in_heading
from domain.execution.plan_speed import plan_speed
from domain.execution.pouring import bottle_placement, cup_spot, tilted_top, upright_hold_tool
from domain.execution.stand import arrived, stand_pose
from domain.grounding.world import tea_world
from domain.ik import frame_pose, load_ik_model
from domain.messages import (
    ActionCommand,
    ActionStatus,
    ArmMotionPlan,
    ArmMotionRequest,
    BoxShape,
    CommandAck,
    GripperCommand,
    HeldItemShape,
    JointState,
    JointTrajectoryCommand,
    ObjectPose,
    Pose,
    PoseStamped,
    StopCommand,
    SymbolState,
    TrackRequest,
    WalkPhase,
)
from domain.robot import talos
from domain.robot.kinematics import configuration, planar_soles
from domain.robot.model import load_talos

IK_PLAN = K.RPC.format(service="ik/plan")
TRACK = K.RPC.format(service="tracker/track")
LEG_JOINTS = frozenset((*talos.LEG_JOINTS["left"], *talos.LEG_JOINTS["right"]))
HOLD_JOINTS = talos.UPPER_BODY_JOINTS
HELD_MOVE = ("line", "reach")
"""Motion kinds, in order, of the pour's moves of held items: along a line first, so the item keeps
its attitude on the way (moved in joint space from one upright placement to the next, a held bottle
slid 58 mm in the fingers in the sim), else in joint space."""


class ActionFailed(Exception):
    """The action cannot be carried out; the message says why (reported as "failed")."""


def _pose_msg(tool: np.ndarray) -> Pose:
    return Pose(np.asarray(tool[:3, 3], dtype=float), Rotation.from_matrix(tool[:3, :3]).as_quat())


class ExecutorActor(Actor):
    """Serves exec/command and exec/stop; publishes ActionStatus on exec/status."""

    DEFAULT_PARAMS: ClassVar[dict[str, Any]] = {
        "look": [0.78, 0.0],
        "gaze": True,
        "look_settle_s": 0.4,
        "redetect_after_s": 1.5,
        "track": {"plastic_bottle": [0.5, 0.22, 0.82], "cup": [0.5, -0.22, 0.77]},
        "replan_threshold_m": 0.03,
        "retarget_above_m": 0.008,
        "standing_within_m": 0.04,
        "max_replans": 5,
        "feedback_period_s": 0.1,
        "lift_m": 0.15,
        "settle_lift_m": 0.02,
        "withdraw_m": 0.10,
        "pregrasp_m": 0.10,
        "pregrasp_accept_m": 0.01,
        "pregrasp_abort_m": 0.06,
        "corrections": 2,
        "correct_below_m": 0.015,
        "grasp_standoff_m": {"plastic_bottle": 0.012, "cup": 0.012},
        "grasp_corrections": 1,
        "empty_closure": 0.8,
        "grasp_correct_below_m": 0.015,
        "compensation": 0.0,
        "pour_spots": [[0.46, -0.05, 0.85], [0.5, -0.05, 0.85], [0.46, -0.1, 0.85], [0.5, 0.0, 0.85],
                       [0.46, -0.05, 0.9]],
        "pour_clearance_m": 0.16,
        "pour_tilt_rad": 1.4,
        "pour_pivot_up_m": 0.1,
        "pour_accept_m": 0.02,
        "pour_accept_rad": 0.05,
        "shoulder_y_m": 0.2,
        "pour_turned_from_m": [0.0, 0.45],
        "holding_torso_weight": 30.0,
        "pour_hold_s": 1.5,
        "speed": 0.5,
        "holding_speed": 0.3,
        "settle_s": 0.3,
        "stop_within_s": 2.0,
        "lift_fallback_m": [0.1, 0.05],
        "perception_timeout_s": 5.0,
        "symbols_within_s": 1.5,
        "tracked_within_s": 1.5,
        "fresh_s": 1.0,
        "ik_timeout_s": 15.0,
        "walk": {},
    }

    async def setup(self) -> None:
        self.robot = await self.run_blocking(load_talos)
        await self.run_blocking(load_ik_model)  # frame_pose's model, built once before serving
        self.world = tea_world()
        self.joints: JointState | None = None
        self.home: dict[str, float] | None = None
        self.base: PoseStamped | None = None
        self.poses: dict[str, tuple[float, ObjectPose]] = {}
        self.last_poses: dict[str, tuple[float, ObjectPose]] = {}
        self.picked_from: dict[str, np.ndarray] = {}
        self.hold_offsets: dict[str, np.ndarray] = {}
        self.holding: dict[str, str] = {}
        self.hold_rotations: dict[str, np.ndarray] = {}
        self.current: asyncio.Task[None] | None = None
        self.current_cmd: ActionCommand | None = None
        self.current_clock: PmeClock | None = None
        self.last_stop_latency_s = math.nan
        self._status = self.publisher(K.EXEC_STATUS)
        self.subscribe(K.SENSOR_JOINT_STATE, JointState, self._on_joints, latest_only=True)
        self.subscribe(K.ODOMETRY, PoseStamped, self._on_base, latest_only=True)
        self.subscribe(K.OBJECT_POSE.format(name="*"), ObjectPose, self._on_object, capacity=256)
        self.subscribe(K.EXEC_COMMAND, ActionCommand, self._on_command)
        self.subscribe(K.EXEC_STOP, StopCommand, self._on_stop)
        self.symbols: dict[str, bool] = {}
        self.subscribe(K.SYMBOL_STATE, SymbolState, self._on_symbols, latest_only=True)
        self.walk_params = StandWalkParams(**dict(self.params["walk"]))
        self.stand = StandWalk(self.request, self._planar_base, lambda: planar_soles(self.robot, self._q()),
                                self.log.info)
        self.subscribe(K.WALK_PHASE, WalkPhase, self.stand.on_phase)
        self.spawn(self._start_perception(), name="start-perception")

    # -- inputs ------------------------------------------------------------------------------------
    def _on_joints(self, joints: JointState) -> None:
        self.joints = joints
        if self.home is None:  # the posture the robot started in: where a stuck arm goes back to
            index = {n: i for i, n in enumerate(joints.names)}
            self.home = {n: float(joints.position[index[n]]) for n in HOLD_JOINTS if n in index}

    def _on_base(self, base: PoseStamped) -> None:
        self.base = base

    def _on_symbols(self, state: SymbolState) -> None:
        self.symbols = dict(zip(state.atoms, (bool(v) for v in state.values), strict=True))

    def _on_object(self, pose: ObjectPose) -> None:
        self.poses[pose.name] = self.last_poses[pose.name] = (time.monotonic(), pose)

    async def _start_perception(self) -> None:
        """Once the robot stands at a stand location, look at the table (the head still before the
        first view) and start the trackers; retries until the sim and tracker answer.
        Items tracked already (a restarted executor: their poses keep coming) are left to their
        tracks, and so are items a hand holds (grounded state): restarted from the table, the track
        of a cup in the hand found nothing, and the bottle's was lost too in a run."""
        pitch, yaw = (float(v) for v in self.params["look"])
        await asyncio.sleep(float(self.params["tracked_within_s"]))  # poses of running tracks arrive meanwhile
        while not (self._at_a_stand() and self.stand.standing):  # looked at from where the arms work at them
            await asyncio.sleep(0.2)
        pending = {name: near for name, near in dict(self.params["track"]).items()
                   if self._latest(name) is None and not any(self.symbols.get(f"(grasp {arm} {name})", False)
                                                             for arm in ARM_SIDES)}
        for name in set(self.params["track"]) - set(pending):
            self.log.info("tracking_kept", item=name)
        looked = False
        while not looked or pending:
            try:
                if not looked:
                    ack = await self.request(K.ROBOT_TRAJECTORY, JointTrajectoryCommand(
                        stamp=wall_stamp(), command_id="look", names=talos.HEAD_JOINTS, times_s=np.array([1.0]),
                        positions=np.array([[pitch, yaw]])), timeout=5.0, expected=CommandAck)
                    looked = True
                    while self._sim_time() < float(ack.ends_at_s or 0.0):  # the first view with the head still
                        await asyncio.sleep(0.1)
                for name, near in list(pending.items()):
                    await self.request(TRACK, TrackRequest(stamp=wall_stamp(), name=name,
                                                           options={"near": [float(v) for v in near]}),
                                       timeout=5.0, expected=CommandAck)
                    del pending[name]
                    self.log.info("tracking_started", item=name)
            except BusError as exc:
                self.counters["perception_retries"] += 1
                if self.counters["perception_retries"] % 10 == 1:
                    self.log.info("waiting_for_services", error=str(exc))
                await asyncio.sleep(0.5)

    # -- commands ----------------------------------------------------------------------------------
    def _report(self, cmd: ActionCommand, state: str, clock: PmeClock | None, detail: str = "",
                progress: float = 0.0) -> None:
        c = clock or PmeClock()
        self._status.put(ActionStatus(stamp=wall_stamp(), seq=cmd.seq, name=cmd.name, state=state, progress=progress,
                                      detail=detail, t_perception_s=c.perception_s, t_planning_s=c.planning_s,
                                      t_execution_s=c.execution_s))

    async def _on_command(self, cmd: ActionCommand) -> None:
        if self.current is not None and not self.current.done():
            self.log.warning("command_preempts", old=self.current_cmd.seq if self.current_cmd else None, new=cmd.seq)
            await self._cancel_current("preempted by a new command")
        self.current_cmd, self.current_clock = cmd, PmeClock()
        self.current = self.spawn(self._execute(cmd, self.current_clock), name=f"action-{cmd.seq}")

    async def _cancel_current(self, reason: str) -> None:
        task, cmd = self.current, self.current_cmd
        if task is None or task.done():
            return
        await self._cancel_until_done(task, float(self.params["stop_within_s"]))
        if cmd is not None:
            self._report(cmd, "stopped", self.current_clock, reason)

    async def _cancel_until_done(self, task: asyncio.Task[Any], within_s: float) -> bool:
        """Cancel `task` again every 50 ms until it has ended (a cancellation can be lost where the
        action awaits: bus/waiting.py), for at most `within_s` [s]; whether it ended."""
        deadline = time.monotonic() + within_s
        while not task.done():
            task.cancel()
            await asyncio.wait({task}, timeout=min(0.05, max(0.0, deadline - time.monotonic())))
            if time.monotonic() >= deadline:
                break
        if not task.done():
            self.log.error("action_not_stopped", task=task.get_name(), within_s=within_s)
        return task.done()

    async def _on_stop(self, stop: StopCommand) -> None:
        """Cancel the action and hold the arms at once; once the action has ended, hold them again
        (a command of the dying action may have reached the robot after the first hold). Waiting
        for the action to end before the first hold made one stop take 58 ms end to end."""
        received = time.monotonic()
        task = self.current
        running = task is not None and not task.done()
        if running:
            task.cancel()
        await self._halt_arms(stop.reason or "stop")
        self.last_stop_latency_s = time.monotonic() - received
        self.counters["stops"] += 1
        self.log.info("stopped", reason=stop.reason, latency_ms=round(self.last_stop_latency_s * 1e3, 1))
        if running:
            await self._cancel_until_done(task, float(self.params["stop_within_s"]))
            await self._halt_arms(f"{stop.reason or 'stop'} (again, the action ended)")
        if self.current_cmd is not None and task is not None:
            self._report(self.current_cmd, "stopped", self.current_clock,
                         f"stopped ({stop.reason}); arms held {self.last_stop_latency_s * 1e3:.0f} ms after the stop")

    async def _halt_arms(self, reason: str) -> None:
        """rpc/robot/stop (walking stops at its next breakpoint) and, at the same time, hold the
        torso and arm joints where they are now (the walking controller's stop leaves arm
        trajectories running)."""
        calls = [self.request(K.ROBOT_STOP, StopCommand(stamp=wall_stamp(), reason=reason), timeout=2.0)]
        if self.joints is not None:
            index = {n: i for i, n in enumerate(self.joints.names)}
            names = tuple(n for n in HOLD_JOINTS if n in index)
            now = self.robot.clip_to_limits(names, np.array([[self.joints.position[index[n]] for n in names]]))
            calls.append(self.request(K.ROBOT_TRAJECTORY, JointTrajectoryCommand(
                stamp=wall_stamp(), command_id="hold", names=names, times_s=np.array([0.05]), positions=now),
                timeout=2.0))
        for result in await asyncio.gather(*calls, return_exceptions=True):
            if isinstance(result, Exception):
                self.log.error("halt_failed", error=str(result))

    async def _execute(self, cmd: ActionCommand, clock: PmeClock) -> None:
        self._report(cmd, "running", clock, f"{cmd.name} {' '.join(cmd.args)}")
        try:
            action = parse_action(cmd.name, cmd.args, frozenset(self.world.items), frozenset(self.world.supports))
            detail = await self._run(action, clock, cmd)
        except (ActionFailed, DomainError, BusError) as exc:
            self.counters["actions_failed"] += 1
            self.log.warning("action_failed", seq=cmd.seq, action=cmd.name, error=str(exc))
            self._report(cmd, "failed", clock, str(exc))
            return
        self.counters["actions_succeeded"] += 1
        self.log.info("action_done", seq=cmd.seq, action=cmd.name, t_perception_s=round(clock.perception_s, 3),
                      t_planning_s=round(clock.planning_s, 3), t_execution_s=round(clock.execution_s, 3), detail=detail)
        self._report(cmd, "succeeded", clock, detail, progress=1.0)

    async def _run(self, action: SymbolicAction, clock: PmeClock, cmd: ActionCommand) -> str:
        await self._robot_state(clock)
        await self._recover_holds(clock)
        if isinstance(action, Pour):
            return await self._pour(action, clock)
        if isinstance(action, ReachGrasp):
            detail = await self._reach_grasp(action, clock)
        elif isinstance(action, Pick):
            detail = await self._pick(action, clock)
        elif isinstance(action, ReachPut):
            detail = await self._reach_put(action, clock)
        elif isinstance(action, Release):
            detail = await self._release(action, clock)
        else:
            raise ActionFailed(f"no motion for {cmd.name}")
        await self._look_at_unheld()  # the items left standing back in view
        return detail

    # -- geometric state ---------------------------------------------------------------------------
    async def _robot_state(self, clock: PmeClock) -> None:
        """Wait (perception time) for the first joint state and odometry: an action may come just
        after the executor started."""
        with clock.phase("perception"):
            deadline = time.monotonic() + float(self.params["perception_timeout_s"])
            while self.joints is None or self.base is None:
                if time.monotonic() > deadline:
                    raise ActionFailed(f"no robot state (joint state and odometry) within {self.params['perception_timeout_s']} s")
                await asyncio.sleep(0.05)

    def _joint_values(self, names: tuple[str, ...]) -> np.ndarray | None:
        """The measured positions [rad] of `names`, None when the joint state lacks one."""
        if self.joints is None:
            return None
        index = {n: i for i, n in enumerate(self.joints.names)}
        if not all(n in index for n in names):
            return None
        return np.array([self.joints.position[index[n]] for n in names])

    def _q(self) -> np.ndarray:
        if self.joints is None or self.base is None:
            raise ActionFailed("no robot state yet (joint state and odometry)")
        return configuration(self.robot, self.joints.names, self.joints.position, self.base.pose.position,
                             self.base.pose.orientation)

    def _planar_base(self) -> np.ndarray:
        """The base's planar pose (x [m], y [m], yaw [rad]) from odometry."""
        if self.base is None:
            raise ActionFailed("no odometry yet")
        ahead, _ = heading_axes(self.base.pose.orientation)
        return np.array([*self.base.pose.position[:2], math.atan2(ahead[1], ahead[0])])

    def _at_a_stand(self) -> bool:
        """The robot stands where its arms work at some support (the walk's near_m, near_rad)."""
        if self.base is None:
            return False
        base, p = self._planar_base(), self.walk_params
        return any(arrived(base, stand_pose(s, base[:2], p.standoff_m), p.near_m, p.near_rad)
                   for s in self.world.supports.values())

    def _tool(self, side: str) -> np.ndarray:
        return np.asarray(frame_pose(self._q(), side).homogeneous)

    def _sim_time(self) -> float:
        return self.joints.stamp.robot_time_s if self.joints is not None else -math.inf

    def _latest(self, name: str) -> ObjectPose | None:
        seen = self.poses.get(name)
        if seen is None or time.monotonic() - seen[0] > float(self.params["fresh_s"]) or seen[1].state == "lost":
            return None
        return seen[1]

    def _last_known(self, name: str) -> np.ndarray:
        """The last tracked centre of `name` [m] whatever its state (a held item is often "lost":
        the hand hides it); raises ActionFailed when it was never tracked."""
        seen = self.poses.get(name) or self.last_poses.get(name)
        if seen is None:
            raise ActionFailed(f"{name!r} was never tracked")
        return np.asarray(seen[1].pose.position, dtype=float)

    async def _item(self, name: str, clock: PmeClock,
                    accept: Callable[[np.ndarray], np.ndarray | None] | None = None, what: str = "",
                    within_s: float | None = None) -> np.ndarray:
        """The latest tracked centre of `name` [m]; waits (perception time, up to `within_s`, by
        default `perception_timeout_s`) for a fresh one, one that `accept` takes when given (it maps
        a tracked centre to the centre to use, or None; `what` says what it asks for in the error)."""
        wait_s = float(self.params["perception_timeout_s"]) if within_s is None else within_s
        with clock.phase("perception"):
            deadline = time.monotonic() + wait_s
            last: np.ndarray | None = None
            while True:
                if (pose := self._latest(name)) is not None:
                    last = np.asarray(pose.pose.position, dtype=float)
                    centre = last if accept is None else accept(last)
                    if centre is not None:
                        return centre
                if time.monotonic() > deadline:
                    seen = "" if last is None else f" (last tracked at {np.round(last, 3).tolist()})"
                    raise ActionFailed(f"no fresh tracked pose of {name!r}{' ' + what if what else ''} within "
                                       f"{wait_s} s{seen}")
                await asyncio.sleep(0.02)

    def _held(self, item: str, side: str) -> np.ndarray:
        """Where a held item's centre is [m]: the hand's pose plus the offset seen at the grasp
        (proprioception: the hand hides much of a held item and its track drifts); an item this
        hand does not hold is where it was last tracked."""
        offset = self.hold_offsets.get(item) if self.holding.get(item) == side else self._recovered_hold(item, side)
        if offset is None:
            pose = self._latest(item)
            return np.asarray(pose.pose.position, dtype=float) if pose is not None else self._last_known(item)
        tool = self._tool(side)
        return tool[:3, 3] + tool[:3, :3] @ offset

    async def _recover_holds(self, clock: PmeClock) -> None:
        """Before an action, take every grasp the grounded state knows of that this executor does
        not (it was restarted): a restarted executor reached for the bottle without knowing the
        other hand held the cup, did not keep that hand still, and the torso's turn swung the cup
        60 cm and the robot fell. Waits up to `symbols_within_s` (the grounding's heartbeat is 1 s)
        for the first grounded state; without one (no grounding runs) nothing is recovered."""
        with clock.phase("perception"):
            deadline = time.monotonic() + float(self.params["symbols_within_s"])
            while not self.symbols and time.monotonic() < deadline:
                await asyncio.sleep(0.05)
        for item in self.world.items:
            for side in ("left", "right"):
                if item not in self.holding:
                    self._recovered_hold(item, side)

    def _recovered_hold(self, item: str, side: str) -> np.ndarray | None:
        """After a restart the executor does not remember its grasps: when the grounded state says
        this hand holds the item, assume the nominal side grasp (the item's centre below the
        grasp point) and remember it; None when the hand does not hold it."""
        arm = next((a for a, s in ARM_SIDES.items() if s == side), None)
        if arm is None or not self.symbols.get(f"(grasp {arm} {item})", False):
            return None
        self.hold_offsets[item], self.hold_rotations[item] = nominal_hold(ITEMS[item], side)
        self.holding[item] = side
        self.log.info("hold_recovered", item=item, side=side)
        return self.hold_offsets[item]

    async def _retrack(self, item: str, side: str) -> None:
        """Restart the tracker on an item at the pose the hand puts it (the tool pose plus the
        offset seen at the grasp): after a release the item is tracked again from where it was
        put."""
        offset = self.hold_offsets.get(item)
        if offset is None:
            return
        tool = self._tool(side)
        centre = tool[:3, 3] + tool[:3, :3] @ offset
        tilt = Rotation.from_matrix(tool[:3, :3] @ self.hold_rotations[item]).as_euler("xyz")
        try:
            await self.request(TRACK, TrackRequest(stamp=wall_stamp(), name=item, options={
                "initial": [*map(float, centre), *map(float, tilt)]}), timeout=3.0, expected=CommandAck)
            self.poses.pop(item, None)  # wait for a pose of the new track
        except BusError as exc:
            self.log.warning("retrack_failed", item=item, error=str(exc))

    def _remember_hold(self, item: str, side: str, centre: np.ndarray) -> None:
        self.hold_offsets[item], self.hold_rotations[item] = hold_in_tool(self._tool(side), centre)

    # -- motions -----------------------------------------------------------------------------------
    def _other_hand_holds(self, side: str) -> bool:
        """Whether the hand other than `side` holds an item (the torso carries it)."""
        return any(s != side for s in self.holding.values())

    async def _plan(self, side: str, kind: str | tuple[str, ...], target: np.ndarray, clock: PmeClock,
                    **extra: Any) -> ArmMotionPlan:
        """Plan with the motion kinds in order. While the other hand holds an item: first with that
        hand kept where it is (its arm makes up for the torso), then with the torso nearly still
        (the item is carried along), then free; a torso turn planned for one arm alone swung a held
        cup 25 cm and lowered it onto the table edge in sim trials. The table is then kept off the
        held item (unless `obstacles` is given): end to end, the free way of a reach for a slid
        bottle bent the torso and set the held cup down on the table; kept off the reaching arm
        too, that reach was refused 6.8 mm short."""
        kinds = (kind,) if isinstance(kind, str) else tuple(kind)
        ways: list[dict[str, Any]] = [{}]
        if self._other_hand_holds(side) and "obstacles" not in extra:
            extra.update(obstacles=True, obstacles_for="held")
        if self._other_hand_holds(side) and not extra.keys() & {"torso_weight", "hold_other_hand", "move_torso"}:
            ways = [{"hold_other_hand": True}, {"torso_weight": float(self.params["holding_torso_weight"])}, {}]
        refused: ActionFailed | None = None
        for way in ways:
            for k in kinds:
                try:
                    return await self._plan_once(side, k, target, clock, **way, **extra)
                except ActionFailed as exc:
                    refused = exc
                    self.log.info("plan_refused", side=side, kind=k, way=way, reason=str(exc))
        assert refused is not None
        raise refused

    def _obstacles(self) -> tuple[BoxShape, ...]:
        """The supports (the table top) as the IK's static obstacles."""
        out = []
        for name, support in self.world.supports.items():
            centre, half = support.box()
            out.append(BoxShape(name=name, pose=Pose(np.asarray(centre, dtype=float), np.array([0.0, 0.0, 0.0, 1.0])),
                                half_extents=np.asarray(half, dtype=float)))
        return tuple(out)

    def _held_shapes(self) -> tuple[HeldItemShape, ...]:
        """The items the hands hold, as the IK's collision bodies (their pose in the tool frame as
        the grasp measured it)."""
        shapes = []
        for item, side in self.holding.items():
            offset, rotation = self.hold_offsets.get(item), self.hold_rotations.get(item)
            if offset is None or rotation is None or item not in ITEMS:
                continue
            shapes.append(HeldItemShape(arm=side, name=item, radius_m=ITEMS[item].radius_m,
                                        half_height_m=ITEMS[item].half_height_m,
                                        in_tool=Pose(np.asarray(offset, dtype=float),
                                                     Rotation.from_matrix(rotation).as_quat())))
        return tuple(shapes)

    async def _plan_once(self, side: str, kind: str, target: np.ndarray, clock: PmeClock, obstacles: bool = False,
                         **extra: Any) -> ArmMotionPlan:
        with clock.phase("planning"):
            plan = await self.request(IK_PLAN, ArmMotionRequest(
                stamp=wall_stamp(), arm=side, kind=kind, target=_pose_msg(target),
                # slower while any hand holds an item: the other arm moves too when it keeps its hand
                # still (hold_other_hand), and a cup slipped out of it during the other arm's reach
                params={"speed": float(self.params["holding_speed" if self.holding else "speed"]),
                        **extra}, held=self._held_shapes(), obstacles=self._obstacles() if obstacles else ()),
                timeout=float(self.params["ik_timeout_s"]), expected=ArmMotionPlan)
        self.log.info("ik_plan", side=side, kind=kind, feasible=plan.feasible, residual_m=round(plan.residual_m, 4),
                      residual_rad=round(plan.residual_rad, 3), compute_s=round(plan.compute_time_s, 3),
                      **plan_speed(plan.times_s, plan.positions, self._joint_values(plan.names)))
        if not plan.feasible:
            raise ActionFailed(f"IK {kind} for the {side} arm is infeasible: {plan.reason}")
        return plan

    async def _send(self, plan: ArmMotionPlan, command_id: str, look_at: np.ndarray | None = None) -> float:
        """Command the plan's upper-body joints (the walking controller balances the legs itself);
        with `look_at` [m] (and `gaze` on) the head, in a trajectory of its own with the same
        times, keeps that point in the camera's view at every waypoint (`domain.execution.gaze`; a
        trajectory replaces every running one that shares a joint with it, so a head-only command,
        e.g. a restarted executor's first look, must not stop the arm)."""
        keep = [i for i, n in enumerate(plan.names) if n not in LEG_JOINTS and n not in talos.HEAD_JOINTS]
        heads = None
        if look_at is not None and self.params["gaze"]:
            heads = await self.run_blocking(gazes_along, self.robot, self._q(), plan.names, plan.positions,
                                            np.asarray(look_at, dtype=float))
        ack = await self.request(K.ROBOT_TRAJECTORY, JointTrajectoryCommand(
            stamp=wall_stamp(), command_id=command_id, names=tuple(plan.names[i] for i in keep), times_s=plan.times_s,
            positions=np.asarray(plan.positions)[:, keep]), timeout=5.0, expected=CommandAck)
        if not ack.accepted or ack.ends_at_s is None:
            raise ActionFailed(f"robot refused trajectory {command_id}: {ack.detail}")
        if heads is not None:
            gaze = await self.request(K.ROBOT_TRAJECTORY, JointTrajectoryCommand(
                stamp=wall_stamp(), command_id=f"gaze-{command_id}", names=talos.HEAD_JOINTS, times_s=plan.times_s,
                positions=heads), timeout=5.0, expected=CommandAck)
            if not gaze.accepted:  # the arm moves anyway; the item may leave the view
                self.log.warning("gaze_refused", command_id=command_id, detail=gaze.detail)
        return float(ack.ends_at_s)

    async def _wait_until(self, sim_time_s: float, clock: PmeClock) -> None:
        with clock.phase("execution"):
            while self._sim_time() < sim_time_s:
                await asyncio.sleep(0.02)

    async def _look_at(self, point: np.ndarray, clock: PmeClock) -> None:
        """Turn the head to centre `point` [m] in the camera's view from where the body is, and wait
        until it has (and `look_settle_s` more, for fresh images); nothing when `gaze` is off."""
        if not self.params["gaze"]:
            return
        head = await self.run_blocking(gaze_at, self.robot, self._q(), np.asarray(point, dtype=float))
        with clock.phase("perception"):
            ack = await self.request(K.ROBOT_TRAJECTORY, JointTrajectoryCommand(
                stamp=wall_stamp(), command_id="look-at", names=talos.HEAD_JOINTS, times_s=np.array([0.5]),
                positions=head[None, :]), timeout=5.0, expected=CommandAck)
            if ack.accepted and ack.ends_at_s is not None:
                while self._sim_time() < float(ack.ends_at_s) + float(self.params["look_settle_s"]):
                    await asyncio.sleep(0.05)

    async def _move(self, plan: ArmMotionPlan, command_id: str, clock: PmeClock, look_at: np.ndarray | None = None) -> None:
        with clock.phase("execution"):
            ends = await self._send(plan, command_id, look_at)
        await self._wait_until(ends + float(self.params["settle_s"]), clock)

    async def _grip(self, side: str, close: bool, clock: PmeClock) -> None:
        with clock.phase("execution"):
            ack = await self.request(K.ROBOT_GRIPPER, GripperCommand(stamp=wall_stamp(), command_id=f"grip-{side}",
                                                                     side=side, close=close),
                                     timeout=5.0, expected=CommandAck)
        await self._wait_until(float(ack.ends_at_s or self._sim_time()) + 0.2, clock)

    # -- actions -----------------------------------------------------------------------------------
    def _viewer_xy(self) -> np.ndarray:
        if self.base is None:
            raise ActionFailed("no odometry yet")
        return np.asarray(self.base.pose.position[:2], dtype=float)

    async def _follow(self, a: ReachGrasp, side: str, target_of, stage: str, clock: PmeClock,
                      feedback: FeedbackParams, centre: np.ndarray, replans: int,
                      **extra: Any) -> tuple[np.ndarray, np.ndarray, int]:
        """Approach `target_of(centre)` and follow the tracked item while moving: re-plan from the
        latest tracked pose when it moved beyond the threshold. Returns the target reached for,
        the item centre it was planned for, and the re-plans done. `extra` goes to every IK call."""
        target = target_of(centre)
        # straight, else through joint space: to the pre-grasp pose the straight line is often
        # blocked by the body or the other arm; the last 10 cm straight in stalled 4.5 mm short of
        # the IK's 3 mm acceptance once (between two poses this near, the joint-space motion is
        # nearly straight too)
        kinds = ("approach", "reach")
        try:
            plan = await self._plan(side, kinds, target, clock, **extra)
        except ActionFailed as exc:
            if stage != "pregrasp":
                # once more from where the balancing body is a moment later: the straight-in motion
                # was refused once in an undisturbed grasp (no convergence, 53 mm off), and the same
                # action dispatched again planned it: the slid test then saw a task-level replan
                self.log.info("plan_retry", item=a.item, stage=stage, reason=str(exc))
                await self._wait_until(self._sim_time() + float(self.params["settle_s"]), clock)
                plan = await self._plan(side, kinds, target, clock, **extra)
            else:
                self.log.info("approach_from_home", item=a.item, reason=str(exc))
                await self._go_home(side, clock)  # from where the arm is every way passes the body
                plan = await self._plan(side, kinds, target, clock, **extra)
        with clock.phase("execution"):
            ends = await self._send(plan, f"{stage}-{a.item}", look_at=centre)
        not_standing = 0
        while self._sim_time() < ends:
            with clock.phase("execution"):
                await asyncio.sleep(feedback.period_s)
            latest = self._latest(a.item)
            if latest is None:
                continue
            now = self._standing(a, latest.pose.position)
            if now is None:  # not a pose of the item where it stands: not followed (the on-condition
                # (on item support) is the grounding's to judge; a track sliding off the bottle was followed once)
                self._not_standing(a, latest.pose.position, stage, first=not_standing == 0)
                not_standing += 1
                continue
            if target_moved(centre, now, feedback, replans):
                self.log.info("replan_reach", item=a.item, stage=stage, moved_m=round(float(np.linalg.norm(now - centre)), 3),
                              replans=replans + 1, tracked=np.round(np.asarray(latest.pose.position, dtype=float), 3).tolist(),
                              state=latest.state)
                moved = translated(target, now - centre)  # the same grasp, moved with the item
                replans += 1
                try:
                    plan = await self._plan(side, kinds, moved, clock, **extra)
                except ActionFailed as exc:  # keep going where it was going; the next look may do
                    self.log.info("replan_refused", item=a.item, stage=stage, reason=str(exc))
                    continue
                target, centre = moved, now
                with clock.phase("execution"):
                    ends = await self._send(plan, f"{stage}-{a.item}-{replans}", look_at=now)
                self.counters["local_replans"] += 1
        await self._wait_until(ends + float(self.params["settle_s"]), clock)
        return target, centre, replans

    def _standing(self, a: ReachGrasp, position: np.ndarray) -> np.ndarray | None:
        """A tracked centre [m] of the item to grasp, its height from the support it stands on; None
        when the tracked height is more than `standing_within_m` off standing there."""
        return standing_on(np.asarray(position, dtype=float), ITEMS[a.item], self.world.supports[a.support].top_z,
                           float(self.params["standing_within_m"]))

    async def _standing_item(self, a: ReachGrasp, clock: PmeClock) -> np.ndarray:
        """The tracked centre [m] of the item to grasp standing on its support, looked at first;
        when no track of it stands there within `redetect_after_s`, the tracker starts over on it
        from a first view near where it should be: a track that had slid into the table while the
        head looked elsewhere stayed there, and the reach was refused three times."""
        accept, what = (lambda c: self._standing(a, c)), f"standing on {a.support}"
        look = self._where_to_look(a)
        await self._look_at(look, clock)  # the item in view before its pose is taken
        try:
            return await self._item(a.item, clock, accept, what, within_s=float(self.params["redetect_after_s"]))
        except ActionFailed as exc:
            self.log.info("redetect", item=a.item, near=np.round(look, 3).tolist(), reason=str(exc))
            self.counters["redetections"] += 1
            try:
                await self.request(TRACK, TrackRequest(stamp=wall_stamp(), name=a.item, options={
                    "near": [float(v) for v in look]}), timeout=5.0, expected=CommandAck)
            except BusError as bus_error:
                raise ActionFailed(f"{exc}; the tracker did not start over on it: {bus_error}") from bus_error
            self.poses.pop(a.item, None)  # wait for a pose of the new track
        return await self._item(a.item, clock, accept, what)

    async def _look_at_unheld(self) -> None:
        """After an action, turn the head (not waiting for it) toward the items no hand holds, where
        they stand (their latest tracked pose standing on a support, else where they were expected,
        `track`): looking at the item reached for, the others can leave the view, and a track that
        sees nothing drifts; the bottle's rose 7 cm while the cup was grasped, the grounding took it
        off the table, and with no plan the robot waited, the head still turned to the cup."""
        if not self.params["gaze"]:
            return
        points = [p for name in self.world.items if name not in self.holding
                  if (p := self._standing_anywhere(name)) is not None]
        if not points:
            return
        try:
            head = await self.run_blocking(gaze_at, self.robot, self._q(), np.mean(points, axis=0))
            await self.request(K.ROBOT_TRAJECTORY, JointTrajectoryCommand(
                stamp=wall_stamp(), command_id="look-unheld", names=talos.HEAD_JOINTS, times_s=np.array([0.5]),
                positions=head[None, :]), timeout=5.0, expected=CommandAck)
        except (ActionFailed, BusError, DomainError) as exc:
            self.log.info("look_skipped", reason=str(exc))

    def _standing_anywhere(self, name: str) -> np.ndarray | None:
        """Where an item not held stands [m]: its latest tracked centre if that stands on a support,
        else where it was expected (`track`); None when neither is known."""
        latest = self._latest(name)
        if latest is not None and name in ITEMS:
            for support in self.world.supports.values():
                centre = standing_on(np.asarray(latest.pose.position, dtype=float), ITEMS[name], support.top_z,
                                     float(self.params["standing_within_m"]))
                if centre is not None:
                    return centre
        return self._expected(name)

    def _where_to_look(self, a: ReachGrasp) -> np.ndarray:
        """Where the item to grasp is thought to stand [m]: its latest tracked pose if that stands on
        the support, else where it was expected (`track`), else where it was last tracked."""
        latest = self._latest(a.item)
        standing = self._standing(a, latest.pose.position) if latest is not None else None
        if standing is not None:
            return standing
        expected = self._expected(a.item)
        return expected if expected is not None else self._last_known(a.item)

    def _expected(self, name: str) -> np.ndarray | None:
        """Where an item was expected to stand [m] (`track`), None when not given."""
        expected = dict(self.params["track"]).get(name)
        return None if expected is None else np.asarray(expected, dtype=float)

    def _not_standing(self, a: ReachGrasp, position: np.ndarray, stage: str, first: bool = True) -> None:
        """Count a tracked pose of the item to grasp that is not standing on its support (log the
        first of a motion)."""
        self.counters["tracks_not_standing"] += 1
        if first:
            self.log.info("track_not_standing", item=a.item, support=a.support, stage=stage,
                          tracked=np.round(np.asarray(position, dtype=float), 3).tolist())

    async def _go_home(self, side: str, clock: PmeClock) -> None:
        """Bring the arm (and the torso, unless the other hand holds an item the torso carries) back
        to the start posture, the other arm staying put."""
        if self.home is None:
            raise ActionFailed("no start posture known")
        torso = not self._other_hand_holds(side)
        names = tuple(n for n in self.home if (torso and n in talos.TORSO_JOINTS) or n in talos.ARM_JOINTS[side])
        with clock.phase("execution"):
            ack = await self.request(K.ROBOT_TRAJECTORY, JointTrajectoryCommand(
                stamp=wall_stamp(), command_id=f"home-{side}", names=names, times_s=np.array([2.0]),
                positions=np.array([[self.home[n] for n in names]])), timeout=5.0, expected=CommandAck)
        await self._wait_until(float(ack.ends_at_s or self._sim_time()) + float(self.params["settle_s"]), clock)

    def _closure(self, side: str) -> float:
        """The gripper's closure 0..1 from the joint encoders (1: closed on nothing)."""
        if self.joints is None:
            raise ActionFailed("no joint state yet")
        names = list(self.joints.names)
        joint = talos.GRIPPER_JOINTS[side]
        if joint not in names:
            raise ActionFailed(f"no {joint} in the joint state")
        return talos.gripper_closure(float(self.joints.position[names.index(joint)]))

    async def _forget_holds(self, side: str, clock: PmeClock) -> None:
        """Before a grasp: whatever this hand was taken to hold, it does not (the controller asks
        for the grasp because the grounded state says so): forget it, and open the gripper if it
        is closed (a grasp that closed on nothing, then dispatched again)."""
        for item in [i for i, s in self.holding.items() if s == side]:
            self.holding.pop(item)
            self.log.info("hold_forgotten", item=item, side=side)
        if self._closure(side) > 0.1:
            await self._grip(side, False, clock)

    async def _stand_at(self, support: str, clock: PmeClock) -> str:
        """Walk to the stand location of `support` unless the robot is there; says what was walked."""
        try:
            steps, goal = await self.stand.walk_to(self.world.supports[support], self.walk_params,
                                                   lambda: clock.phase("perception"), lambda: clock.phase("planning"), lambda: clock.phase("execution"))
        except WalkFailed as exc:
            raise ActionFailed(str(exc)) from exc
        if not steps:
            return ""
        self.counters["walks"] += 1
        self.log.info("walked", support=support, steps=steps, goal=np.round(goal, 3).tolist(),
                      base=np.round(self._planar_base(), 3).tolist())
        return f"walked {steps} steps to {support}; "

    async def _reach_grasp(self, a: ReachGrasp, clock: PmeClock) -> str:
        side, item = ARM_SIDES[a.arm], ITEMS[a.item]
        walked = await self._stand_at(a.support, clock)
        await self._forget_holds(side, clock)
        feedback = FeedbackParams(float(self.params["replan_threshold_m"]), int(self.params["max_replans"]),
                                  float(self.params["feedback_period_s"]))
        back = float(self.params["pregrasp_m"])
        centre = await self._standing_item(a, clock)
        grasp = side_grasp(centre, item, side, self._viewer_xy())
        # stand off along the approach: a hand 1.5 cm too deep, low or aside pushed the bottle over
        # (sim trials), one 1.5 cm short of the centre held it; tool +z points back along the approach
        grasp = translated(grasp, grasp[:3, 2] * float(dict(self.params["grasp_standoff_m"]).get(a.item, 0.0)))
        offset = grasp[:3, 3] - centre  # the grasp point relative to the item's centre

        def pregrasp(c: np.ndarray) -> np.ndarray:
            g = translated(grasp, c + offset - grasp[:3, 3])
            return translated(g, g[:3, 2] * back)  # tool +z points back along the approach

        # stage 1: to the pre-grasp pose; the hand lands a few cm off (the walker balances with its
        # legs), so a plan a few mm short is taken (one stalled 3.4 mm short of the IK's 3 mm and the
        # reach began with a trip home)
        pre, centre, replans = await self._follow(a, side, pregrasp, "pregrasp", clock, feedback, centre, 0,
                                                  accept_position_m=float(self.params["pregrasp_accept_m"]))
        # what moved less than the re-plan threshold since the last re-plan (the end of a slide) is
        # taken up here, while the hand is still clear of the item: a slid bottle's last 2.8 cm left
        # the fingers closing beside it
        latest = self._latest(a.item)
        if latest is not None:
            now = self._standing(a, latest.pose.position)
            if now is not None and retarget(centre, now, float(self.params["retarget_above_m"]), 2 * feedback.threshold_m):
                self.log.info("pregrasp_retarget", item=a.item, moved_m=round(float(np.linalg.norm(now - centre)), 3))
                centre, pre = now, pregrasp(now)
        aim = pre
        for k in range(int(self.params["corrections"])):  # servo the hand onto the pre-grasp pose
            error = self._tool(side)[:3, 3] - pre[:3, 3]
            self.log.info("pregrasp_correction", item=a.item, step=k, error_m=np.round(error, 3).tolist())
            if float(np.linalg.norm(error)) < float(self.params["correct_below_m"]):
                break
            aim = translated(aim, -error * float(self.params["compensation"]))  # aim off by what is missing
            try:  # again from where the hand and the balancing body are now: the IK starts from the real state
                plan = await self._plan(side, "approach", aim, clock)
            except ActionFailed as exc:
                self.log.info("correction_skipped", reason=str(exc))
                break
            await self._move(plan, f"correct-{a.item}-{k}", clock, look_at=centre)
        shift = aim[:3, 3] - pre[:3, 3] - (self._tool(side)[:3, 3] - pre[:3, 3])  # the offset that lands the hand
        shift = shift * float(self.params["compensation"])
        off = self._tool(side)[:3, 3] - pre[:3, 3]
        self.log.info("pregrasp_error", item=a.item, error_m=np.round(off, 3).tolist())
        if float(np.linalg.norm(off)) > float(self.params["pregrasp_abort_m"]):
            # straight in from far off, the hand sweeps through the item: once from the start
            # posture (the reach's motion had been cut short), and the bottle was knocked over
            raise ActionFailed(f"the {side} hand is {float(np.linalg.norm(off)) * 1e3:.0f} mm off the pre-grasp pose of "
                               f"{a.item} (more than pregrasp_abort_m {self.params['pregrasp_abort_m']} m): not reaching in")
        # stage 2: straight in to the grasp; no more following: near the hand, an item that moves is
        # one the fingers push, and chasing it pushes it further
        _, centre, replans = await self._follow(
            a, side, lambda c: translated(grasp, c + offset - grasp[:3, 3] + shift),
            "grasp", clock, FeedbackParams(feedback.threshold_m, replans, feedback.period_s), centre, replans)
        at = translated(grasp, centre + offset - grasp[:3, 3])
        for k in range(int(self.params["grasp_corrections"])):  # servo the open hand onto the grasp point
            error = self._tool(side)[:3, 3] - at[:3, 3]
            self.log.info("grasp_correction", item=a.item, step=k, error_m=np.round(error, 3).tolist())
            if float(np.linalg.norm(error)) < float(self.params["grasp_correct_below_m"]):
                break
            try:
                plan = await self._plan(side, "reach", at, clock)
            except ActionFailed as exc:
                self.log.info("correction_skipped", reason=str(exc))
                break
            await self._move(plan, f"correct-grasp-{a.item}-{k}", clock, look_at=centre)
        miss = float(np.linalg.norm(self._tool(side)[:3, 3] - (centre + offset)))
        await self._grip(side, True, clock)
        closure = self._closure(side)
        if closure >= float(self.params["empty_closure"]):
            await self._let_go(side, clock)
            raise ActionFailed(f"the {side} gripper closed on nothing (closure {closure:.2f}; hand {miss * 1e3:.0f} mm "
                               f"from the grasp point): {a.item} was not between the fingers")
        self._remember_hold(a.item, side, centre)  # the hand now hides much of the item from the camera
        self.holding[a.item] = side
        plan = await self._plan(side, "reach", lifted(self._tool(side), float(self.params["settle_lift_m"])), clock)
        await self._move(plan, f"settle-{a.item}", clock)
        closure = self._closure(side)
        if closure >= float(self.params["empty_closure"]):  # the item slipped out in the lift (make demo, once)
            self.holding.pop(a.item, None)
            await self._let_go(side, clock)
            raise ActionFailed(f"{a.item} slipped out of the {side} gripper in the settle lift (closure {closure:.2f}; "
                               f"hand {miss * 1e3:.0f} mm from the grasp point)")
        return (f"{walked}grasped {a.item} with the {side} hand at {np.round(centre, 3).tolist()} (hand {miss * 1e3:.0f} mm "
                f"from the grasp point) after {replans} re-plans")

    async def _pick(self, a: Pick, clock: PmeClock) -> str:
        side = ARM_SIDES[a.arm]
        self.picked_from[a.item] = self._held(a.item, side)
        refused: list[str] = []
        for height in (float(self.params["lift_m"]), *(float(h) for h in self.params["lift_fallback_m"])):
            try:
                plan = await self._plan(side, "reach", lifted(self._tool(side), height), clock)
            except ActionFailed as exc:  # a body bent far over (torso and elbow at their limits) lifts less
                refused.append(f"{height} m: {exc}")
                continue
            await self._move(plan, f"pick-{a.item}", clock)
            return f"lifted {a.item} by {height} m"
        raise ActionFailed(f"no lift of {a.item} was feasible: {'; '.join(refused)}")

    async def _reach_put(self, a: ReachPut, clock: PmeClock) -> str:
        side, item = ARM_SIDES[a.arm], ITEMS[a.item]
        walked = await self._stand_at(a.support, clock)
        centre = self._held(a.item, side)
        support = self.world.supports[a.support]
        goal = self.picked_from.get(a.item, centre).copy()
        goal[2] = support.top_z + item.half_height_m + 0.005
        plan = await self._plan(side, "reach", translated(self._tool(side), goal - centre), clock)
        await self._move(plan, f"put-{a.item}", clock)
        return f"{walked}put {a.item} on {a.support} at {np.round(goal, 3).tolist()}"

    async def _release(self, a: Release, clock: PmeClock) -> str:
        side = ARM_SIDES[a.arm]
        await self._grip(side, False, clock)
        await self._retrack(a.item, side)
        self.holding.pop(a.item, None)
        await self._withdraw(side, clock)
        return f"released {a.item}"

    async def _let_go(self, side: str, clock: PmeClock) -> None:
        """A grasp that holds nothing: open the gripper and take the open hand out of where the
        item was, before the retry."""
        await self._grip(side, False, clock)
        await self._withdraw(side, clock)

    async def _withdraw(self, side: str, clock: PmeClock) -> None:
        """The hand `withdraw_m` straight back along its approach (tool +z points back along it)."""
        tool = self._tool(side)
        plan = await self._plan(side, "reach", translated(tool, tool[:3, 2] * float(self.params["withdraw_m"])), clock)
        await self._move(plan, f"withdraw-{side}", clock)

    def _in_base(self, forward_m: float, left_m: float) -> np.ndarray:
        """A point [m] (x, y) given in the robot's heading from its base (odometry)."""
        if self.base is None:
            raise ActionFailed("no odometry yet")
        return in_heading(self.base.pose.position, self.base.pose.orientation, forward_m, left_m)

    def _shoulder(self, side: str) -> np.ndarray:
        """Where a hand's shoulder stands (x, y) [m]: a held item is turned to be held from there."""
        y = float(self.params["shoulder_y_m"])
        return self._in_base(0.0, y if side == "left" else -y)

    def _pour_turned_from(self, side: str) -> np.ndarray:
        """The point (x, y) [m] the pour hand's approach is turned away from as it holds the bottle
        upright for the pour: `pour_turned_from_m` (forward, left of the base; mirrored for the
        right hand), farther out than the shoulder so that the hand points across the body and the
        forearm's roll takes the tilt (turned from the shoulder the wrist was bent to its limit
        and the tilt was refused ~9 deg short; bench/pour_turn.py)."""
        forward, left = (float(v) for v in self.params["pour_turned_from_m"])
        return self._in_base(forward, left if side == "left" else -left)

    def _hold_of(self, item: str, side: str) -> tuple[np.ndarray, np.ndarray]:
        """The grasp of a held item: its centre and upright axes in the tool frame."""
        self._held(item, side)  # recovers the grasp from the grounded state after a restart
        if self.holding.get(item) != side or item not in self.hold_rotations:
            raise ActionFailed(f"the {side} hand does not hold {item!r}")
        return self.hold_offsets[item], self.hold_rotations[item]

    async def _plan_tilt(self, pour_side: str, bottle_item: str, cup_centre: np.ndarray, clock: PmeClock) -> ArmMotionPlan:
        """The IK pour path tilting the held bottle toward `cup_centre` [m] from where the hand has
        it now (the other hand kept, the table an obstacle); raises ActionFailed when refused."""
        upright, bottle = self._tool(pour_side), self._held(bottle_item, pour_side)
        _, pivot, axis = tilted_top(upright, bottle, ITEMS[bottle_item], cup_centre - bottle,
                                    float(self.params["pour_tilt_rad"]), float(self.params["pour_pivot_up_m"]))
        return await self._plan_once(pour_side, "pour", translated(upright, pivot - upright[:3, 3]), clock,
                                     tilt_axis=[float(v) for v in axis], tilt_rad=float(self.params["pour_tilt_rad"]),
                                     lift_m=0.0, accept_position_m=float(self.params["pour_accept_m"]),
                                     accept_rotation_rad=float(self.params["pour_accept_rad"]),
                                     hold_other_hand=True, obstacles=True)

    async def _pour(self, a: Pour, clock: PmeClock) -> str:
        """The bottle hand to an upright placement for the first feasible spot of `pour_spots`, the
        cup under where the tilted bottle's top will be, the tilt (each with the other hand kept still), a
        hold, and back upright. Spots are the cup's centre (forward, left of the base [m], height
        [m]) for the bottle in the left hand; mirrored for the right."""
        pour_side, hold_side = ARM_SIDES[a.pour_arm], ARM_SIDES[a.hold_arm]
        source, target = ITEMS[a.from_item], ITEMS[a.to_item]
        bottle_grasp, cup_grasp = self._hold_of(a.from_item, pour_side), self._hold_of(a.to_item, hold_side)
        tilt, clearance = float(self.params["pour_tilt_rad"]), float(self.params["pour_clearance_m"])
        pivot_up = float(self.params["pour_pivot_up_m"])
        mirror = 1.0 if pour_side == "left" else -1.0
        still = {"hold_other_hand": True, "obstacles": True}  # from the cup's placement on, each hand keeps the other
        refused: list[str] = []
        for k, (forward, left, height) in enumerate(self.params["pour_spots"]):
            spot = np.append(self._in_base(float(forward), mirror * float(left)), float(height))
            side = mirror * heading_axes(self.base.pose.orientation)[1]  # the bottle on its hand's side
            try:
                tool = bottle_placement(spot, self._pour_turned_from(pour_side), *bottle_grasp, source, target, side, tilt,
                                        clearance, pivot_up)
                # the cup goes under where the bottle ends, so a placement a little short serves: all
                # five spots were once refused 8-13 mm short, and the same pour dispatched again passed
                plan = await self._plan(pour_side, HELD_MOVE, tool, clock, obstacles=True,
                                        accept_position_m=float(self.params["pour_accept_m"]))
                await self._move(plan, f"pour-bottle-{a.from_item}-{k}", clock)
                # the cup under the top of the bottle where the hand has it now
                bottle = self._held(a.from_item, pour_side)
                top, _, _ = tilted_top(self._tool(pour_side), bottle, source, spot - bottle, tilt, pivot_up)
                cup_centre = cup_spot(top, target, clearance)
                cup_before = self._tool(hold_side)
                cup_tool = upright_hold_tool(cup_centre, self._shoulder(hold_side), *cup_grasp)
                plan = await self._plan(hold_side, HELD_MOVE, cup_tool, clock, **still)
                await self._move(plan, f"pour-cup-{a.to_item}-{k}", clock)
                upright = self._tool(pour_side)
                try:
                    plan = await self._plan_tilt(pour_side, a.from_item, self._held(a.to_item, hold_side), clock)
                except (ActionFailed, DomainError):
                    # the cup out of the bottle's way before the next spot: moving on, the bottle was once
                    # knocked out of the fingers against the cup under it (the tilt planned before the cup
                    # moved, to spare that motion, was refused where the tilt after it was not)
                    back = await self._plan(hold_side, HELD_MOVE, cup_before, clock, **still)
                    await self._move(back, f"pour-cup-back-{a.to_item}-{k}", clock)
                    raise
            except (ActionFailed, DomainError) as exc:
                refused.append(f"spot {k}: {exc}")
                self.log.info("pour_spot_refused", spot=k, reason=str(exc))
                continue
            await self._move(plan, f"pour-tilt-{a.from_item}", clock)
            await self._wait_until(self._sim_time() + float(self.params["pour_hold_s"]), clock)
            back = await self._plan(pour_side, HELD_MOVE, upright, clock, **still)
            await self._move(back, f"pour-back-{a.from_item}", clock)
            cup = self._held(a.to_item, hold_side)
            return f"poured {a.from_item} into {a.to_item} over {np.round(cup, 3).tolist()} (spot {k})"
        raise ActionFailed(f"no pour spot was feasible: {'; '.join(refused)}")


if __name__ == "__main__":
    main_for(ExecutorActor)
