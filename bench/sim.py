"""Benchmark of the simulated world: real-time factor alone and with sensors, cloud sizes and rates, CPU share.

Run: .venv/bin/python bench/sim.py [--seconds S]. Prints one JSON object per line. The CPU share
is process CPU time over wall time while stepping as fast as possible (below 1 when other
processes compete for the cores); `rtf_per_cpu` is sim seconds per CPU second, the figure that
does not depend on that contention; paced at real time the sim needs 1/rtf_per_cpu of one core
(`core_share_at_real_time`) of this machine's `cpus` cores.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time

# this file is bench/sim.py: keep `import sim` pointing at the package, not at this script
_HERE = os.path.dirname(os.path.abspath(__file__))
sys.path[:] = [p for p in sys.path if os.path.abspath(p or ".") != _HERE]
sys.path.insert(0, os.path.dirname(_HERE))

import numpy as np  # noqa: E402

from sim.sensors import CameraConfig, LaserConfig  # noqa: E402
from sim.world import SimWorld  # noqa: E402


def _run(world: SimWorld, seconds: float, camera_hz: float = 0.0) -> dict:
    world.laser()  # lines from the warm-up do not count
    next_cam = world.time
    frames = 0
    cam_points = []
    laser_points = 0
    lines = 0
    wall0, cpu0 = time.perf_counter(), time.process_time()
    end = world.time + seconds
    while world.time < end - 1e-9:
        world.step(5)
        if camera_hz > 0 and world.time >= next_cam:
            image = world.depth_camera()
            cam_points.append(len(image.points))
            frames += 1
            next_cam += 1.0 / camera_hz
        if world.laser_on:
            got = world.laser()
            lines += len(got)
            laser_points += sum(len(ln.points) for ln in got)
    wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0
    rtf = seconds / wall
    out = {
        "sim_s": seconds,
        "wall_s": round(wall, 3),
        "rtf": round(rtf, 2),
        "cpu_over_wall": round(cpu / wall, 2),
        "rtf_per_cpu": round(seconds / cpu, 2),
        "core_share_at_real_time": round(cpu / seconds, 3),
        "cpus": os.cpu_count(),
        "fallen": world.truth().fallen,
    }
    if frames:
        out |= {
            "camera_frames": frames,
            "camera_hz": camera_hz,
            "camera_points_per_frame": int(np.mean(cam_points)),
        }
    if lines:
        half = world.laser_config.half_turn_s
        out |= {
            "laser_lines_per_s": round(lines / seconds, 1),
            "laser_points_per_s": int(laser_points / seconds),
            "laser_half_turn_s": round(half, 3),
            "laser_points_per_half_turn": int(laser_points / seconds * half),
        }
    return out


def _time_call(fn, n: int) -> float:
    t0 = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - t0) / n


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seconds", type=float, default=6.0)
    args = parser.parse_args()
    s = args.seconds
    variants = [
        ("alone", "flat", dict(), 0.0),
        ("alone_table", "table", dict(), 0.0),
        ("alone_dt1ms", "flat", dict(timestep=0.001, control_period=0.002), 0.0),
        ("alone_ctrl4ms", "flat", dict(control_period=0.004), 0.0),
        (
            "laser_1.0rad_s",
            "table",
            dict(laser_on=True, laser=LaserConfig(spin_rate_rad_s=1.0)),
            0.0,
        ),
        (
            "laser_0.5rad_s",
            "table",
            dict(laser_on=True, laser=LaserConfig(spin_rate_rad_s=0.5)),
            0.0,
        ),
        ("camera_10hz", "table", dict(), 10.0),
        ("all_sensors", "table", dict(laser_on=True), 10.0),
        (
            "all_sensors_hires",
            "table",
            dict(
                laser_on=True,
                laser=LaserConfig(rays_per_line=720),
                camera=CameraConfig(width=320, height=240),
            ),
            10.0,
        ),
    ]
    for name, scene, kwargs, cam_hz in variants:
        world = SimWorld(scene, seed=0, **kwargs)
        world.command_trajectory(["head_1_joint"], [0.5], [[0.6]])
        world.run(0.5)
        print(
            json.dumps({"bench": "sim", "variant": name, "scene": scene} | _run(world, s, cam_hz)),
            flush=True,
        )
    for name, cfg in (
        ("160x120", CameraConfig()),
        ("320x240", CameraConfig(width=320, height=240)),
    ):
        world = SimWorld("table", seed=0, camera=cfg)
        ms = _time_call(world.depth_camera, 20) * 1e3
        print(
            json.dumps(
                {
                    "bench": "sim",
                    "variant": f"camera_capture_{name}",
                    "ms_per_frame": round(ms, 2),
                    "points": len(world.depth_camera().points),
                }
            ),
            flush=True,
        )
    world = SimWorld("table", seed=0)
    ms = _time_call(world.proprio, 200) * 1e3
    print(json.dumps({"bench": "sim", "variant": "proprio_read", "ms": round(ms, 3)}), flush=True)
    ms = _time_call(world.truth, 200) * 1e3
    print(json.dumps({"bench": "sim", "variant": "truth_read", "ms": round(ms, 3)}), flush=True)
    t0 = time.perf_counter()
    SimWorld("table", seed=0)
    print(
        json.dumps(
            {"bench": "sim", "variant": "build_world", "s": round(time.perf_counter() - t0, 3)}
        ),
        flush=True,
    )


if __name__ == "__main__":
    main()
