"""A held bottle through the pour, side by side: the walking controller's arm trajectories passing
their waypoints (monotone cubic, at rest only at both ends: sim/control/waypoints.py, the default)
against easing each segment from rest to rest (as before). The executor's pour in the sim (cup in
the right hand, bottle in the left, tests/scenario/test_sim_tea_motions.py), at the first feasible
spot, with the spots `--closer` metres nearer the body (end to end the pelvis settled up to 9 cm
behind the feet under a bent upper body, 5 cm in the sim alone). Per run: the bottle's slip in the
hand [mm] after the cup's move, its largest, the water poured and spilled [kg], and the bottle
hand's shake during the cup's move (the largest distance from where it ends, [mm]; the IK keeps
it still). One JSON object per line.

    .venv/bin/python bench/held_shake.py --seeds 0 3 --closer 0 0.04 0.07
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from actors.executor import HELD_MOVE  # noqa: E402
from domain.execution import ITEMS, bottle_placement, cup_spot, lifted, tilted_top, translated  # noqa: E402
from domain.execution.pouring import upright_hold_tool  # noqa: E402
from sim.walking import arms  # noqa: E402
from sim.walking.swing import min_jerk  # noqa: E402
from tests.scenario import test_sim_tea_motions as tea  # noqa: E402

BOTTLE, CUP = ITEMS["plastic_bottle"], ITEMS["cup"]
THROUGH = arms.JointTrajectory.sample


def rest_to_rest(self: arms.JointTrajectory, t: float) -> np.ndarray:
    """The earlier reference: every segment min-jerk from rest to rest."""
    if t <= 0.0:
        return self.positions[0].copy()
    if t >= self.duration:
        return self.positions[-1].copy()
    k = int(np.searchsorted(self.times, t, side="right")) - 1
    s = min_jerk((t - self.times[k]) / (self.times[k + 1] - self.times[k]))
    return self.positions[k] + s * (self.positions[k + 1] - self.positions[k])


VARIANTS = {"through_waypoints": THROUGH, "rest_to_rest": rest_to_rest}


def run(seed: int, closer_m: float) -> dict[str, object]:
    robot = tea.Robot(seed)
    world = robot.world

    def slip_mm() -> float:
        true = np.array(world.truth().objects["plastic_bottle"].position)
        return float(np.linalg.norm(robot.held("plastic_bottle") - true)) * 1e3

    for side, item in (("right", "cup"), ("left", "plastic_bottle")):
        robot.grasp(side, item)
        robot.move(robot.plan_holding(side, ("reach",), lifted(robot.tool(side), tea.LIFT_M)))
    _, b_off, b_rot = robot.grasps["plastic_bottle"]
    _, c_off, c_rot = robot.grasps["cup"]
    pour, ex = tea.POUR, tea.EXECUTOR
    slips, shake, spot_used = [slip_mm()], None, None
    for k, (forward, left, height) in enumerate(tea.SPOTS):
        spot = np.append(robot.in_base(forward - closer_m, left), height)
        tool = bottle_placement(spot, robot.in_base(*ex["pour_turned_from_m"]), b_off, b_rot, BOTTLE, CUP,
                                np.array([0.0, 1.0]), pour["tilt"], pour["clearance"], pour["pivot_up"])
        plan = robot.plan_holding("left", HELD_MOVE, tool, table=True)
        if not plan.feasible:
            continue
        robot.move(plan)
        slips.append(slip_mm())
        centre = robot.held("plastic_bottle")
        top, _, _ = tilted_top(robot.tool("left"), centre, BOTTLE, spot - centre, pour["tilt"], pour["pivot_up"])
        cup_tool = upright_hold_tool(cup_spot(top, CUP, pour["clearance"]), robot.in_base(0.0, -0.2), c_off, c_rot)
        for kind in HELD_MOVE:
            plan = robot.plan("right", kind, cup_tool, table=True, hold_other_hand=True)
            if plan.feasible:
                break
        if not plan.feasible:
            continue
        keep = [i for i, n in enumerate(plan.joints) if n not in tea.LEGS]
        robot.walker.move_joints([plan.joints[i] for i in keep], np.asarray(plan.positions)[:, keep],
                                 times=np.asarray(plan.times_s))
        hand = []
        for _ in range(int((float(plan.times_s[-1]) + 0.3) / 0.02)):
            world.run(0.02)
            hand.append(robot.tool("left")[:3, 3])
            slips.append(slip_mm())
        shake = float(np.max(np.linalg.norm(np.array(hand) - hand[-1], axis=1))) * 1e3
        upright, centre = robot.tool("left"), robot.held("plastic_bottle")
        _, pivot, axis = tilted_top(upright, centre, BOTTLE, robot.held("cup") - centre, pour["tilt"], pour["pivot_up"])
        plan = robot.plan("left", "pour", translated(upright, pivot - upright[:3, 3]), table=True, tilt_axis=axis,
                          tilt_rad=pour["tilt"], lift_m=0.0, hold_other_hand=True,
                          accept_position_m=ex["pour_accept_m"], accept_rotation_rad=ex["pour_accept_rad"])
        if plan.feasible:
            robot.move(plan)
            world.run(1.5)
        spot_used = k
        break
    poured, spilled = world.poured()["plastic_bottle"]
    return {"spot": spot_used, "slip_mm_after_cup_move": round(slips[-1], 1), "slip_mm_max": round(max(slips), 1),
            "hand_shake_mm": None if shake is None else round(shake, 1), "poured_kg": round(poured, 3),
            "spilled_kg": round(spilled, 3), "fallen": world.truth().fallen}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[0])
    ap.add_argument("--closer", type=float, nargs="+", default=[0.0, 0.04, 0.07], help="spots nearer the body [m]")
    args = ap.parse_args()
    for closer in args.closer:
        for seed in args.seeds:
            for variant, sample in VARIANTS.items():
                arms.JointTrajectory.sample = sample  # type: ignore[method-assign]
                began = time.perf_counter()
                try:
                    out = run(seed, closer)
                finally:
                    arms.JointTrajectory.sample = THROUGH  # type: ignore[method-assign]
                print(json.dumps({"variant": variant, "seed": seed, "closer_m": closer, **out,
                                  "wall_s": round(time.perf_counter() - began, 1)}), flush=True)


if __name__ == "__main__":
    main()
