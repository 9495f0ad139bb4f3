"""The executor actor on a real bus with the sim, sensors, tracker and IK: a symbolic reach toward
the tracked cup runs and reports its P/M/E times; exec/stop halts the arm at once and the action
is reported "stopped"; actions it cannot carry out fail with a clear reason and nothing moves.
From 1 m back, with the footstep planner: a reach walks to the table's stand location first, and
exec/stop ends that walk at the next breakpoint; the next reach walks on from there."""

from __future__ import annotations

import asyncio
import json
import time

import numpy as np
import pytest

from bus.session import Bus, Subscription, wall_stamp
from domain.messages import (
    ActionCommand,
    ActionStatus,
    CommandAck,
    JointState,
    ObjectPose,
    SimTruth,
    StopCommand,
    TrackRequest,
    WalkPhase,
)
from domain.robot import talos
from tests.integration.conftest import ActorProcesses, wait_alive
from tests.integration.test_tea_task import AT_TABLE, person_lifts, tea_system

ARM = talos.ARM_JOINTS["right"]


async def next_status(sub: Subscription, seq: int, states: tuple[str, ...], timeout: float = 30.0) -> ActionStatus:
    async with asyncio.timeout(timeout):
        while True:
            status = (await sub.get()).decode(ActionStatus)
            if status.seq == seq and status.state in states:
                return status


async def arm_positions(sub: Subscription) -> tuple[float, np.ndarray]:
    joints = (await sub.get()).decode(JointState)
    index = {n: i for i, n in enumerate(joints.names)}
    return joints.stamp.robot_time_s, np.array([joints.position[index[j]] for j in ARM])


async def arm_sets_off(joints: Subscription, timeout: float = 20.0) -> float:
    """Wait until the right arm moves (it sets off for the pre-grasp pose once its motion is
    planned); returns its fastest joint's speed [rad/s]."""
    speed = 0.0
    async with asyncio.timeout(timeout):
        while speed <= 0.05:
            t0, before = await arm_positions(joints)
            await asyncio.sleep(0.2)
            t1, moving = await arm_positions(joints)
            speed = float(np.max(np.abs(moving - before)) / max(t1 - t0, 1e-3))
    return speed


async def start(router: Bus, actors: ActorProcesses, walk: bool = False) -> None:
    system = tea_system(at_table=not walk)
    names = ("sim", "sensors", "footstep", "executor") if walk else ("sim", "sensors", "tracker", "ik", "executor")
    for name in names:
        actors.start(system[name]["module"], name, json.dumps(system[name].get("params", {})))
    for name in names:
        await wait_alive(router, name, timeout=90)


async def test_stop_halts_the_reaching_arm_at_once_and_reports_stopped(router: Bus, actors: ActorProcesses) -> None:
    statuses = router.subscribe("exec/status", capacity=256)
    joints = router.subscribe("sensor/joint_state", latest_only=True)
    cup = router.subscribe("percept/object/cup", latest_only=True)
    await start(router, actors)
    async with asyncio.timeout(60):  # the executor started the tracker on the cup
        while (await cup.get()).decode(ObjectPose).state == "lost":
            pass
    router.put("exec/command", ActionCommand(stamp=wall_stamp(), seq=1, name="reach_grasp", args=("rarm", "cup", "table")))
    running = await next_status(statuses, 1, ("running",))
    assert running.name == "reach_grasp"
    speed = await arm_sets_off(joints)
    sent = time.monotonic()
    router.put("exec/stop", StopCommand(stamp=wall_stamp(), reason="test: on-condition violated"))
    stopped = await next_status(statuses, 1, ("stopped", "succeeded", "failed"), timeout=10)
    reported_after = time.monotonic() - sent
    assert stopped.state == "stopped", stopped.detail
    assert "arms held" in stopped.detail
    assert stopped.t_planning_s > 0 and stopped.t_execution_s > 0  # P/M/E so far
    await asyncio.sleep(0.3)  # the hold takes the arm back to where it was when the stop came
    _, held = await arm_positions(joints)
    await asyncio.sleep(1.0)
    _, later = await arm_positions(joints)
    drift = float(np.max(np.abs(later - held)))
    print(json.dumps({"stop_reported_after_ms": round(reported_after * 1e3, 1), "speed_before_rad_s": round(speed, 3),
                      "drift_after_stop_rad": round(drift, 4), "detail": stopped.detail}))
    assert drift < 0.02, f"the arm kept moving after the stop: {drift:.3f} rad in 1 s"
    # nothing else runs: no late success for the stopped action
    with pytest.raises(TimeoutError):
        await next_status(statuses, 1, ("succeeded", "failed"), timeout=1.5)


async def test_an_item_lifted_off_its_support_is_not_followed(router: Bus, actors: ActorProcesses) -> None:
    """A person lifts the cup 6 cm while the arm reaches for it (no controller runs to stop the
    arm): the executor does not follow a tracked pose that is not standing on the table (the
    on-condition (on cup table) is the grounding's to judge, and a track slid off an item must not
    lead the hand); the arm goes on to where the cup stood."""
    statuses = router.subscribe("exec/status", capacity=256)
    joints = router.subscribe("sensor/joint_state", latest_only=True)
    cup = router.subscribe("percept/object/cup", latest_only=True)
    await start(router, actors)
    async with asyncio.timeout(60):
        while (await cup.get()).decode(ObjectPose).state == "lost":
            pass
    router.put("exec/command", ActionCommand(stamp=wall_stamp(), seq=1, name="reach_grasp", args=("rarm", "cup", "table")))
    await next_status(statuses, 1, ("running",))
    await arm_sets_off(joints)
    await person_lifts(router, "cup", 0.06)
    lifted = (await cup.get()).decode(ObjectPose)
    done = await next_status(statuses, 1, ("succeeded", "failed"), timeout=60)
    events = [json.loads(line) for line in (actors.log_dir / "executor.log").read_text().splitlines() if line.startswith("{")]
    ignored = [e for e in events if e.get("event") == "track_not_standing"]
    followed = [e for e in events if e.get("event") == "replan_reach"]
    print(json.dumps({"lifted_track_z": round(float(lifted.pose.position[2]), 3), "outcome": done.state,
                      "detail": done.detail, "ignored": len(ignored), "followed": len(followed)}))
    assert ignored, "the executor never saw the cup's track off the table"
    assert followed == [], f"the executor followed the lifted cup: {followed}"


async def test_a_track_sunk_into_the_table_is_started_over_and_the_cup_is_grasped(router: Bus, actors: ActorProcesses) -> None:
    """The cup's track is started over inside the table, 27 cm from the cup (as a track slid there
    while the head looked elsewhere): the reach finds no tracked pose of the cup standing on the
    table, has the tracker start over on it from a first view, and grasps it."""
    statuses = router.subscribe("exec/status", capacity=256)
    cup = router.subscribe("percept/object/cup", latest_only=True)
    await start(router, actors)
    async with asyncio.timeout(60):
        while (await cup.get()).decode(ObjectPose).state == "lost":
            pass
    await router.request("rpc/tracker/track", TrackRequest(stamp=wall_stamp(), name="cup", options={
        "initial": [0.52, 0.05, 0.68, 0.0, 0.0, 0.0]}), timeout=5.0, expected=CommandAck)
    await asyncio.sleep(1.0)
    sunk = (await cup.get()).decode(ObjectPose)
    router.put("exec/command", ActionCommand(stamp=wall_stamp(), seq=1, name="reach_grasp", args=("rarm", "cup", "table")))
    done = await next_status(statuses, 1, ("succeeded", "failed"), timeout=60)
    events = [json.loads(line) for line in (actors.log_dir / "executor.log").read_text().splitlines() if line.startswith("{")]
    redetected = [e for e in events if e.get("event") == "redetect"]
    print(json.dumps({"sunk_track": np.round(sunk.pose.position, 3).tolist(), "outcome": done.state, "detail": done.detail,
                      "redetected": len(redetected)}))
    assert sunk.pose.position[2] < 0.72, f"the sunk track came back up by itself: {sunk.pose.position}"
    assert redetected, "the executor reached from a track sunk into the table"
    assert done.state == "succeeded", done.detail


async def test_actions_it_cannot_carry_out_fail_clearly_and_nothing_moves(router: Bus, actors: ActorProcesses) -> None:
    statuses = router.subscribe("exec/status", capacity=256)
    joints = router.subscribe("sensor/joint_state", latest_only=True)
    await start(router, actors)
    await asyncio.sleep(1.5)  # the head has turned to the table
    _, before = await arm_positions(joints)
    for seq, name, args, fragment in ((1, "juggle", ("larm",), "unknown action 'juggle'"),
                                      (2, "reach_grasp", ("larm", "teapot", "table"), "'teapot' is not a known item"),
                                      (3, "pour", ("rarm", "rarm", "plastic_bottle", "cup"), "two different arms")):
        router.put("exec/command", ActionCommand(stamp=wall_stamp(), seq=seq, name=name, args=args))
        status = await next_status(statuses, seq, ("failed", "succeeded"))
        assert status.state == "failed" and fragment in status.detail, status.detail
    _, after = await arm_positions(joints)
    assert float(np.max(np.abs(after - before))) < 0.02


async def stop_the_walk(router: Bus, actors: ActorProcesses) -> tuple[Subscription, Subscription, float, np.ndarray, list[str]]:
    """From 1 m back, a reach walks toward the table; exec/stop in its first swing. Returns the
    statuses and truth subscriptions, the start x [m], where the robot stood after the stop (truth)
    and the walk phases seen after the stop."""
    statuses = router.subscribe("exec/status", capacity=256)
    phases = router.subscribe("robot/walk/phase", capacity=256)
    truths = router.subscribe("sim/truth/world", latest_only=True)
    await start(router, actors, walk=True)  # no tracker, no IK: only the walk can succeed
    start_x = (await truths.get()).decode(SimTruth).base.position[0]
    router.put("exec/command", ActionCommand(stamp=wall_stamp(), seq=1, name="reach_grasp", args=("rarm", "cup", "table")))
    async with asyncio.timeout(40):  # the plan waits for the laser's map, then the first swing
        while (await phases.get()).decode(WalkPhase).phase != "single":
            pass
    router.put("exec/stop", StopCommand(stamp=wall_stamp(), reason="test: stop the walk"))
    stopped = await next_status(statuses, 1, ("stopped", "succeeded", "failed"), timeout=10)
    assert stopped.state == "stopped", stopped.detail
    seen: list[str] = []
    async with asyncio.timeout(5):  # the swing ends, then the robot stands
        while not seen or seen[-1] != "standing":
            seen.append((await phases.get()).decode(WalkPhase).phase)
    assert seen.count("single") <= 1, seen  # at most the swing under way when the stop came
    await asyncio.sleep(1.5)
    halted = (await truths.get()).decode(SimTruth).base.position
    assert start_x + 0.02 < halted[0] < AT_TABLE[0] - 0.3, f"stopped at x {halted[0]:.2f} (from {start_x:.2f})"
    assert halted[2] > 0.8, "the robot fell"
    return statuses, truths, start_x, np.asarray(halted), seen


async def test_a_stop_ends_the_walk_to_the_table_at_the_next_breakpoint(router: Bus, actors: ActorProcesses) -> None:
    _, _, start_x, halted, seen = await stop_the_walk(router, actors)
    print(json.dumps({"start_x": round(float(start_x), 3), "stopped_at_x": round(float(halted[0]), 3),
                      "phases_after_stop": seen}))


async def test_after_a_stopped_walk_the_next_reach_walks_on_to_the_stand_pose(router: Bus, actors: ActorProcesses) -> None:
    statuses, truths, _, halted, seen = await stop_the_walk(router, actors)
    router.put("exec/command", ActionCommand(stamp=wall_stamp(), seq=2, name="reach_grasp", args=("rarm", "cup", "table")))
    ended = await next_status(statuses, 2, ("succeeded", "failed", "stopped"), timeout=60)
    arrived = (await truths.get()).decode(SimTruth).base.position
    print(json.dumps({"stopped_at_x": round(float(halted[0]), 3), "arrived": np.round(arrived, 3).tolist(),
                      "phases_after_stop": seen, "second": ended.detail}))
    assert abs(arrived[0] - AT_TABLE[0]) < 0.03 and abs(arrived[1] - AT_TABLE[1]) < 0.03, arrived  # truth
    assert ended.state == "failed" and "tracked pose" in ended.detail, ended.detail  # no tracker here: the walk did its part
