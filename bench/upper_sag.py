"""Upper-body gravity feed-forward of the walking controller, side by side: falls and final error
of 1 m walks (0.2 m strides, as to the tea table) and of 90 degree turns over seeds, with the
torso and arm gravity torques fed forward (the default) and without (stiffness taken as infinite).
One JSON object per line.

    .venv/bin/python bench/upper_sag.py --seeds 6
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from sim.walking import patterns  # noqa: E402
from sim.walking.params import WalkingParams  # noqa: E402
from sim.walking.scenarios import walk_scenario  # noqa: E402

VARIANTS = {"fed_forward": WalkingParams(), "without": WalkingParams(servo_kp_torso=1e12, servo_kp_arm=1e12)}
SCENARIOS = {"straight_1m": lambda: patterns.straight(1.0, step_m=0.2), "turn_90deg": lambda: patterns.turn(math.pi / 2)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=6)
    args = ap.parse_args()
    for scenario, steps in SCENARIOS.items():
        for variant, params in VARIANTS.items():
            falls, errors = 0, []
            for seed in range(args.seeds):
                r = walk_scenario(steps(), seed=seed, params=params)
                falls += int(r.fell)
                if not r.fell:
                    errors.append(r.final_error_m)
            print(json.dumps({"scenario": scenario, "variant": variant, "seeds": args.seeds, "falls": falls,
                              "final_error_m_max": round(max(errors), 4) if errors else None}), flush=True)


if __name__ == "__main__":
    main()
