"""A planned sole tilt on the flat floor, side by side: the walk to the tea table as the footstep
planner planned it in two end-to-end runs that fell (six steps from 1 m back), with the fifth sole
level and tilted by `--tilt-deg` each way, as the heightmap's plane fit tilted it. The executor
puts soles within `StandWalkParams.level_below_rad` of level back level (actors/stand_walk.py).
One JSON object per line.

    .venv/bin/python bench/planned_tilt.py --seeds 2
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from sim.walking.footstep import Footstep  # noqa: E402
from sim.walking.scenarios import walk_scenario  # noqa: E402

PLAN = (("right", 0.2, -0.115), ("left", 0.4, 0.085), ("right", 0.6, -0.115), ("left", 0.8, 0.085),
        ("right", 0.929, -0.098), ("left", 0.929, 0.102))
"""The logged plan [m], from the start feet's midpoint."""
TILTED = 4


def steps(roll_rad: float = 0.0, pitch_rad: float = 0.0) -> list[Footstep]:
    return [Footstep.flat(side, x, y, 0.0, 0.0, roll_rad if i == TILTED else 0.0, pitch_rad if i == TILTED else 0.0)
            for i, (side, x, y) in enumerate(PLAN)]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--tilt-deg", type=float, nargs="+", default=[1.5, 3.1])
    args = ap.parse_args()
    variants = {"level": {}}
    for deg in args.tilt_deg:
        d = math.radians(deg)
        variants.update({f"pitch+{deg}": {"pitch_rad": d}, f"pitch-{deg}": {"pitch_rad": -d},
                         f"roll+{deg}": {"roll_rad": d}, f"roll-{deg}": {"roll_rad": -d}})
    for name, tilt in variants.items():
        results = [walk_scenario(steps(**tilt), seed=seed) for seed in range(args.seeds)]
        print(json.dumps({"variant": name, "seeds": args.seeds, "falls": sum(r.fell for r in results),
                          "final_error_m_max": round(max(r.final_error_m for r in results), 4)}), flush=True)


if __name__ == "__main__":
    main()
