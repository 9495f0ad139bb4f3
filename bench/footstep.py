"""Benchmark of footstep planning (thesis Tables 4.1, 4.2, 4.3) and the quantisation sweep.

Runs in one process, side by side: the collaborative planner with the environment-plane approximation
(optimistic, Alg. 6) and without it (lazy, Alg. 5), and the separative baseline (whole-cloud region
growing, or Open3D planar patches, then planning on the planes), on synthetic flat, stairs and hills
clouds with goals about 3 m away, and on clouds sensed by the sim's rolling laser in its stairs and hills
scenes (through the heightmap); then a sweep over the quantisation step; then the cloud-size scaling
of both approaches; then heightmap pipeline timings. One JSON object per line on stdout.

    .venv/bin/python bench/footstep.py [--repeat N] [--quick]
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from domain.footstep import terrain  # noqa: E402
from domain.footstep.params import PerceptionMode, PlannerParams  # noqa: E402
from domain.footstep.perceiver import LocalPerceiver  # noqa: E402
from domain.footstep.plane_perceiver import PlanePerceiver  # noqa: E402
from domain.footstep.planner import plan  # noqa: E402
from domain.footstep.request import PlanRequest, PlanResult, Pose2D  # noqa: E402
from domain.footstep.segmentation import planar_patches, region_growing  # noqa: E402
from domain.heightmap import (  # noqa: E402
    GridSpec,
    build,
    fill_holes,
    integrate,
    match_scans,
    planar_transform,
    virtual_scan,
)

TERRAINS: dict[str, Callable[[], terrain.Terrain]] = {
    "flat": lambda: terrain.flat(length=4.5, width=2.5),
    "stairs": lambda: terrain.stairs(n_steps=5, riser=0.13, tread=0.28, run_up=0.8, landing=1.2, width=2.5),
    "hills": lambda: terrain.hills(length=4.5, width=2.5, amplitude=0.08),
}
GOALS: dict[str, tuple[float, float, float]] = {"straight": (3.0, 0.0, 0.0), "turn": (2.8, 0.8, 0.6)}
SWEEP_TERRAINS: dict[str, Callable[[], terrain.Terrain]] = {
    **TERRAINS,
    **{f"cluttered{seed}": (lambda seed=seed: terrain.cluttered(seed=seed)) for seed in (0, 2, 5, 6)},
}


@dataclass(frozen=True)
class Scene:
    """A cloud sensed in the simulator, as the planner sees it (ground frame of the standing robot)."""

    name: str
    points: np.ndarray
    start: tuple[float, float, float]
    t_heightmap: float
    raw_points: int


def emit(**row: object) -> None:
    print(json.dumps(row), flush=True)


def path_length(r: PlanResult) -> float:
    pts = [np.array([s.x, s.y]) for s in r.steps]
    return float(sum(np.linalg.norm(b - a) for a, b in zip(pts, pts[1:], strict=False)))


def collaborative(t: terrain.Terrain | Scene, goal: tuple[float, float, float], params: PlannerParams) -> dict:
    c0 = time.perf_counter()
    per = LocalPerceiver(t.points, params)
    t_index = time.perf_counter() - c0
    r = plan(PlanRequest.standing(Pose2D(*t.start), Pose2D(*goal), params, start_z=0.0), per)
    s = r.stats
    return dict(status=r.status.value, steps=len(r.steps), t_total=t_index + s.t_total,
                t_P=t_index + s.t_perception, t_M=s.t_planning, t_index=t_index, t_search=s.t_total,
                open=s.open_pushed, open_left=s.open_left, closed=s.closed, expanded=s.expanded,
                plane_fits=s.plane_fits, support_checks=s.support_checks, refined=s.refined,
                path_m=path_length(r), reason=r.reason)


def separative(t: terrain.Terrain | Scene, goal: tuple[float, float, float], params: PlannerParams,
               segmenter: str) -> dict:
    seg = region_growing(t.points) if segmenter == "region_growing" else planar_patches(t.points)
    c0 = time.perf_counter()
    per = PlanePerceiver(seg, params)
    t_index = time.perf_counter() - c0
    r = plan(PlanRequest.standing(Pose2D(*t.start), Pose2D(*goal), params, start_z=0.0), per)
    s = r.stats
    t_model = seg.t_normals + seg.t_segment
    return dict(status=r.status.value, steps=len(r.steps), t_total=t_model + t_index + s.t_total,
                t_P=t_model + t_index + s.t_perception, t_M=s.t_planning, t_normals=seg.t_normals,
                t_segment=seg.t_segment, planes=len(seg.planes), planar_fraction=float((seg.labels >= 0).mean()),
                open=s.open_pushed, open_left=s.open_left, closed=s.closed, expanded=s.expanded,
                path_m=path_length(r), reason=r.reason)


def median_rows(fn: Callable[[], dict], repeat: int) -> dict:
    rows = [fn() for _ in range(repeat)]
    out = dict(rows[0])
    for k in ("t_total", "t_P", "t_M", "t_index", "t_search", "t_normals", "t_segment"):
        if k in out:
            out[k] = round(statistics.median(r[k] for r in rows), 5)
    out["repeat"] = repeat
    return out


APPROACHES = ["collaborative/plane", "collaborative/no_plane", "separative/region_growing",
              "separative/planar_patches"]


def compare(env: str, t: terrain.Terrain | Scene, gname: str, goal: tuple[float, float, float], repeat: int,
            **extra: object) -> None:
    """One row per approach on one cloud and goal; separative rows say how many times slower they are."""
    best_collab = None
    for approach in APPROACHES:
        if approach.startswith("collaborative"):
            mode = PerceptionMode.OPTIMISTIC if approach == "collaborative/plane" else PerceptionMode.LAZY
            params = PlannerParams(mode=mode, time_budget=5.0)
            row = median_rows(lambda params=params: collaborative(t, goal, params), repeat)
            if row["status"] == "reached" and (best_collab is None or row["t_total"] < best_collab):
                best_collab = row["t_total"]
        else:
            params = PlannerParams(time_budget=5.0)
            seg = approach.split("/")[1]
            row = median_rows(lambda params=params, seg=seg: separative(t, goal, params, seg), max(1, repeat // 2))
            if best_collab:
                row["x_slower_than_collaborative"] = round(row["t_total"] / best_collab, 1)
        emit(table="4.1/4.3", env=env, goal=gname, goal_pose=goal, points=len(t.points), approach=approach,
             **extra, **row)


def tables(repeat: int) -> None:
    for env, make in TERRAINS.items():
        t = make()
        for gname, goal in GOALS.items():
            compare(env, t, gname, goal, repeat)


def sensed(repeat: int) -> None:
    """Clouds sensed by the sim's rolling laser (half a turn, robot standing), through the heightmap."""
    try:
        scenes = {"sim_stairs": ("stairs", (2.3, 0.0, 0.0)), "sim_hills": ("hills", (3.0, 0.0, 0.0))}
        for env, (scene, goal) in scenes.items():
            sc = sensed_scene(scene)
            emit(table="sensed", env=env, raw_points=sc.raw_points, heightmap_points=len(sc.points),
                 t_heightmap=round(sc.t_heightmap, 5))
            compare(env, sc, "straight", goal, repeat, t_heightmap=round(sc.t_heightmap, 5))
    except ImportError as e:  # the sim is optional for this benchmark
        emit(table="sensed", skipped=f"sim not importable: {e}")


def sensed_scene(scene: str, spin_rate: float = 1.0) -> Scene:
    """Run the sim standing with the laser on for half a turn; place the cloud in the ground frame of the
    feet by leg kinematics and the IMU (no ground truth), crop, and build the filled heightmap (n = 2)."""
    import pinocchio as pin

    from domain.robot import talos
    from domain.robot.model import load_talos
    from sim.sensors.laser import assemble
    from sim.world.world import SimWorld

    w = SimWorld(scene=scene, seed=0, laser_on=True)
    w.set_laser_rate(spin_rate)
    w.run(w.laser_config.half_turn_s + 0.05)
    pts, _ = assemble(w.laser())
    pr = w.proprio()
    rm = load_talos()
    m, d = rm.model, rm.model.createData()
    q = rm.neutral()
    for name, v in zip(talos.ACTUATED_JOINTS, pr.q, strict=True):
        q[rm.q_index(name)] = v
    q[3:7] = pr.imu_orientation  # (x, y, z, w), world frame; yaw of the start pose is 0
    pin.framesForwardKinematics(m, d, q)
    mid = sum(d.oMf[m.getFrameId(talos.SOLE_FRAMES[s])].translation for s in ("left", "right")) / 2
    base = d.oMf[m.getFrameId(talos.BASE_FRAME)].homogeneous
    cloud = pts.astype(float) @ base[:3, :3].T + (base[:3, 3] - mid)
    c = time.perf_counter()
    roi = cloud[(cloud[:, 0] > -0.6) & (cloud[:, 0] < 4.5) & (np.abs(cloud[:, 1]) < 2.0)]
    hm = fill_holes(build(roi, GridSpec(-0.6, -2.0, 0.02, 255, 200)), 2)
    points = hm.to_points()
    return Scene(f"sim_{scene}", points, (0.0, 0.0, 0.0), time.perf_counter() - c, len(roi))


def sweep(repeat: int) -> None:
    for env, make in SWEEP_TERRAINS.items():
        t = make()
        goals = GOALS if not env.startswith("cluttered") else {"straight": t.goal}
        for gname, goal in goals.items():
            for dxy in (0.02, 0.04, 0.08, 0.12):
                for dth in (0.1, 0.2, 0.3):
                    params = PlannerParams(dx=dxy, dy=dxy, dtheta=dth, time_budget=2.0)
                    row = median_rows(lambda params=params, t=t, goal=goal: collaborative(t, goal, params), repeat)
                    emit(table="quantisation_sweep", env=env, goal=gname, dx=dxy, dtheta=dth,
                         **{k: row[k] for k in ("status", "steps", "path_m", "t_total", "t_P", "t_M", "open", "closed",
                                                "repeat")})


def scaling(repeat: int) -> None:
    """Field of view and density: the separative cost grows with the cloud, the collaborative one barely."""
    for spacing, width in ((0.03, 2.0), (0.02, 2.5), (0.015, 4.0), (0.01, 4.0)):
        t = terrain.stairs(n_steps=5, riser=0.13, tread=0.28, run_up=0.8, landing=1.2, width=width, spacing=spacing)
        goal = GOALS["straight"]
        params = PlannerParams(time_budget=5.0)
        col = median_rows(lambda params=params, t=t, goal=goal: collaborative(t, goal, params), repeat)
        sep = median_rows(lambda params=params, t=t, goal=goal: separative(t, goal, params, "region_growing"), 1)
        emit(table="cloud_scaling", env="stairs", spacing=spacing, width=width, points=len(t.points),
             collaborative_t_total=col["t_total"], collaborative_status=col["status"],
             separative_t_total=sep["t_total"], separative_status=sep["status"],
             ratio=round(sep["t_total"] / col["t_total"], 1))


def index_comparison(repeat: int) -> None:
    """The 2-D grid index against a kd-tree per query, for the planner's two questions: the points around
    a footstep (candidate extraction) and whether each sole sample has a point within dr (support)."""
    from scipy.spatial import cKDTree

    from domain.footstep.geometry import SOLE_SAMPLES_LOCAL, Plane, sole_pose

    t = TERRAINS["stairs"]()
    rng = np.random.default_rng(0)
    params = PlannerParams()
    poses = np.column_stack((rng.uniform(0, 3.5, 2000), rng.uniform(-1, 1, 2000), rng.uniform(-np.pi, np.pi, 2000)))
    reach = float(np.hypot(0.105, 0.065) + params.support_radius)
    out: dict[str, list[float]] = {k: [] for k in ("grid_build", "kdtree_build", "grid_gather", "kdtree_gather",
                                                    "grid_support", "kdtree_support", "grid_full_check")}
    for _ in range(repeat):
        c = time.perf_counter()
        per = LocalPerceiver(t.points, params)
        out["grid_build"].append(time.perf_counter() - c)  # kd-tree build: 3-D and 2-D trees below
        c = time.perf_counter()
        tree = cKDTree(t.points)
        tree2 = cKDTree(t.points[:, :2])
        out["kdtree_build"].append(time.perf_counter() - c)
        c = time.perf_counter()
        fps = [per.footprint(x, y, th) for x, y, th in poses]
        out["grid_gather"].append((time.perf_counter() - c) / len(poses))
        c = time.perf_counter()
        for x, y, th in poses:
            cand = t.points[tree2.query_ball_point((x, y), reach, p=np.inf)]  # the same xy box
            cs, sn = np.cos(th), np.sin(th)
            lx = cs * (cand[:, 0] - x) + sn * (cand[:, 1] - y)
            ly = cs * (cand[:, 1] - y) - sn * (cand[:, 0] - x)
            _ = cand[(np.abs(lx) <= 0.105 + 0.03) & (np.abs(ly) <= 0.065 + 0.03)]
        out["kdtree_gather"].append((time.perf_counter() - c) / len(poses))
        planes = [Plane.horizontal(float(t.height(np.array(x), np.array(y)))) for x, y, _ in poses]
        c = time.perf_counter()
        for fp, pl in zip(fps, planes, strict=True):
            pose = sole_pose(fp.x, fp.y, fp.theta, pl)
            q = SOLE_SAMPLES_LOCAL @ pose[:3, :3].T + pose[:3, 3]
            d2 = ((fp.points[:, None, :] - q[None]) ** 2).sum(axis=2)
            _ = (d2 < params.support_radius**2).any(axis=0).all()
        out["grid_support"].append((time.perf_counter() - c) / len(poses))
        c = time.perf_counter()
        for fp, pl in zip(fps, planes, strict=True):
            per.check(fp, pl)
        out["grid_full_check"].append((time.perf_counter() - c) / len(poses))
        c = time.perf_counter()
        for (x, y, th), pl in zip(poses, planes, strict=True):
            pose = sole_pose(x, y, th, pl)
            q = SOLE_SAMPLES_LOCAL @ pose[:3, :3].T + pose[:3, 3]
            d, _ = tree.query(q, distance_upper_bound=params.support_radius)
            _ = np.isfinite(d).all()
        out["kdtree_support"].append((time.perf_counter() - c) / len(poses))
    emit(table="index", points=len(t.points), queries=len(poses),
         note="support = is each of the 5 sole samples within dr of a point (grid: against the gathered "
              "footprint points); grid_full_check = the planner's check (support, clearance, surface fit)",
         **{f"t_{k}": round(statistics.median(v), 7) for k, v in out.items()})


def heightmap(repeat: int) -> None:
    t = terrain.stairs(n_steps=5, riser=0.13, tread=0.28, run_up=0.8, landing=1.2, width=4.0, spacing=0.01)
    rng = np.random.default_rng(0)
    sparse = t.points[rng.random(len(t.points)) < 0.3]
    spec = GridSpec(-0.5, -2.0, 0.02, 225, 200)
    timings: dict[str, list[float]] = {"build": [], "fill_n2": [], "integrate": [], "scan": [], "icp": []}
    for _ in range(repeat):
        c = time.perf_counter()
        hm = build(sparse, spec)
        timings["build"].append(time.perf_counter() - c)
        c = time.perf_counter()
        filled = fill_holes(hm, 2)
        timings["fill_n2"].append(time.perf_counter() - c)
        c = time.perf_counter()
        integrate(hm, sparse, planar_transform(-0.1, 0.0, 0.02))
        timings["integrate"].append(time.perf_counter() - c)
        walls = np.column_stack((rng.uniform(-3, 3, 20000), np.full(20000, 2.0), rng.uniform(0, 2, 20000)))
        c = time.perf_counter()
        s1 = virtual_scan(walls, 1.0)
        timings["scan"].append(time.perf_counter() - c)
        c = time.perf_counter()
        match_scans(s1.points, s1.points + 0.01)
        timings["icp"].append(time.perf_counter() - c)
    emit(table="heightmap", cloud_points=len(sparse), cells=spec.nx * spec.ny, coverage_raw=round(hm.coverage, 3),
         coverage_filled=round(filled.coverage, 3),
         **{f"t_{k}": round(statistics.median(v), 5) for k, v in timings.items()})


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--quick", action="store_true", help="tables only, fewer repeats")
    args = ap.parse_args()
    tables(args.repeat)
    sensed(args.repeat)
    if args.quick:
        return
    sweep(max(1, args.repeat // 2))
    scaling(args.repeat)
    index_comparison(args.repeat)
    heightmap(args.repeat)


if __name__ == "__main__":
    main()
