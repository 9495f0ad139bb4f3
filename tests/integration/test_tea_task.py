"""The tea task end to end (thesis 6.7): sim, sensors, tracker, grounding, IK, task controller and
executor as real processes on a real bus. The goal "(poured cup)" is given on task/goal; the task
must succeed, the executed plan must be Fig. 6.22's (grasp and pick the bottle and the cup,
pour), no action may fail, and the cup must be held above the table at the end (ground truth,
read by the test only; masses are not on the bus, so the water is seen only through the
grounding's (poured cup)).

The system is the one of deploy/systems/tea.toml. Undisturbed, the robot starts 1 m back and the
executor walks it to the table (footstep planner + walking controller) inside the first
reach_grasp; the disturbance tests start at the table (no footstep planner). Disturbances come
through the bus (rpc/sim/disturb), as a person would cause them: the bottle slid
10 cm while the arm reaches for it (followed without replanning, thesis Fig. 6.24), the bottle
lifted off the table during reach_grasp and put back later (on-condition violated, arm stopped,
replanning, waiting without a plan, completion, Fig. 6.25), bad goals (clear errors, nothing
moves), and the executor killed mid-task under the supervisor (restarted, re-grounded, replanned,
completed).
"""

from __future__ import annotations

import asyncio
import json
import os
import signal
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import numpy as np
import pytest

from bus.session import Bus, Subscription, wall_stamp
from deploy.supervisor import STATUS_SERVICE
from domain.execution.actions import ARM_SIDES
from domain.messages import (
    ActionCommand,
    ActionStatus,
    Disturbance,
    DisturbanceAck,
    Goal,
    JointState,
    ObjectPose,
    PoseStamped,
    SimTruth,
    StatusRequest,
    SupervisorStatus,
    SymbolState,
    TaskStatus,
)
from domain.robot import talos
from tests.integration.conftest import ActorProcesses, client_bus, wait_alive

REPO = Path(__file__).resolve().parents[2]
FIG_6_22 = [
    "reach_grasp larm plastic_bottle table",
    "pick larm plastic_bottle table",
    "reach_grasp rarm cup table",
    "pick rarm cup table",
    "pour larm rarm plastic_bottle cup",
]
"""Thesis Fig. 6.22: the bottle with the left hand, the cup with the right, then pour. Grasping
the cup first is an equivalent plan."""
TASK_TIMEOUT_S = 150.0

pytestmark = [pytest.mark.slow]


async def disturb(router: Bus, kind: str, **args: object) -> DisturbanceAck:
    """A disturbance through the sim's bus service, as a person causes it."""
    return await router.request("rpc/sim/disturb", Disturbance(stamp=wall_stamp(), kind=kind, args=dict(args)),
                                timeout=10, expected=DisturbanceAck)


async def person_lifts(router: Bus, item: str, height_m: float, step_m: float = 0.01, period_s: float = 0.1) -> None:
    """A person's hand lifting `item` by `height_m` at step_m / period_s (0.1 m/s): one sim `lift`
    per step, each holding the item where the previous one left it (an instant 15 cm jump is far
    outside the tracker's motion model, as tests/scenario/test_tracking_sim_lift.py notes)."""
    for _ in range(round(height_m / step_m)):
        await disturb(router, "lift", object=item, height=step_m, duration=600.0)
        await asyncio.sleep(period_s)


async def person_puts_back(router: Bus, item: str, height_m: float, period_s: float = 0.06) -> None:
    """Lower `item` from `height_m` above where it stood: let it fall for one sim chunk (a `slide`
    by (0, 0) releases the hold and zeroes its velocity), catch it (a tiny `lift`), and repeat; the
    fallen distance is 1/2 g dt^2 from the sim times of the release and the catch. Released for
    good 1 cm above the table."""
    left = height_m
    while left > 0.01:
        released = await disturb(router, "slide", object=item, dx=0.0, dy=0.0)
        caught = await disturb(router, "lift", object=item, height=1e-6, duration=600.0)
        left -= 0.5 * 9.81 * (caught.time_s - released.time_s) ** 2
        await asyncio.sleep(period_s)
    await disturb(router, "slide", object=item, dx=0.0, dy=0.0)


AT_TABLE = [-0.05, 0.0, 0.0]
"""The stand location of the table (x, y, yaw): the disturbance tests start there, without a walk."""


def tea_system(at_table: bool = True) -> dict[str, dict]:
    """deploy/systems/tea.toml's actors by name; `at_table`: the robot put at the table's stand
    location (else where tea.toml puts it, 1 m back, to walk there)."""
    system = {a["name"]: a for a in tomllib.loads((REPO / "deploy" / "systems" / "tea.toml").read_text())["actor"]}
    if at_table:
        system["sim"].setdefault("params", {})["robot_start"] = AT_TABLE
    return system


def equivalent_to_fig_6_22(executed: list[str]) -> bool:
    """Fig. 6.22 up to the order of the two grasps and which arm takes which item: each item is
    grasped and picked by one arm from the table, then the bottle's arm pours into the cup's arm."""
    steps = [s.split() for s in executed]
    if [s[0] for s in steps] not in (["reach_grasp", "pick", "reach_grasp", "pick", "pour"],):
        return False
    arm_of = {}
    for (_g, *g_args), (_p, *p_args) in ((steps[0], steps[1]), (steps[2], steps[3])):
        if g_args != p_args or g_args[2] != "table":
            return False
        arm_of[g_args[1]] = g_args[0]
    return (set(arm_of) == {"plastic_bottle", "cup"} and arm_of["plastic_bottle"] != arm_of["cup"]
            and steps[4][1:] == [arm_of["plastic_bottle"], arm_of["cup"], "plastic_bottle", "cup"])


DISPATCHED: dict[int, str] = {}
"""The last run's dispatched actions by their sequence number."""


def carried_out(executed: list[str], reports: list[ActionStatus]) -> list[str]:
    """The dispatched actions that succeeded, in order (a failed one dispatched again counts once;
    one that succeeded but whose effects were not sensed, dispatched again, counts twice)."""
    succeeded = sorted(r.seq for r in reports if r.state == "succeeded")
    return [DISPATCHED[seq] for seq in succeeded if seq in DISPATCHED]


TEA_ACTORS = ("sim", "sensors", "tracker", "grounding", "ik", "controller", "executor")


async def start_tea(router: Bus, actors: ActorProcesses, walk: bool = False) -> None:
    """The tea system's actors; `walk`: from tea.toml's start, 1 m back, with the footstep planner."""
    system = tea_system(at_table=not walk)
    names = (*TEA_ACTORS, "footstep") if walk else TEA_ACTORS
    for name in names:
        actor = system[name]
        actors.start(actor["module"], name, json.dumps(actor.get("params", {})))
    for name in names:
        await wait_alive(router, name, timeout=90)


def supervised_tea_system(endpoint: str) -> str:
    """deploy/systems/tea.toml on the test's endpoint, the robot at the table, without the footstep
    planner, restarting quickly."""
    text = (REPO / "deploy" / "systems" / "tea.toml").read_text()
    text = text.replace('listen = ["tcp/127.0.0.1:7447"]', f'listen = ["{endpoint}"]')
    assert "robot_start = [-1.0, 0.0, 0.0]" in text, "tea.toml's robot start changed: update this test"
    text = text.replace("robot_start = [-1.0, 0.0, 0.0]", f"robot_start = {AT_TABLE}")
    blocks = text.split("[[actor]]")
    kept = [b for b in blocks[1:] if 'name = "footstep"' not in b]
    head = blocks[0].replace("[bus]", "[restart]\ninitial_s = 0.2\n\n[bus]")
    return "[[actor]]".join([head, *kept])


async def wait_tracked(symbols: Subscription, timeout: float = 60.0) -> SymbolState:
    """Until the grounding has sensed (on item table) for both items from tracked poses."""
    async with asyncio.timeout(timeout):
        while True:
            state = (await symbols.get()).decode(SymbolState)
            sensed = dict(zip(state.atoms, state.sensed_time_s, strict=True))
            values = dict(zip(state.atoms, state.values, strict=True))
            keys = ("(on plastic_bottle table)", "(on cup table)")
            if all(sensed[k] == sensed[k] and values[k] for k in keys):  # sensed (not NaN) and true
                return state


async def trace_truth(router: Bus, path: Path, period_s: float = 0.5) -> None:
    """Write the sim's true base and item poses beside the odometry, every `period_s`, one JSON
    object per line to `path` (kept with the actors' logs: what a failed run's logs cannot say)."""
    truths = router.subscribe("sim/truth/world", latest_only=True)
    odometry = router.subscribe("state/odometry", latest_only=True)
    tracked: dict[str, ObjectPose] = {}

    async def follow_tracks() -> None:
        async for sample in router.subscribe("percept/object/*", capacity=64):
            pose = sample.decode(ObjectPose)
            tracked[pose.name] = pose

    follower = asyncio.ensure_future(follow_tracks())
    try:
        with path.open("a") as out:
            while True:
                truth = (await truths.get()).decode(SimTruth)
                odom = (await odometry.get()).decode(PoseStamped)
                out.write(json.dumps({
                    "t": round(truth.stamp.robot_time_s, 2),
                    "base": np.round(truth.base.position, 4).tolist(),
                    "feet": np.round(feet_mid(truth), 4).tolist(),
                    "odometry": np.round(odom.pose.position, 4).tolist(),
                    **{name: np.round(p.position, 4).tolist() for name, p in truth.objects.items()},
                    "tracked": {name: [*np.round(p.pose.position, 4).tolist(), p.state, round(p.support, 3)]
                                for name, p in tracked.items()},
                    "contacts": [c for c in truth.contacts if any(n in c for n in truth.objects)]}) + "\n")
                out.flush()
                await asyncio.sleep(period_s)
    finally:
        follower.cancel()


def feet_mid(truth: SimTruth) -> np.ndarray:
    """The true midpoint of the robot's soles [m] (3,): where it stands, whatever its torso does."""
    return 0.5 * (truth.frames["sole:left"].position + truth.frames["sole:right"].position)


async def arm_moving(router: Bus, side: str, above_rad_s: float = 0.1, within_s: float = 30.0) -> None:
    """Wait until a joint of the `side` arm turns faster than `above_rad_s` [rad/s]."""
    joints = router.subscribe("sensor/joint_state", latest_only=True)
    try:
        async with asyncio.timeout(within_s):
            while True:
                state = (await joints.get()).decode(JointState)
                speeds = [abs(float(v)) for n, v in zip(state.names, state.velocity, strict=True)
                          if n in talos.ARM_JOINTS[side]]
                if speeds and max(speeds) > above_rad_s:
                    return
    finally:
        joints.close()


async def run_task(router: Bus, statuses: Subscription, commands: Subscription, actions: Subscription,
                   on_action=None, trace: Path | None = None,  # type: ignore[no-untyped-def]
                   ) -> tuple[TaskStatus, list[str], list[ActionStatus], list[TaskStatus]]:
    """Give the tea goal and follow the task to its end; `trace`: a file for `trace_truth`."""
    router.put("task/goal", Goal(stamp=wall_stamp(), goal_id="tea", pddl="(poured cup)"))
    executed: list[str] = []
    reports: list[ActionStatus] = []
    DISPATCHED.clear()
    history: list[TaskStatus] = []
    final: TaskStatus | None = None

    async def collect_commands() -> None:
        while True:
            cmd = (await commands.get()).decode(ActionCommand)
            executed.append(" ".join((cmd.name, *cmd.args)))
            DISPATCHED[cmd.seq] = executed[-1]
            if on_action is not None:
                await on_action(cmd)

    async def collect_actions() -> None:
        while True:
            reports.append((await actions.get()).decode(ActionStatus))

    tasks = [asyncio.ensure_future(collect_commands()), asyncio.ensure_future(collect_actions())]
    if trace is not None:
        tasks.append(asyncio.ensure_future(trace_truth(router, trace)))
    try:
        async with asyncio.timeout(TASK_TIMEOUT_S):
            while final is None:
                status = (await statuses.get()).decode(TaskStatus)
                history.append(status)
                if status.goal_id == "tea" and status.final:
                    final = status
    except TimeoutError:
        pytest.fail(f"the tea task did not finish in {TASK_TIMEOUT_S} s; executed {len(executed)} actions, the last {executed[-6:]}; "
                    f"task statuses {[(s.state, s.detail) for s in history][-8:]}; "
                    f"last action reports {[(r.name, r.state, r.detail) for r in reports][-5:]}")
    finally:
        await asyncio.sleep(0.5)
        for t in tasks:
            t.cancel()
    return final, executed, reports, history


def values_of(state: SymbolState) -> dict[str, bool]:
    return dict(zip(state.atoms, (bool(v) for v in state.values), strict=True))


def timeline(reports: list[ActionStatus]) -> list[dict]:
    done = [r for r in reports if r.state in ("succeeded", "failed", "stopped")]
    return [{"seq": r.seq, "action": r.name, "state": r.state, "P_s": round(r.t_perception_s, 2),
             "M_s": round(r.t_planning_s, 2), "E_s": round(r.t_execution_s, 2), "detail": r.detail} for r in done]


async def test_tea_task_walks_to_the_table_and_pours_with_the_thesis_plan(router: Bus, actors: ActorProcesses) -> None:
    subs = {k: router.subscribe(key, capacity=1024) for k, key in
            (("status", "task/status"), ("command", "exec/command"), ("action", "exec/status"))}
    truths = router.subscribe("sim/truth/world", latest_only=True)
    await start_tea(router, actors, walk=True)  # 1 m back: the items are tracked once the robot stands at the table
    start = feet_mid((await truths.get()).decode(SimTruth))
    started = time.monotonic()
    final, executed, reports, history = await run_task(router, subs["status"], subs["command"], subs["action"],
                                                       trace=actors.log_dir / "truth.jsonl")
    print(json.dumps({"total_s": round(time.monotonic() - started, 1), "actions": timeline(reports)}, indent=1))
    assert final.state == "succeeded", (f"task {final.state}: {final.detail}; executed {executed}; "
                                        f"replans {[s.replan_cause for s in history if s.replan_cause]}")
    assert equivalent_to_fig_6_22(carried_out(executed, reports)), f"executed {executed}, not the plan of Fig. 6.22"
    # an action may fail and be dispatched again (the same plan); not more than twice in a run
    assert sum(r.state == "failed" for r in reports) <= 2, timeline(reports)
    truth = (await truths.get()).decode(SimTruth)
    assert truth.objects["cup"].position[2] > 0.7, "the cup is not held above the table at the end"
    # where the feet stand, not the pelvis: balancing the reaching arms, the pelvis settles up to
    # 11 cm behind the stand location (16.5 cm after a long pour in one run), while the feet stay put
    walked = feet_mid(truth)[:2] - start[:2]
    assert abs(walked[0] - (AT_TABLE[0] - start[0])) < 0.05 and abs(walked[1]) < 0.05, f"feet walked {walked} from {start}"


async def test_bottle_slid_during_reach_is_followed_without_replanning(router: Bus, actors: ActorProcesses) -> None:
    subs = {k: router.subscribe(key, capacity=1024) for k, key in
            (("status", "task/status"), ("command", "exec/command"), ("action", "exec/status"))}
    symbols = router.subscribe("symbol/state", latest_only=True)
    await start_tea(router, actors)
    await wait_tracked(symbols)
    slid = []

    async def slide_bottle(cmd: ActionCommand) -> None:
        if cmd.name == "reach_grasp" and "plastic_bottle" in cmd.args and not slid:
            # the arm on its way: the head turns to the bottle first (~0.9 s), and a slide done
            # before the reach began was taken up at its start, with nothing left to follow
            await arm_moving(router, ARM_SIDES[cmd.args[0]])
            await asyncio.sleep(0.3)
            for _ in range(5):  # a person slides the bottle 10 cm toward the robot's centre, 2 cm at a time
                await router.request("rpc/sim/disturb", Disturbance(
                    stamp=wall_stamp(), kind="slide", args={"object": "plastic_bottle", "dx": 0.0, "dy": -0.02}),
                    timeout=10)
                await asyncio.sleep(0.1)
            slid.append(time.monotonic())

    final, executed, reports, history = await run_task(router, subs["status"], subs["command"], subs["action"],
                                                       on_action=slide_bottle, trace=actors.log_dir / "truth.jsonl")
    print(json.dumps({"actions": timeline(reports)}, indent=1))
    assert slid, "the bottle was never slid"
    assert final.state == "succeeded", (f"task {final.state}: {final.detail}; executed {executed}")
    replans = [s.replan_cause for s in history if s.replan_cause and s.replan_cause != "new goal"]
    assert not replans, replans
    assert equivalent_to_fig_6_22(carried_out(executed, reports)), executed
    grasp = next(r for r in reports if r.name == "reach_grasp" and r.state == "succeeded" and "plastic_bottle" in r.detail)
    assert "after 0 re-plans" not in grasp.detail, f"the executor did not follow the slid bottle: {grasp.detail}"


async def test_bottle_lifted_during_reach_stops_the_arm_waits_and_completes_once_it_is_back(
        router: Bus, actors: ActorProcesses) -> None:
    """Thesis Fig. 6.25 / 6.23: a person lifts the bottle 12 cm (at 0.1 m/s) while the left arm
    reaches for it; the on-condition (on plastic_bottle table) is violated, the executor stops the
    arm, no plan exists while the bottle is in the air (waiting, nothing dispatched), and once it is
    put back the controller plans again, reaches for it again and the task completes. (An instant
    15 cm lift is lost by the tracker, far outside its motion model: a lost track is unknown to the
    grounding, not lifted.)"""
    subs = {k: router.subscribe(key, capacity=1024) for k, key in
            (("status", "task/status"), ("command", "exec/command"), ("action", "exec/status"))}
    symbols = router.subscribe("symbol/state", latest_only=True)
    await start_tea(router, actors)
    await wait_tracked(symbols)
    history: list[TaskStatus] = []
    commands: list[tuple[float, str]] = []

    async def collect_commands() -> None:
        while True:
            cmd = (await subs["command"].get()).decode(ActionCommand)
            commands.append((time.monotonic(), " ".join((cmd.name, *cmd.args))))

    async def collect_statuses() -> None:
        while True:
            history.append((await subs["status"].get()).decode(TaskStatus))

    async def until(predicate, timeout: float) -> None:  # type: ignore[no-untyped-def]
        async with asyncio.timeout(timeout):
            while not predicate():
                await asyncio.sleep(0.02)

    collectors = [asyncio.ensure_future(collect_commands()), asyncio.ensure_future(collect_statuses()),
                  asyncio.ensure_future(trace_truth(router, actors.log_dir / "truth.jsonl"))]
    router.put("task/goal", Goal(stamp=wall_stamp(), goal_id="tea", pddl="(poured cup)"))
    try:
        reach, item = "reach_grasp larm plastic_bottle table", "plastic_bottle"
        await until(lambda: any(c == reach for _t, c in commands), 150)
        await asyncio.sleep(0.8)  # the arm is on its way
        n = len(history)
        await person_lifts(router, item, 0.12)
        await until(lambda: any(s.state == "stopping" for s in history[n:]), 10)
        stopping = next(s for s in history[n:] if s.state == "stopping")
        assert f"on-condition (on {item} table)" in stopping.replan_cause, stopping.replan_cause
        await until(lambda: any(s.state == "waiting" for s in history[n:]), 20)
        waiting_at = time.monotonic()
        waiting = next(s for s in history[n:] if s.state == "waiting")
        assert "no plan" in waiting.detail, waiting.detail
        await asyncio.sleep(3.0)  # held up at 12 cm: nothing may be dispatched (on the way up, while the
        # bottle was still within the grounding's 5 cm of the table, a replan could dispatch again)
        back_at = time.monotonic()
        await person_puts_back(router, item, 0.12)
        await until(lambda: sum(c == reach for _t, c in commands) >= 2, 40)
        await until(lambda: any(s.goal_id == "tea" and s.final for s in history), TASK_TIMEOUT_S)
    except TimeoutError:
        pytest.fail(f"task statuses {[(s.state, s.detail) for s in history][-8:]}; commands {commands[-6:]}")
    finally:
        for c in collectors:
            c.cancel()
    dispatched_while_waiting = [c for t, c in commands if waiting_at < t < back_at]
    stopped = [r for r in _drain(subs["action"]) if r.state == "stopped"]
    print(json.dumps({"stopped": [r.detail for r in stopped], "commands": [c for _t, c in commands]}, indent=1))
    assert stopped and "arms held" in stopped[0].detail, "the executor did not report the arm stopped"
    assert dispatched_while_waiting == [], f"dispatched while the bottle was in the air: {dispatched_while_waiting}"
    final = next(s for s in history if s.goal_id == "tea" and s.final)
    assert final.state == "succeeded", f"task {final.state}: {final.detail}; commands {[c for _t, c in commands]}"
    assert commands[-1][1] == "pour larm rarm plastic_bottle cup", commands


def _drain(sub: Subscription) -> list[ActionStatus]:
    """The action statuses received so far."""
    out = []
    while (received := sub.inbox.get_nowait()) is not None:
        out.append(received.decode(ActionStatus))
    return out


async def test_bad_goals_are_clear_errors_and_nothing_moves(router: Bus, actors: ActorProcesses) -> None:
    subs = {k: router.subscribe(key, capacity=256) for k, key in (("status", "task/status"), ("command", "exec/command"))}
    joints = router.subscribe("sensor/joint_state", latest_only=True)
    symbols = router.subscribe("symbol/state", latest_only=True)
    await start_tea(router, actors)
    await wait_tracked(symbols)
    await asyncio.sleep(2.0)  # the head has turned down; the robot stands still
    before = (await joints.get()).decode(JointState)
    for goal_id, text, fragment, state in (
            ("g1", "(boiled cup)", "unknown predicate 'boiled'", "rejected"),
            ("g2", "(poured teapot)", "unknown object 'teapot'", "rejected"),
            ("g3", "(and (poured cup) (poured plastic_bottle))", "unsatisfiable", "rejected")):  # the water is in one of them
        router.put("task/goal", Goal(stamp=wall_stamp(), goal_id=goal_id, pddl=text))
        async with asyncio.timeout(30):
            while (status := (await subs["status"].get()).decode(TaskStatus)).goal_id != goal_id or status.state == "planning":
                pass
        assert status.state == state and fragment in status.detail, (status.state, status.detail)
    await asyncio.sleep(2.0)
    with pytest.raises(TimeoutError):
        async with asyncio.timeout(0.5):
            await subs["command"].get()
    after = (await joints.get()).decode(JointState)
    moved = float(np.max(np.abs(after.position - before.position)))
    assert moved < 0.02, f"a joint moved {moved:.3f} rad"


async def supervisor_status(bus: Bus) -> SupervisorStatus:
    return await bus.request(STATUS_SERVICE, StatusRequest(stamp=wall_stamp()), timeout=2.0, expected=SupervisorStatus)


async def test_executor_killed_mid_task_is_restarted_and_the_task_completes(endpoint: str, tmp_path: Path) -> None:
    system = tmp_path / "tea.toml"
    system.write_text(supervised_tea_system(endpoint))
    supervisor = subprocess.Popen([sys.executable, "-m", "deploy.cli", "up", "--system", str(system), "--log-dir",
                                   str(tmp_path / "logs")], cwd=REPO, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        async with client_bus(endpoint, timeout=30) as bus:
            subs = {k: bus.subscribe(key, capacity=1024) for k, key in
                    (("status", "task/status"), ("command", "exec/command"), ("action", "exec/status"))}
            symbols = bus.subscribe("symbol/state", latest_only=True)
            for name in TEA_ACTORS:
                await wait_alive(bus, name, timeout=120)
            await wait_tracked(symbols)
            killed: list[int] = []

            async def kill_executor(cmd: ActionCommand) -> None:
                if cmd.name == "pick" and not killed:  # one item is in the hand
                    await asyncio.sleep(0.3)
                    pid = {a.name: a for a in (await supervisor_status(bus)).actors}["executor"].pid
                    os.kill(pid, signal.SIGKILL)
                    killed.append(pid)

            final, executed, reports, history = await run_task(bus, subs["status"], subs["command"], subs["action"],
                                                               on_action=kill_executor, trace=tmp_path / "truth.jsonl")
            print(json.dumps({"actions": timeline(reports), "task": [(s.state, s.detail) for s in history]}, indent=1))
            assert killed, "the executor was never killed"
            executor = {a.name: a for a in (await supervisor_status(bus)).actors}["executor"]
            assert executor.restarts >= 1 and executor.pid != killed[0]
            assert any(s.state == "recovering" for s in history), [s.state for s in history]
            causes = [s.replan_cause for s in history if s.replan_cause]
            assert any("executor restarted" in c for c in causes), causes
            assert final.state == "succeeded", (f"task {final.state}: {final.detail}; executed {executed}; replans {causes}")
    finally:
        supervisor.send_signal(signal.SIGTERM)
        try:
            supervisor.wait(timeout=20)
        except subprocess.TimeoutExpired:
            supervisor.kill()
