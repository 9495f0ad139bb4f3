"""Gaze benchmark: how much of the item the head camera sees while an arm reaches for it, with the
walk's fixed look (head pitched 0.78 rad down) against the executor's gaze (the head keeps the
item centred at every waypoint, domain.execution.gaze), in the sim without the bus (the reach
planned as the tea-motions scenario plans it). Prints one JSON object per line: variant, seed,
item, the item's pixels in the 160 x 120 depth image at the start, pre-grasp and grasp poses, the
angle between the optical axis and the item [rad] there, and the head's pitch [rad] (its limit is
0.785: the items below the camera's view cannot be looked at any lower).
    .venv/bin/python bench/gaze.py [--seeds 0 1]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from domain.execution import ITEMS, side_grasp, translated  # noqa: E402
from domain.execution.gaze import gaze_at, gazes_along, off_centre_rad  # noqa: E402
from domain.robot import talos  # noqa: E402
from tests.scenario.test_sim_tea_motions import LEGS, PREGRASP_M, STANDOFFS_M, Robot  # noqa: E402

LOOK = np.array([0.78, 0.0])
SIDES = {"cup": "right", "plastic_bottle": "left"}


def item_pixels(robot: Robot, item: str) -> int:
    """Pixels of the depth image whose hit lies on the item (its true cylinder, +-5 mm)."""
    image = robot.world.depth_camera()
    position, rotation = robot.walker.base_pose()
    camera = image.camera_in_base
    points = (position[:, None] + rotation @ (camera[:3, :3] @ image.points.T.astype(float) + camera[:3, 3:4])).T
    centre, shape = np.array(robot.world.truth().objects[item].position), ITEMS[item]
    radial = np.linalg.norm(points[:, :2] - centre[:2], axis=1)
    return int(np.sum((radial < shape.radius_m + 0.005) & (np.abs(points[:, 2] - centre[2]) < shape.half_height_m + 0.005)))


def move(robot: Robot, plan, item: str, gaze: bool) -> None:  # type: ignore[no-untyped-def]
    """The plan's upper body, and with `gaze` the head centring the item at each waypoint."""
    if gaze:
        heads = gazes_along(robot.model, robot.q(), plan.joints, plan.positions,
                            np.array(robot.world.truth().objects[item].position))
        robot.walker.move_joints(list(talos.HEAD_JOINTS), heads, times=np.asarray(plan.times_s))
    keep = [i for i, n in enumerate(plan.joints) if n not in LEGS and n not in talos.HEAD_JOINTS]  # as the executor sends it
    robot.walker.move_joints([plan.joints[i] for i in keep], np.asarray(plan.positions)[:, keep], times=np.asarray(plan.times_s))
    robot.world.run(float(plan.times_s[-1]) + 0.3)


def reach(seed: int, item: str, gaze: bool) -> dict:
    robot = Robot(seed)
    robot.walker.move_joints(list(talos.HEAD_JOINTS), LOOK[None, :], times=np.array([1.0]))
    robot.world.run(1.5)
    side = SIDES[item]
    seen, off, pitch = {"start": item_pixels(robot, item)}, {}, {}

    def note(stage: str) -> None:
        q = robot.q()
        seen[stage] = item_pixels(robot, item)
        off[stage] = round(off_centre_rad(robot.model, q, np.array(robot.world.truth().objects[item].position)), 3)
        pitch[stage] = round(float(q[robot.model.q_index(talos.HEAD_JOINTS[0])]), 3)

    note("start")
    centre = np.array(robot.world.truth().objects[item].position)
    grasp = side_grasp(centre, ITEMS[item], side, robot.walker.base_pose()[0][:2])
    grasp = translated(grasp, grasp[:3, 2] * STANDOFFS_M[item])
    pre = translated(grasp, grasp[:3, 2] * PREGRASP_M)
    if gaze:
        head = gaze_at(robot.model, robot.q(), centre)
        robot.walker.move_joints(list(talos.HEAD_JOINTS), head[None, :], times=np.array([0.5]))
        robot.world.run(0.9)
    move(robot, robot.plan_holding(side, ("approach", "reach"), pre), item, gaze)
    note("pregrasp")
    move(robot, robot.plan_holding(side, ("approach", "reach"), grasp), item, gaze)
    note("grasp")
    return {"pixels": seen, "off_centre_rad": off, "head_pitch_rad": pitch}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1])
    args = parser.parse_args()
    for seed in args.seeds:
        for item in SIDES:
            for variant in ("fixed_look", "gaze"):
                t0 = time.perf_counter()
                seen = reach(seed, item, variant == "gaze")
                print(json.dumps({"variant": variant, "seed": seed, "item": item, **seen,
                                  "wall_s": round(time.perf_counter() - t0, 1)}), flush=True)


if __name__ == "__main__":
    main()
