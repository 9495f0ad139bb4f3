"""Benchmark of the tea grasps' tolerance to perception error, in the sim (thesis 6.6: the
executor grasps where the tracker says the item is).

For each item and each offset of the perceived centre (in the grasp frame: x across the hand's
back, y along the fingers' closing, z back along the approach toward the robot), the in-process
robot of tests/scenario/test_sim_tea_motions.py (MuJoCo, the walking controller balancing, the IK
as the IK actor plans, the executor's grasp geometry and stand-off) reaches for the perceived
centre, closes and lifts 10 cm (a motion the IK refuses is reported "refused", not tried). The
executor's servo corrections at the pre-grasp pose and the grasp point are not run here, so the
hand's own landing error (a few mm to 3 cm as the walker balances) adds to the offset: the
figures are a lower bound of what the executor tolerates. Side by side in one run: whether the item came up, how far the
approach pushed it before the close [mm], and the gripper closure (1: closed on nothing).

    .venv/bin/python bench/grasp.py [--quick]

One JSON object per line on stdout; the summary line gives the largest offset held per direction.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time

_HERE = os.path.dirname(os.path.abspath(__file__))
sys.path[:] = [p for p in sys.path if os.path.abspath(p or ".") != _HERE]
sys.path.insert(0, os.path.dirname(_HERE))

import numpy as np  # noqa: E402

from domain.execution import ITEMS, lifted, side_grasp, translated  # noqa: E402
from domain.robot import talos  # noqa: E402
from sim.world.world import GRIPPER_CLOSED_RAD  # noqa: E402
from tests.scenario.test_sim_tea_motions import PREGRASP_M, STANDOFFS_M, Robot  # noqa: E402

SIDES = {"cup": "right", "plastic_bottle": "left"}


def trial(item: str, offset_m: np.ndarray, seed: int = 0) -> dict:
    side = SIDES[item]
    robot = Robot(seed)
    true = np.array(robot.world.truth().objects[item].position)
    viewer = robot.walker.base_pose()[0][:2]
    perceived = true + side_grasp(true, ITEMS[item], side, viewer)[:3, :3] @ offset_m
    grasp = side_grasp(perceived, ITEMS[item], side, viewer)
    grasp = translated(grasp, grasp[:3, 2] * STANDOFFS_M[item])
    robot.move(robot.plan_holding(side, ("approach", "reach"), translated(grasp, grasp[:3, 2] * PREGRASP_M)))
    robot.move(robot.plan_holding(side, ("approach", "reach"), grasp))
    before = np.array(robot.world.truth().objects[item].position)
    robot.walker.set_gripper(side, GRIPPER_CLOSED_RAD)
    robot.world.run(0.7)
    closure = talos.gripper_closure(float(robot.world.proprio().q[list(talos.ACTUATED_JOINTS).index(talos.GRIPPER_JOINTS[side])]))
    robot.move(robot.plan_holding(side, ("reach",), lifted(robot.tool(side), 0.10)))
    lift = float(np.array(robot.world.truth().objects[item].position)[2] - true[2])
    return {"item": item, "offset_mm": [round(v * 1e3) for v in offset_m], "held": bool(lift > 0.05),
            "lifted_mm": round(lift * 1e3, 1), "pushed_mm": round(float(np.linalg.norm(before - true)) * 1e3, 1),
            "closure": round(closure, 2)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="the cup, 10 and 20 mm only")
    args = parser.parse_args()
    sizes = (0.01, 0.02) if args.quick else (0.005, 0.01, 0.015, 0.02, 0.025)
    items = ("cup",) if args.quick else ("cup", "plastic_bottle")
    held: dict[str, float] = {}
    for item in items:
        for axis, name in enumerate(("x", "y", "z")):
            for sign in (1.0, -1.0):
                for size in sizes:
                    offset = np.zeros(3)
                    offset[axis] = sign * size
                    start = time.perf_counter()
                    try:
                        row = trial(item, offset)
                    except AssertionError as exc:  # the IK refused a motion: no grasp tried at this offset
                        row = {"item": item, "offset_mm": [round(v * 1e3) for v in offset], "refused": str(exc)}
                    row["s"] = round(time.perf_counter() - start, 1)
                    print(json.dumps(row), flush=True)
                    key = f"{item} {'+' if sign > 0 else '-'}{name}"
                    if row.get("held"):
                        held[key] = max(held.get(key, 0.0), size * 1e3)
                    elif "refused" not in row:
                        break  # dropped: larger offsets this way are not tried
    print(json.dumps({"summary": "largest perceived-centre offset held [mm], per direction of the grasp frame",
                      "held_mm": held}), flush=True)


if __name__ == "__main__":
    main()
