"""The pour hand's turn at the pour, side by side: from logged pour starts (bench/data/pour_starts.jsonl,
the robot at the table holding bottle and cup, from end-to-end runs whose pour was refused), the
executor's pour sequence planned offline (bottle placement, cup under the tilted top, tilt) at each
pour spot, with the bottle hand turned away from its shoulder (as before) and from the point
`pour_turned_from_m` farther out (the executor's default). One JSON object per line: per variant,
the starts with a feasible spot, the spots feasible, and the tilted top's miss of the cup's axis.

    .venv/bin/python bench/pour_turn.py
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np
import pinocchio as pin

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from actors.executor import HELD_MOVE, ExecutorActor  # noqa: E402
from actors.ik import IkActor  # noqa: E402
from domain.execution.geometry import ITEMS  # noqa: E402
from domain.execution.heading import heading_axes, in_heading  # noqa: E402
from domain.execution.pouring import bottle_placement, cup_spot, tilted_top, upright_hold_tool  # noqa: E402
from domain.grounding.world import tea_world  # noqa: E402
from domain.ik import BoxObstacle, HeldItem, IkParams, TrajectoryResult, frame_pose, load_ik_model  # noqa: E402
from domain.ik.requests import motion_problem  # noqa: E402
from domain.motion_quality.motion_plan import plan_motion  # noqa: E402
from domain.perception.clouds import pose_matrix  # noqa: E402

STARTS = Path(__file__).resolve().parent / "data" / "pour_starts.jsonl"
P = ExecutorActor.DEFAULT_PARAMS
SHOULDER = [0.0, float(P["shoulder_y_m"])]
VARIANTS = {"from_shoulder": SHOULDER, "turned_across": [float(v) for v in P["pour_turned_from_m"]]}
BOTTLE, CUP = ITEMS["plastic_bottle"], ITEMS["cup"]


def ik_params(**overrides: object) -> IkParams:
    d = IkActor.DEFAULT_PARAMS
    values = {k: d[k] for k in ("n_collision", "n_traj", "com_mode", "upright_base", "max_base_shift_m", "restarts")}
    return IkParams(**{**values, **overrides})


def solve(kinds: tuple[str, ...], arm: str, target: np.ndarray, q: np.ndarray, held: tuple[HeldItem, ...],
          ways: tuple[dict, ...], **request: object):
    """The first feasible plan over the executor's ways of asking and motion kinds (None when all
    are refused)."""
    table = tea_world().supports["table"].box()
    obstacles = (BoxObstacle(pin.SE3(np.eye(3), np.array(table[0])), table[1], "table"),)
    for way in ways:
        for kind in kinds:
            plan = plan_motion(motion_problem(kind, arm, pin.SE3(target), q, held, obstacles, **request),
                               ik_params(**way), float(P["holding_speed"]))
            if plan.feasible:
                return plan
    return None


def final_q(plan) -> np.ndarray:  # type: ignore[no-untyped-def]
    """Where a plan leaves the robot: its one configuration, or its last waypoint's."""
    return plan.ik.q_trajectory[-1] if isinstance(plan.ik, TrajectoryResult) else plan.ik.q


def pour_at(start: dict, spot_fbh: list[float], turned_from: list[float]) -> tuple[str, float | None]:
    """One spot of the executor's pour sequence for the bottle in the left hand: the stage refused
    ("bottle", "cup", "tilt") or "ok", and the tilted top's horizontal miss of the cup's axis [m]."""
    q0 = np.asarray(start["q_init"], dtype=float)
    pos, quat = q0[:3], q0[3:7]
    grips = {n: (v[0], pose_matrix(np.array(v[1:4]), np.array(v[4:]) / np.linalg.norm(v[4:])))
             for n, v in start["held_in_tool"].items()}
    held = tuple(HeldItem(s, ITEMS[n].radius_m, ITEMS[n].half_height_m, pin.SE3(t), n) for n, (s, t) in grips.items())
    in_bottle, in_cup = grips["plastic_bottle"][1], grips["cup"][1]
    tilt, clearance, pivot_up = float(P["pour_tilt_rad"]), float(P["pour_clearance_m"]), float(P["pour_pivot_up_m"])
    accept = {"accept_position_m": float(P["pour_accept_m"])}
    still = ({"hold_other_hand": True},)
    spot = np.append(in_heading(pos, quat, spot_fbh[0], spot_fbh[1]), spot_fbh[2])
    tool = bottle_placement(spot, in_heading(pos, quat, *turned_from), in_bottle[:3, 3], in_bottle[:3, :3], BOTTLE,
                            CUP, heading_axes(quat)[1], tilt, clearance, pivot_up)
    ways = ({"hold_other_hand": True, **accept}, {"torso_weight": float(P["holding_torso_weight"]), **accept}, accept)
    placed = solve(HELD_MOVE, "left", tool, q0, held, ways)
    if placed is None:
        return "bottle", None
    q1 = final_q(placed)
    bottle = (frame_pose(q1, "left").homogeneous @ in_bottle)[:3, 3]
    top, _, _ = tilted_top(frame_pose(q1, "left").homogeneous, bottle, BOTTLE, spot - bottle, tilt, pivot_up)
    cup_tool = upright_hold_tool(cup_spot(top, CUP, clearance), in_heading(pos, quat, 0.0, -SHOULDER[1]),
                                 in_cup[:3, 3], in_cup[:3, :3])
    cup_placed = solve(HELD_MOVE, "right", cup_tool, q1, held, still)
    if cup_placed is None:
        return "cup", None
    q2 = final_q(cup_placed)
    upright = frame_pose(q2, "left").homogeneous
    bottle, cup = (upright @ in_bottle)[:3, 3], (frame_pose(q2, "right").homogeneous @ in_cup)[:3, 3]
    _, pivot, axis = tilted_top(upright, bottle, BOTTLE, cup - bottle, tilt, pivot_up)
    target = upright.copy()
    target[:3, 3] = pivot
    tilted = solve(("pour",), "left", target, q2, held,
                   ({"hold_other_hand": True, **accept, "accept_rotation_rad": float(P["pour_accept_rad"])},),
                   tilt_axis=axis, lift_m=0.0, tilt_rad=tilt)
    if tilted is None:
        return "tilt", None
    end = frame_pose(tilted.ik.q_trajectory[-1], "left").homogeneous @ in_bottle
    top_end = end[:3, 3] + end[:3, 2] * BOTTLE.half_height_m
    return "ok", float(np.linalg.norm((top_end - cup)[:2]))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--starts", type=int, default=0, help="use only the first N logged starts (0: all)")
    args = ap.parse_args()
    load_ik_model()
    starts = [json.loads(line) for line in STARTS.read_text().splitlines() if line.strip()]
    starts = starts[: args.starts] if args.starts else starts
    for variant, turned_from in VARIANTS.items():
        began = time.perf_counter()
        any_ok, first_ok, spots_ok, misses, refused = 0, 0, 0, [], {"bottle": 0, "cup": 0, "tilt": 0}
        for start in starts:
            outcomes = [pour_at(start, [float(v) for v in s], turned_from) for s in P["pour_spots"]]
            oks = [m for stage, m in outcomes if stage == "ok"]
            any_ok += bool(oks)
            first_ok += outcomes[0][0] == "ok"
            spots_ok += len(oks)
            misses += oks
            for stage, _ in outcomes:
                refused[stage] = refused.get(stage, 0) + (stage != "ok")
        print(json.dumps({"variant": variant, "turned_from_m": turned_from, "starts": len(starts),
                          "starts_with_a_feasible_spot": any_ok, "first_spot_feasible": first_ok,
                          "spots_feasible": spots_ok, "spots": len(starts) * len(P["pour_spots"]),
                          "refused_at": {k: v for k, v in refused.items() if k != "ok"},
                          "top_miss_m_max": round(max(misses), 4) if misses else None,
                          "wall_s": round(time.perf_counter() - began, 1)}), flush=True)


if __name__ == "__main__":
    main()
