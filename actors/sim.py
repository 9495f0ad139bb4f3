"""The sim actor: the robot's low-level process. It runs the MuJoCo world (`sim.world.LiveSim`)
paced to the wall clock (a speed factor for tests), publishes the sensor streams at their rates,
the walking controller's breakpoints, landed steps and odometry, and the ground truth (on
sim/truth/** only), and serves the robot interface and the disturbances.

One worker thread owns the world: every world call goes through `in_sim`, so commands are
applied between two physics chunks and the event loop keeps serving while physics runs.
"""

from __future__ import annotations

import asyncio
import dataclasses
import time
from concurrent.futures import ThreadPoolExecutor
from typing import Any, ClassVar

import numpy as np

from actors.base import Actor
from actors.runner import main_for
from bus import keys as K
from bus.session import Publisher, wall_stamp
from domain.messages import (
    CommandAck,
    Disturbance,
    DisturbanceAck,
    ErrorReply,
    GripperCommand,
    JointTrajectoryCommand,
    LandedStep,
    Pose,
    PoseStamped,
    RobotHealth,
    SimTruth,
    StopCommand,
    WalkCommand,
    WalkPhase,
)
from domain.robot import talos
from sim.errors import SimError
from sim.world import SimWorld
from sim.world.live import LiveSim
from sim.world.world import GRIPPER_CLOSED_RAD, GRIPPER_OPEN_RAD

HIGH_RATE = {"sensor/joint_state", "sensor/imu", "sensor/raw/head_camera", "sensor/raw/laser"}


def quaternion_xyzw(rotation: np.ndarray) -> np.ndarray:
    """Unit quaternion (x, y, z, w) of a rotation matrix."""
    from scipy.spatial.transform import Rotation

    return Rotation.from_matrix(rotation).as_quat()


def homogeneous(position: np.ndarray, rotation: np.ndarray) -> np.ndarray:
    t = np.eye(4)
    t[:3, :3] = rotation
    t[:3, 3] = position
    return t


class SimActor(Actor):
    """The simulated TALOS and its world; see the module docstring and docs/keys.md."""

    DEFAULT_PARAMS: ClassVar[dict[str, Any]] = {
        "scene": "flat",
        "seed": 0,
        "robot_start": [],
        "speed": 1.0,
        "controller": "walking",
        "rates": {},
        "odometry_hz": 50.0,
        "health_hz": 1.0,
        "period_s": 0.004,
    }

    async def setup(self) -> None:
        self.pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="sim")
        self.live, self.walker = await self.in_sim(self._build)
        self.pubs: dict[str, Publisher] = {}
        self._phase = self.publisher(K.WALK_PHASE)
        self._landed = self.publisher(K.LANDED_STEP)
        self._odometry = self.publisher(K.ODOMETRY, high_rate=True)
        self._health = self.publisher(K.SENSOR_HEALTH)
        self._truth = self.publisher(K.SIM_TRUTH.format(what="world"))
        self.serve(K.SIM_DISTURB, Disturbance, self._disturb)
        self.serve(K.ROBOT_TRAJECTORY, JointTrajectoryCommand, self._trajectory)
        self.serve(K.ROBOT_GRIPPER, GripperCommand, self._gripper)
        self.serve(K.ROBOT_WALK, WalkCommand, self._walk)
        self.serve(K.ROBOT_STOP, StopCommand, self._stop_robot)
        self._next_odometry = 0.0
        self._next_health = 0.0
        self.spawn(self._run(), name="physics")

    async def shutdown(self) -> None:
        self.pool.shutdown(wait=True, cancel_futures=True)

    async def in_sim(self, fn, *args):  # type: ignore[no-untyped-def]
        """Run `fn(*args)` on the world's thread."""
        return await asyncio.get_running_loop().run_in_executor(self.pool, fn, *args)

    def _build(self) -> tuple[LiveSim, Any]:
        start = [float(v) for v in self.params["robot_start"]]
        world = SimWorld(scene=str(self.params["scene"]), seed=int(self.params["seed"]),
                         robot_start=(start[0], start[1], start[2]) if len(start) == 3 else None)
        walker = None
        if self.params["controller"] == "walking":
            from sim.walking.controller import WalkingController

            x, y, yaw = (start if len(start) == 3 else [float(v) for v in world.scene.robot_start])[:3]
            walker = WalkingController(start_pose=(x, y, yaw))  # odometry starts where the robot was put
            world.set_controller(walker)
        live = LiveSim(world)
        live.pacer.set_speed(float(self.params["speed"]), world.time, time.time())
        for stream, rate in dict(self.params["rates"]).items():
            live.set_rate(stream, float(rate))
        return live, walker

    # -- the physics loop --------------------------------------------------------------------------
    async def _run(self) -> None:
        period = float(self.params["period_s"])
        while True:
            started = time.monotonic()
            pairs, events, landed, odometry, health, truth = await self.in_sim(self._advance)
            for topic, msg in pairs:
                if topic.startswith("sim/truth/") or topic in HIGH_RATE or topic.startswith("sensor/"):
                    self._pub(topic).put(msg)
            for event in events:
                self._phase.put(WalkPhase(stamp=wall_stamp(event.time_s), phase=event.kind, step_index=event.step_index,
                                          support=event.support or "both", time_s=event.time_s))
            for step in landed:
                self._landed.put(LandedStep(
                    stamp=wall_stamp(step.time_s), step_index=step.step_index, side=step.side,
                    planned=homogeneous(step.planned_position, step.planned_rotation),
                    actual=homogeneous(step.actual_position, step.actual_rotation),
                    tilt_rad=float(step.normal_error_rad),
                    height_error_m=float(step.actual_position[2] - step.planned_position[2])))
            if odometry is not None:
                self._odometry.put(odometry)
            if health is not None:
                self._health.put(health)
            if truth is not None:
                self._truth.put(truth)
            self.counters["chunks"] += 1
            await asyncio.sleep(max(0.0, period - (time.monotonic() - started)))

    def _pub(self, topic: str) -> Publisher:
        if topic not in self.pubs:
            self.pubs[topic] = self.publisher(topic, high_rate=topic in HIGH_RATE)
        return self.pubs[topic]

    def _advance(self) -> tuple[list, list, list, PoseStamped | None, RobotHealth | None, SimTruth | None]:
        live = self.live
        world = live.world
        pairs = live.advance(time.time())
        events = self.walker.take_events() if self.walker else []
        landed = self.walker.take_landed() if self.walker else []
        odometry = health = truth = None
        now = world.time
        if self.walker and now >= self._next_odometry:
            self._next_odometry = now + 1.0 / float(self.params["odometry_hz"])
            position, rotation = self.walker.base_pose()
            odometry = PoseStamped(stamp=wall_stamp(now), frame="odom", child=talos.BASE_FRAME,
                                   pose=Pose(position, quaternion_xyzw(rotation)))
        if now >= self._next_health:
            self._next_health = now + 1.0 / float(self.params["health_hz"])
            reading = world.health()
            health = RobotHealth(stamp=wall_stamp(now), names=talos.ACTUATED_JOINTS,
                                 temperature_c=np.asarray(reading.temperatures_c),
                                 encoder_difference_rad=np.asarray(reading.encoder_difference),
                                 battery_v=float(reading.battery_voltage_v))
            t = world.truth()
            truth = SimTruth(stamp=wall_stamp(now), base=Pose(np.array(t.base.position), np.array(t.base.orientation)),
                             objects={n: Pose(np.array(p.position), np.array(p.orientation)) for n, p in t.objects.items()},
                             contacts=tuple(sorted({f"{c.body1}|{c.body2}" for c in t.contacts})),
                             frames={n: Pose(np.array(p.position), np.array(p.orientation)) for n, p in t.frames.items()})
        return pairs, events, landed, odometry, health, truth

    # -- services ----------------------------------------------------------------------------------
    async def _guard(self, service: str, fn, *args):  # type: ignore[no-untyped-def]
        try:
            return await self.in_sim(fn, *args)
        except SimError as exc:
            self.counters["commands_rejected"] += 1
            return ErrorReply(stamp=wall_stamp(), code="bad_request", message=str(exc), service=service)

    async def _disturb(self, request: Disturbance) -> DisturbanceAck | ErrorReply:
        def apply() -> DisturbanceAck:
            ack = self.live.world.disturb(request.kind, **request.args)
            return DisturbanceAck(stamp=wall_stamp(ack.time_s), kind=ack.kind, target=ack.target, time_s=ack.time_s,
                                  until_s=ack.until_s, summary=ack.summary, args=dict(request.args))

        return await self._guard(K.SIM_DISTURB, apply)

    async def _trajectory(self, cmd: JointTrajectoryCommand) -> CommandAck | ErrorReply:
        def apply() -> CommandAck:
            world = self.live.world
            times = np.asarray(cmd.times_s) / cmd.speed_scale
            if self.walker is not None:
                world.check_trajectory(list(cmd.names), times, np.asarray(cmd.positions))  # limits, times, names
                self.walker.move_joints(list(cmd.names), np.asarray(cmd.positions), times=times)
                ends = world.time + float(times[-1]) if len(times) else world.time
            else:
                ends = world.command_trajectory(list(cmd.names), times, np.asarray(cmd.positions))
            return CommandAck(stamp=wall_stamp(world.time), command_id=cmd.command_id, accepted=True,
                              detail=f"{len(cmd.names)} joints, {len(times)} waypoints", ends_at_s=ends)

        return await self._guard(K.ROBOT_TRAJECTORY, apply)

    async def _gripper(self, cmd: GripperCommand) -> CommandAck | ErrorReply:
        def apply() -> CommandAck:
            world = self.live.world
            if self.walker is not None:
                self.walker.set_gripper(cmd.side, GRIPPER_CLOSED_RAD if cmd.close else GRIPPER_OPEN_RAD)
                ends = world.time + 0.5
            else:
                ends = world.gripper(cmd.side, cmd.close)
            return CommandAck(stamp=wall_stamp(world.time), command_id=cmd.command_id, accepted=True,
                              detail=f"{cmd.side} gripper {'closing' if cmd.close else 'opening'}", ends_at_s=ends)

        return await self._guard(K.ROBOT_GRIPPER, apply)

    async def _walk(self, cmd: WalkCommand) -> CommandAck | ErrorReply:
        if self.walker is None:
            return ErrorReply(stamp=wall_stamp(), code="unavailable", message="this sim runs no walking controller",
                              service=K.ROBOT_WALK)

        def apply() -> CommandAck:
            from sim.walking.footstep import Footstep

            walker = self.walker
            params = walker.params
            if (params.step_duration_s, params.double_support_ratio) != (cmd.step_duration_s, cmd.double_support_ratio):
                walker.set_params(dataclasses.replace(params, step_duration_s=cmd.step_duration_s,
                                                      double_support_ratio=cmd.double_support_ratio))
            steps = [Footstep(s.side, np.asarray(s.pose[:3, 3]), np.asarray(s.pose[:3, :3]), s.swing_height_m, s.duration_s)
                     for s in cmd.steps]
            walk_id = walker.walk(steps)
            return CommandAck(stamp=wall_stamp(self.live.world.time), command_id=cmd.command_id, accepted=True,
                              detail=f"walk {walk_id}: {len(steps)} steps")

        return await self._guard(K.ROBOT_WALK, apply)

    async def _stop_robot(self, cmd: StopCommand) -> CommandAck | ErrorReply:
        def apply() -> CommandAck:
            self.live.world.stop()  # holds the world's trajectories, stops walking at the next breakpoint
            if self.walker is not None:
                self.walker.hold_upper_body()  # arm motions stop at once
            return CommandAck(stamp=wall_stamp(self.live.world.time), command_id="stop", accepted=True,
                              detail=f"stop: {cmd.reason}")

        return await self._guard(K.ROBOT_STOP, apply)



if __name__ == "__main__":
    main_for(SimActor)
