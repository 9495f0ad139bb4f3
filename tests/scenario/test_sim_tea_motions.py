"""The tea task's motions in the sim, without the bus: the walking controller balancing, the IK as
the IK actor plans (its default parameters, held items as collision bodies), the executor's grasp
and pour geometry (`domain.execution`). The items' true poses stand in for the tracker here; the
hands' poses come from the walker's odometry and the joint encoders, as on the robot.

Grasp the cup (right) and the bottle (left), pick both, pour: the water must end in the cup.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from actors.executor import HELD_MOVE, ExecutorActor
from actors.ik import IkActor
from domain.execution import (
    ITEMS,
    bottle_placement,
    cup_spot,
    hold_in_tool,
    lifted,
    side_grasp,
    tilted_top,
    translated,
)
from domain.execution.pouring import upright_hold_tool
from domain.grounding.world import tea_world
from domain.ik import BoxObstacle, HeldItem, IkParams, frame_pose, load_ik_model
from domain.ik.requests import motion_problem
from domain.motion_quality.motion_plan import MotionPlan, plan_motion
from domain.robot import talos
from domain.robot.kinematics import configuration
from domain.robot.model import load_talos
from sim.walking.controller import WalkingController
from sim.world import SimWorld
from sim.world.world import GRIPPER_CLOSED_RAD

START = (-0.05, 0.0, 0.0)  # as in deploy/systems/tea.toml
LEGS = frozenset((*talos.LEG_JOINTS["left"], *talos.LEG_JOINTS["right"]))
DEFAULTS = IkActor.DEFAULT_PARAMS
EXECUTOR = ExecutorActor.DEFAULT_PARAMS
STANDOFFS_M, PREGRASP_M, LIFT_M = EXECUTOR["grasp_standoff_m"], EXECUTOR["pregrasp_m"], EXECUTOR["lift_m"]
POUR = {"tilt": EXECUTOR["pour_tilt_rad"], "clearance": EXECUTOR["pour_clearance_m"], "pivot_up": EXECUTOR["pour_pivot_up_m"]}
SPOTS = EXECUTOR["pour_spots"]
UP = np.array([0.0, 0.0, 1.0])
_CENTRE, _HALF = tea_world().supports["table"].box()
TABLE = BoxObstacle(pin.SE3(np.eye(3), np.array(_CENTRE)), _HALF, "table")


class Robot:
    """The sim robot driven like the executor drives it (upper-body trajectories, grippers)."""

    def __init__(self, seed: int) -> None:
        self.world = SimWorld("table", seed=seed, robot_start=START)
        self.walker = WalkingController(start_pose=START)
        self.world.set_controller(self.walker)
        self.model = load_talos()
        load_ik_model()
        self.grasps: dict[str, tuple[str, np.ndarray, np.ndarray]] = {}
        self.world.run(1.0)

    def q(self) -> np.ndarray:
        position, rotation = self.walker.base_pose()
        quat = pin.Quaternion(rotation)
        return configuration(self.model, talos.ACTUATED_JOINTS, self.world.proprio().q, position,
                             np.array([quat.x, quat.y, quat.z, quat.w]))

    def tool(self, side: str) -> np.ndarray:
        return np.asarray(frame_pose(self.q(), side).homogeneous)

    def held(self, item: str) -> np.ndarray:
        side, offset, _ = self.grasps[item]
        tool = self.tool(side)
        return tool[:3, 3] + tool[:3, :3] @ offset

    def plan(self, side: str, kind: str, target: np.ndarray, table: bool = False, **over: object) -> MotionPlan:
        """As the IK actor plans (its defaults); the table is an obstacle in the pour, as the executor has it."""
        items = tuple(HeldItem(s, ITEMS[n].radius_m, ITEMS[n].half_height_m, pin.SE3(rot, off), n)
                      for n, (s, off, rot) in self.grasps.items())
        extra = {k: over.pop(k) for k in ("tilt_axis", "tilt_rad", "lift_m") if k in over}
        params = IkParams(n_collision=DEFAULTS["n_collision"], n_traj=DEFAULTS["n_traj"], com_mode=DEFAULTS["com_mode"],
                          upright_base=DEFAULTS["upright_base"], max_base_shift_m=DEFAULTS["max_base_shift_m"],
                          **over)  # type: ignore[arg-type]
        problem = motion_problem(kind, side, pin.SE3(target), self.q(), items, (TABLE,) if table else (),
                                 **extra)  # type: ignore[arg-type]
        return plan_motion(problem, params, 0.3 if self.grasps else 0.5)

    def plan_holding(self, side: str, kinds: tuple[str, ...], target: np.ndarray, table: bool = False) -> MotionPlan:
        """As the executor: while the other hand holds an item, first keep that hand where it is,
        then the torso nearly still, then free; each way with the motion kinds in order."""
        ways: list[dict[str, object]] = [{}]
        if any(s != side for s, _, _ in self.grasps.values()):
            ways = [{"hold_other_hand": True}, {"torso_weight": 30.0}, {}]
        plan = None
        for way in ways:
            for kind in kinds:
                plan = self.plan(side, kind, target, table, **way)
                if plan.feasible:
                    return plan
        assert plan is not None
        return plan

    def move(self, plan: MotionPlan) -> None:
        assert plan.feasible, plan.message
        keep = [i for i, n in enumerate(plan.joints) if n not in LEGS]
        self.walker.move_joints([plan.joints[i] for i in keep], np.asarray(plan.positions)[:, keep],
                                times=np.asarray(plan.times_s))
        self.world.run(float(plan.times_s[-1]) + 0.3)

    def grasp(self, side: str, item: str) -> float:
        """Pre-grasp, straight in, close, settle-lift 2 cm; returns the hand's miss [m]."""
        centre = np.array(self.world.truth().objects[item].position)
        grasp = side_grasp(centre, ITEMS[item], side, self.walker.base_pose()[0][:2])
        grasp = translated(grasp, grasp[:3, 2] * STANDOFFS_M[item])
        pre = translated(grasp, grasp[:3, 2] * PREGRASP_M)
        self.move(self.plan_holding(side, ("approach", "reach"), pre))
        self.move(self.plan_holding(side, ("approach", "reach"), grasp))
        miss = float(np.linalg.norm(self.tool(side)[:3, 3] - grasp[:3, 3]))
        self.walker.set_gripper(side, GRIPPER_CLOSED_RAD)
        self.world.run(0.7)
        offset, rotation = hold_in_tool(self.tool(side), centre)
        self.grasps[item] = (side, offset, rotation)
        self.move(self.plan_holding(side, ("reach",), lifted(self.tool(side), 0.02)))
        return miss

    def in_base(self, forward: float, left: float) -> np.ndarray:
        return self.q()[:2] + np.array([forward, left])  # the robot faces +x here


@pytest.mark.parametrize(("seed", "closer_m"), [(0, 0.0), (3, 0.0), (0, 0.04)])
def test_both_hands_pick_and_the_bottle_is_poured_into_the_cup(seed: int, closer_m: float) -> None:
    """`closer_m` [m]: the pour spots that much nearer the body, as when the pelvis has settled
    back under a bent upper body (end to end it stood up to 9 cm behind the feet, 5 cm here):
    passing each waypoint at rest, the cup's move under the bottle shook the bottle out of the
    fingers there (the arms' servos rang at every stop)."""
    robot = Robot(seed)
    bottle, cup = ITEMS["plastic_bottle"], ITEMS["cup"]
    for side, item in (("right", "cup"), ("left", "plastic_bottle")):
        miss = robot.grasp(side, item)
        assert miss < 0.015, f"the {side} hand missed the {item} grasp point by {miss * 1e3:.0f} mm"
        robot.move(robot.plan_holding(side, ("reach",), lifted(robot.tool(side), LIFT_M)))
    truth = robot.world.truth()
    for item, table_z in (("cup", 0.77), ("plastic_bottle", 0.826)):
        assert truth.objects[item].position[2] > table_z + 0.1, f"{item} was not picked up"
        assert np.linalg.norm(robot.held(item) - np.array(truth.objects[item].position)) < 0.02  # proprioception

    _, b_off, b_rot = robot.grasps["plastic_bottle"]
    _, c_off, c_rot = robot.grasps["cup"]
    refused = []
    for forward, left, height in SPOTS:  # the executor's pour, spot by spot
        spot = np.append(robot.in_base(forward - closer_m, left), height)
        tool = bottle_placement(spot, robot.in_base(*EXECUTOR["pour_turned_from_m"]), b_off, b_rot, bottle, cup,
                                np.array([0.0, 1.0]),
                                POUR["tilt"], POUR["clearance"], POUR["pivot_up"])
        plan = robot.plan_holding("left", HELD_MOVE, tool, table=True)
        if not plan.feasible:
            refused.append(plan.message)
            continue
        robot.move(plan)
        centre = robot.held("plastic_bottle")
        top, _, _ = tilted_top(robot.tool("left"), centre, bottle, spot - centre, POUR["tilt"], POUR["pivot_up"])
        cup_tool = upright_hold_tool(cup_spot(top, cup, POUR["clearance"]), robot.in_base(0.0, -0.2), c_off, c_rot)
        for kind in HELD_MOVE:  # as the executor: along a line first, else in joint space
            plan = robot.plan("right", kind, cup_tool, table=True, hold_other_hand=True)
            if plan.feasible:
                break
        if not plan.feasible:
            refused.append(plan.message)
            continue
        robot.move(plan)
        upright, centre = robot.tool("left"), robot.held("plastic_bottle")
        _, pivot, axis = tilted_top(upright, centre, bottle, robot.held("cup") - centre, POUR["tilt"], POUR["pivot_up"])
        plan = robot.plan("left", "pour", translated(upright, pivot - upright[:3, 3]), table=True, tilt_axis=axis,
                          tilt_rad=POUR["tilt"], lift_m=0.0, hold_other_hand=True,
                          accept_position_m=EXECUTOR["pour_accept_m"], accept_rotation_rad=EXECUTOR["pour_accept_rad"])
        if not plan.feasible:
            refused.append(plan.message)
            continue
        robot.move(plan)
        robot.world.run(1.5)
        break
    else:
        pytest.fail(f"no pour spot was feasible: {refused}")
    poured, spilled = robot.world.poured()["plastic_bottle"]
    assert poured > 0.4, f"only {poured:.2f} kg reached the cup ({spilled:.2f} kg spilled)"
    assert spilled < 0.05
    assert not robot.world.truth().fallen
