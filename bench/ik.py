"""Benchmark of the whole-body IK and its quality-time tables; prints one JSON object per line.

Run: .venv/bin/python bench/ik.py [--quick] [--tables DIR]
- single-waypoint reach times (cold start from half-sitting) for N_collision 0 / 30 / all: p50, p99;
  the target is <= 5 ms at 30 pairs;
- distance query cost per pair, convex hulls (used) vs the original BVH meshes, side by side;
- door trajectory time vs N_collision (thesis Fig. 7.2) and vs N_traj (Fig. 7.3), per-waypoint p50/p99;
- the door task's q_M table (Fig. 7.15; N_traj,min = 5, N_traj,max = 20) and q_E curve (Fig. 7.16);
- with --tables DIR, the two tables are written there as JSON and CSV (the scheduler's data).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

import numpy as np
import pinocchio as pin

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from domain.ik import (  # noqa: E402
    IkParams,
    ReachProblem,
    TrajectoryProblem,
    door_opening_path,
    frame_pose,
    load_ik_model,
    solve_reach,
    solve_trajectory,
)
from domain.motion_quality.execution_quality import execution_table, speed_samples  # noqa: E402
from domain.motion_quality.measure import measure_planning, planning_table  # noqa: E402
from domain.robot.model import load_talos  # noqa: E402
from domain.stance.standing import StandPose, standing_configuration  # noqa: E402

LEVER_GRASP = np.column_stack([[0, -1, 0], [0, 0, 1], [-1, 0, 0]]).astype(float)


def emit(**fields: object) -> None:
    print(json.dumps(fields), flush=True)


def pct(values: list[float], p: float) -> float:
    return float(np.percentile(values, p)) if values else float("nan")


def door_problem(q0: np.ndarray) -> TrajectoryProblem:
    grasp = pin.SE3(LEVER_GRASP, np.array([0.6, 0.3, 1.0]))
    path = door_opening_path(
        grasp, np.array([0.6, 0.38, 1.0]), np.array([-1.0, 0.0, 0.0]), np.array([0.6, -0.45, 1.0])
    )
    return TrajectoryProblem("left", path, q0)


def reach_targets(q0: np.ndarray, n: int) -> list[tuple[str, pin.SE3]]:
    """Seeded reachable targets: the current hand pose moved 10-40 cm forward/up/inward."""
    rng = np.random.default_rng(0)
    out = []
    for k in range(n):
        arm = "left" if k % 2 == 0 else "right"
        start = frame_pose(q0, arm)
        side = 1.0 if arm == "left" else -1.0
        offset = np.array([rng.uniform(0.1, 0.35), -side * rng.uniform(0.0, 0.2), rng.uniform(0.05, 0.3)])
        rot = start.rotation @ pin.exp3(rng.uniform(-0.3, 0.3, 3))
        out.append((arm, pin.SE3(rot, start.translation + offset)))
    return out


def bench_single(q0: np.ndarray, quick: bool) -> None:
    ik = load_ik_model()
    targets = reach_targets(q0, 20 if quick else 60)
    variants = [(0, 300.0), (30, 300.0), (30, 30.0), (ik.n_pairs, 300.0)]
    for n, leg_weight in variants:  # leg_weight 30: legs move freely, fewer iterations, more sway
        params = IkParams(n_collision=n, leg_weight=leg_weight)
        solve_reach(ReachProblem(targets[0][0], targets[0][1], q0), params)  # warm caches
        times, cpu, iters, feasible, sway = [], [], [], 0, []
        for arm, target in targets:
            c0 = time.process_time()
            r = solve_reach(ReachProblem(arm, target, q0), params)
            cpu.append((time.process_time() - c0) * 1e3)
            times.append(r.compute_time_s * 1e3)
            iters.append(r.iterations)
            sway.append(float(np.linalg.norm(r.q[:2] - q0[:2])))
            feasible += r.feasible
        emit(
            bench="single_waypoint_reach", n_collision=n, leg_weight=leg_weight, runs=len(targets), feasible=feasible,
            p50_ms=pct(times, 50), p99_ms=pct(times, 99), cpu_p50_ms=pct(cpu, 50), cpu_p99_ms=pct(cpu, 99),
            mean_iterations=float(np.mean(iters)), max_iterations=int(np.max(iters)),
            max_pelvis_sway_m=float(np.max(sway)),
            target_ms=5.0 if n == 30 else None,
        )


def bench_distance_variants() -> None:
    """Per-pair distance cost: hull geometry (used) vs the robot's BVH meshes, same pairs, same posture."""
    ik = load_ik_model()
    robot = load_talos()
    q_full = standing_configuration(StandPose(0, 0, 0))
    for name, model, geom, q in (
        ("convex_hulls", ik.model, ik.collision, ik.reduce(q_full)),
        ("bvh_meshes", robot.model, robot.collision, q_full),
    ):
        data = model.createData()
        gdata = pin.GeometryData(geom)
        pin.forwardKinematics(model, data, q)
        pin.updateGeometryPlacements(model, data, geom, gdata)
        reps = 3 if name == "bvh_meshes" else 200
        t = time.perf_counter()
        for _ in range(reps):
            pin.computeDistances(geom, gdata)
        per_pair = (time.perf_counter() - t) / reps / len(geom.collisionPairs)
        emit(bench="distance_query", variant=name, pairs=len(geom.collisionPairs), us_per_pair=per_pair * 1e6)


def bench_trajectory(q0: np.ndarray, quick: bool) -> None:
    ik = load_ik_model()
    problem = door_problem(q0)
    reps = 2 if quick else 5
    all_wp: list[float] = []
    n_cols = [0, 10, 30, 100, 300, ik.n_pairs]
    for n in n_cols:  # Fig. 7.2
        times, wp, feasible = [], [], True
        for _ in range(reps):
            r = solve_trajectory(problem, IkParams(n_collision=n, n_traj=10))
            times.append(r.compute_time_s * 1e3)
            wp.extend(w.compute_time_s * 1e3 for w in r.waypoints)
            feasible &= r.feasible
        all_wp.extend(wp)
        emit(bench="door_time_vs_n_collision", n_traj=10, n_collision=n, feasible=feasible,
             median_ms=pct(times, 50), waypoint_p50_ms=pct(wp, 50), waypoint_p99_ms=pct(wp, 99))
    for n_traj in (5, 8, 11, 14, 17, 20):  # Fig. 7.3
        times, wp, feasible = [], [], True
        for _ in range(reps):
            r = solve_trajectory(problem, IkParams(n_collision=30, n_traj=n_traj))
            times.append(r.compute_time_s * 1e3)
            wp.extend(w.compute_time_s * 1e3 for w in r.waypoints)
            feasible &= r.feasible
        all_wp.extend(wp)
        emit(bench="door_time_vs_n_traj", n_collision=30, n_traj=n_traj, feasible=feasible,
             median_ms=pct(times, 50), waypoint_p50_ms=pct(wp, 50), waypoint_p99_ms=pct(wp, 99))
    emit(bench="door_waypoints_all_runs", waypoints=len(all_wp), p50_ms=pct(all_wp, 50), p99_ms=pct(all_wp, 99))


def bench_tables(q0: np.ndarray, quick: bool, out: Path | None) -> None:
    ik = load_ik_model()
    problem = door_problem(q0)
    n_cols = [0, 30, 100, ik.n_pairs] if quick else [0, 10, 20, 30, 50, 100, 200, 400, ik.n_pairs]
    n_trajs = [5, 10, 20] if quick else [5, 8, 11, 14, 17, 20]
    ms = measure_planning(problem, n_cols, n_trajs, n_traj_min=5, n_traj_max=20, repeats=1 if quick else 3)
    table_m = planning_table("M:door", ms, notes="door opening, left arm, N_traj,min 5, N_traj,max 20 (thesis 7.3)")
    frontier = {id(e) for e in table_m.frontier}
    for m, e in zip(ms, table_m.entries, strict=True):
        emit(bench="door_qm_table", n_collision=m.n_collision, n_traj=m.n_traj, t_m_ms=m.time_s * 1e3,
             q_m=m.quality, feasible=m.feasible, on_frontier=id(e) in frontier)
    ref = solve_trajectory(problem, IkParams(n_collision=30, n_traj=10, com_mode="hold"))  # thesis 7.2.2
    samples = speed_samples(ref.q_trajectory, "left")
    for s in samples:
        emit(bench="door_qe_curve", speed_fraction=s.speed_fraction, t_e_s=s.duration_s, d_zmp_m=s.d_zmp_m,
             q_zmp=s.q_zmp, q_impulse=s.q_impulse, q_e=s.quality)
    table_e = execution_table("E:door", samples)
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        for table, stem in ((table_m, "ik_door_qm"), (table_e, "ik_door_qe")):
            (out / f"{stem}.json").write_text(json.dumps(table.to_dict(), indent=1))
            (out / f"{stem}.csv").write_text(table.to_csv())
        emit(bench="tables_written", directory=str(out), files=["ik_door_qm.json", "ik_door_qm.csv", "ik_door_qe.json", "ik_door_qe.csv"])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer runs and combinations")
    parser.add_argument("--tables", type=Path, default=None, help="write the q_M and q_E tables (JSON, CSV) here")
    args = parser.parse_args()
    t0 = time.perf_counter()
    load_ik_model()
    emit(bench="model_build", seconds=time.perf_counter() - t0, pairs=load_ik_model().n_pairs,
         load_average=list(os.getloadavg()), cpus=os.cpu_count())
    q0 = standing_configuration(StandPose(0.0, 0.0, 0.0))
    bench_single(q0, args.quick)
    bench_distance_variants()
    bench_trajectory(q0, args.quick)
    bench_tables(q0, args.quick, args.tables)


if __name__ == "__main__":
    main()
