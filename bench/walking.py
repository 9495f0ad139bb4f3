"""Walking benchmark: fall rate and final error per scenario over noise seeds, push limits, cable
tilt, controller compute time per tick and real-time factor. One JSON object per line.

    .venv/bin/python bench/walking.py                 # 10 seeds per flat scenario, 5 on terrain
    .venv/bin/python bench/walking.py --seeds 3 --quick
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from sim.walking import patterns  # noqa: E402
from sim.walking.params import WalkingParams  # noqa: E402
from sim.walking.scenarios import (  # noqa: E402
    TERRAIN_PARAMS,
    hills_footsteps,
    stairs_footsteps,
    walk_scenario,
)

SCENARIOS = {
    "straight_3m": lambda: patterns.straight(3.0, step_m=0.2),
    "turn_90deg": lambda: patterns.turn(math.pi / 2),
    "side_0.5m": lambda: patterns.side_step(0.5),
    "stairs": stairs_footsteps,
    "hills": hills_footsteps,
}
SCENE = {"stairs": "stairs", "hills": "hills"}
TERRAIN = {"stairs", "hills"}


def emit(**kw: object) -> None:
    print(json.dumps(kw), flush=True)


def sweep(name: str, seeds: int, params: WalkingParams) -> None:
    scene = SCENE.get(name, "flat")
    results = [walk_scenario(SCENARIOS[name](), scene=scene, seed=s, params=params) for s in range(seeds)]
    ticks = np.concatenate([np.array(r.tick_s) for r in results])
    ok = [r for r in results if not r.fell]
    steps = SCENARIOS[name]()
    emit(
        bench="walking", scenario=name, runs=seeds, falls=sum(r.fell for r in results),
        fall_rate=sum(r.fell for r in results) / seeds,
        step_duration_s=params.step_duration_s, double_support_ratio=params.double_support_ratio,
        steps=len(steps), scene=scene,
        walk_time_s_mean=float(np.mean([r.time_s for r in results])),
        final_error_m_mean=float(np.mean([r.final_error_m for r in ok])) if ok else None,
        final_error_m_max=float(np.max([r.final_error_m for r in ok])) if ok else None,
        final_yaw_error_rad_max=float(np.max([r.final_yaw_error_rad for r in ok])) if ok else None,
        odometry_error_m_max=float(np.max([r.odometry_error_m for r in ok])) if ok else None,
        tick_ms_mean=float(ticks.mean() * 1e3), tick_ms_p99=float(np.percentile(ticks, 99) * 1e3),
        real_time_factor=float(np.mean([r.real_time_factor for r in results])),
    )


def speed(seeds: int) -> None:
    """Straight 3 m at several step durations: the execution-speed knob."""
    for t_step in (1.0, 0.9, 0.8, 0.7):
        p = WalkingParams(step_duration_s=t_step)
        results = [walk_scenario(patterns.straight(3.0, step_m=0.2), seed=s, params=p) for s in range(seeds)]
        emit(bench="walking_speed", step_duration_s=t_step, speed_m_s=0.2 / t_step, runs=seeds,
             falls=sum(r.fell for r in results),
             final_error_m_max=float(max(r.final_error_m for r in results if not r.fell)) if any(not r.fell for r in results) else None)


def pushes() -> None:
    """Largest base push (0.1 s) survived, forward and sideways, standing and while walking."""
    for mode in ("standing", "walking"):
        for axis, direction in (("x", (1.0, 0.0, 0.0)), ("y", (0.0, 1.0, 0.0))):
            survived = 0.0
            for force in (100, 200, 300, 400, 500, 600, 800, 1000, 1200):
                f = tuple(force * d for d in direction)
                if mode == "standing":
                    r = walk_scenario([], seed=0, pushes=[(0.3, f, 0.1)], extra_s=3.0)
                else:
                    r = walk_scenario(patterns.straight(1.0), seed=0, pushes=[(3.0, f, 0.1)])
                if r.fell:
                    break
                survived = float(force)
            emit(bench="walking_push", mode=mode, axis=axis, duration_s=0.1, largest_survived_n=survived,
                 impulse_ns=survived * 0.1)


def cable() -> None:
    """Tilt of the soles that land on the 5 mm cable vs on the floor (thesis Table 6.1)."""
    from sim.walking.scenarios import attach, make_world, run_until_standing

    world = make_world("cable", seed=5)
    ctrl = attach(world)
    world.run(0.5)
    ctrl.walk(patterns.straight(0.6, step_m=0.2))
    fell, _ = run_until_standing(world, ctrl, 12.0)
    landed = ctrl.take_landed()
    emit(bench="walking_cable", fell=fell,
         tilt_on_cable_rad=[round(s.normal_error_rad, 4) for s in landed if abs(s.planned_position[0] - 0.6) < 0.01],
         tilt_on_floor_rad=[round(s.normal_error_rad, 4) for s in landed if s.planned_position[0] < 0.5],
         z_error_on_cable_m=[round(float(s.position_error_m[2]), 4) for s in landed if abs(s.planned_position[0] - 0.6) < 0.01])


def tick_cost() -> None:
    """Controller compute per tick, side by side: CoM fixed-point iterations of the whole-body IK."""
    from sim.walking.scenarios import attach, make_world, run_until_standing

    for iterations in (1, 2, 3):
        world = make_world("flat", seed=0)
        ctrl = attach(world)
        ctrl.ik.iterations = iterations
        world.run(0.5)
        ctrl.walk(patterns.straight(1.0))
        samples: list[float] = []
        fell, _ = run_until_standing(world, ctrl, 12.0, step_s=0.002,
                                     on_tick=lambda w, c, s=samples: s.append(c.timing.total))
        t = np.array(samples)
        emit(bench="walking_tick", ik_iterations=iterations, fell=fell, ticks=len(t),
             tick_ms_p50=float(np.percentile(t, 50) * 1e3), tick_ms_p99=float(np.percentile(t, 99) * 1e3),
             tick_ms_max=float(t.max() * 1e3), control_period_ms=world.control_period * 1e3)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--quick", action="store_true", help="skip the speed and push sweeps")
    args = ap.parse_args()
    tick_cost()
    for name in SCENARIOS:
        terrain = name in TERRAIN
        sweep(name, max(1, args.seeds // 2) if terrain else args.seeds, TERRAIN_PARAMS if terrain else WalkingParams())
    cable()
    if not args.quick:
        pushes()
        speed(max(1, args.seeds // 5))


if __name__ == "__main__":
    main()
