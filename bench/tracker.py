"""Benchmark of the 6-DoF point-cloud tracker (thesis Table 5.3, Figs. 5.25-5.27, eq. 7.14-7.15).

One process, side by side, on synthetic rendered sequences with ground truth (12,288-point
frames from a head camera about 1 m away; domain/tracking/synthetic.py):

  nn        nearest-neighbour backend: voxel grid + distance transform vs scipy cKDTree
  particles per-frame time and error vs particle count 100..2000 (KLD off, as thesis 5.7.3)
  d_voxel   per-frame time and error vs reference voxel size 0.005..0.03 m
  threads   1 vs 2 worker threads
  accuracy  6-DoF RMS error per object (bottle, box, door handle), defaults and fixed 500,
            with and without back-face culling (viewpoint given)
  stable    compute time per frame in Stable vs Tracking (change detection on)
  models    fitted time and error models of d_voxel and of the particle count (eq. 7.14-7.15)

    .venv/bin/python bench/tracker.py [--quick]

One JSON object per line on stdout. Timings: ms_median/fps are wall-clock medians of the
per-frame compute time (inflated when other processes share the 2 cores); cpu_ms_median/fps_cpu
are process CPU time per frame (all threads), the cost of the algorithm itself.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np
from scipy.optimize import curve_fit

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from domain.tracking import ObjectTracker, TrackerParams, TrackState, reference_from_shapes  # noqa: E402
from domain.tracking.rotation import euler_to_matrix, rotation_angle_between, wrap_angle  # noqa: E402
from domain.tracking.synthetic import SEQUENCES, Sequence  # noqa: E402

ALPHA_Q = 30.0  # eq. 7.15


def emit(row: dict) -> None:
    print(json.dumps(row), flush=True)


def run(seq: Sequence, params: TrackerParams, seed: int = 2, cull: bool = True) -> dict:
    ref = reference_from_shapes(seq.obj.shapes, 0.004, seq.name)
    tr = ObjectTracker(ref, seq.frames[0].truth_pose, params, np.random.default_rng(seed))
    err, rot, times, cpu, states, parts = [], [], [], [], [], []
    for f in seq.frames:
        c0 = time.process_time()
        e = tr.update(f.xyz, f.rgb, f.stamp, viewpoint=seq.viewpoint if cull else None)
        cpu.append(time.process_time() - c0)
        d = e.pose - f.truth_pose
        d[3:] = wrap_angle(d[3:])
        err.append(d)
        rot.append(float(rotation_angle_between(euler_to_matrix(e.pose[3:]), f.truth[:3, :3])))
        times.append(e.compute_time)
        states.append(e.state)
        parts.append(e.particles)
    tr.close()
    err_a = np.array(err)
    times_a = np.array(times)
    tracking = np.array([s is TrackState.TRACKING for s in states])
    stable = np.array([s is TrackState.STABLE for s in states])
    rms = np.sqrt(np.mean(err_a**2, axis=0))
    t_track = times_a[tracking] if tracking.any() else times_a
    cpu_a = np.array(cpu)
    cpu_track = cpu_a[tracking] if tracking.any() else cpu_a
    return {
        "ref_points": tr.reference_points,
        "frame_points": int(np.mean([len(f.xyz) for f in seq.frames])),
        "frames": len(seq.frames),
        "ms_median": round(float(np.median(t_track)) * 1e3, 2),
        "ms_mean": round(float(np.mean(t_track)) * 1e3, 2),
        "fps": round(1.0 / float(np.median(t_track)), 1),
        "cpu_ms_median": round(float(np.median(cpu_track)) * 1e3, 2),
        "fps_cpu": round(1.0 / max(float(np.median(cpu_track)), 1e-6), 1),
        "particles_mean": round(float(np.mean([p for p in parts if p])), 1),
        "rms_t_mm": round(float(np.sqrt(np.mean(np.sum(err_a[:, :3] ** 2, axis=1)))) * 1e3, 2),
        "rms_rot_deg": round(float(np.degrees(np.sqrt(np.mean(np.square(rot))))), 2),
        "max_t_mm": round(float(np.max(np.linalg.norm(err_a[:, :3], axis=1))) * 1e3, 2),
        "rms_xyz_mm": [round(float(v) * 1e3, 2) for v in rms[:3]],
        "rms_rpy_deg": [round(float(np.degrees(v)), 2) for v in rms[3:]],
        "stable_share": round(float(stable.mean()), 3),
        "ms_stable_median": round(float(np.median(times_a[stable])) * 1e3, 3) if stable.any() else None,
        "lost_frames": int(sum(s is TrackState.LOST for s in states)),
    }


def voxel_for_points(seq: Sequence, target: int) -> float:
    """The d_voxel (0.1 mm grid) whose downsampled full-surface reference is closest to target points."""
    ref = reference_from_shapes(seq.obj.shapes, 0.004, seq.name)
    from domain.tracking.voxel import voxel_downsample

    best = min(
        (abs(len(voxel_downsample(ref.points, ref.colours, d)[0]) - target), d)
        for d in np.arange(0.008, 0.03, 0.0005)
    )
    return round(float(best[1]), 4)


def sim_row(frames: int) -> dict:
    """The tracker on the simulator's depth camera (sim/): TALOS looks at the table bottle, slid 10 cm."""
    from domain.tracking.cluster import reference_from_first_view
    from domain.tracking.planes import PlaneQuery, choose_plane, segment_planes
    from domain.tracking.shapes import Cylinder, Paint
    from sim.scenes import catalog
    from sim.world import SimWorld

    def cloud(img):
        t = img.camera_in_base
        return (img.points.astype(np.float64) @ t[:3, :3].T + t[:3, 3]).astype(np.float32), img.colors, t[:3, 3]

    w = SimWorld("table", seed=0, robot_start=(-0.4, 0.0, 0.0))
    end = w.command_trajectory(["head_1_joint", "head_2_joint"], [1.0], [[0.75, 0.24]])
    while w.time < end + 0.2:
        w.step(50)
    xyz, rgb, _ = cloud(w.depth_camera())
    top = choose_plane(segment_planes(xyz), PlaneQuery(direction=(0, 0, 1), area=0.66))
    _, pose0 = reference_from_first_view(xyz, rgb, top, name="plastic_bottle")
    ref = reference_from_shapes(
        (Cylinder(catalog.BOTTLE_RADIUS_M, catalog.BOTTLE_HALF_HEIGHT_M, Paint((0.2, 0.8, 0.9))),), 0.004
    )
    tr = ObjectTracker(ref, pose0, TrackerParams(), np.random.default_rng(0), frame="base_link",
                       initial_spread=np.array([0.015, 0.015, 0.015, 0.05, 0.05, 0.05]))
    errs, tilts, cpu, wall, npts, states = [], [], [], [], [], []
    for k in range(frames):
        if 30 <= k < 55:
            w.disturb("slide", object="plastic_bottle", dx=0.0, dy=-0.004)
        w.step(17)
        xyz, rgb, origin = cloud(w.depth_camera())
        c0 = time.process_time()
        e = tr.update(xyz, rgb, w.time, frame="base_link", viewpoint=origin)
        cpu.append(time.process_time() - c0)
        wall.append(e.compute_time)
        npts.append(len(xyz))
        states.append(e.state)
        truth = np.linalg.inv(w.truth().base.matrix()) @ w.truth().objects["plastic_bottle"].matrix()
        errs.append(np.linalg.norm(e.pose[:3] - truth[:3, 3]))
        axis = euler_to_matrix(e.pose[3:])[:, 2]
        tilts.append(float(np.degrees(np.arccos(np.clip(abs(axis @ truth[:3, 2]), 0, 1)))))
    tracking = np.array([s is TrackState.TRACKING for s in states])
    e15 = np.array(errs[15:])
    return {
        "ref_points": tr.reference_points, "frame_points": int(np.mean(npts)), "frames": frames,
        "ms_median": round(float(np.median(np.array(wall)[tracking])) * 1e3, 2),
        "cpu_ms_median": round(float(np.median(np.array(cpu)[tracking])) * 1e3, 2),
        "rms_t_mm_after_15": round(float(np.sqrt(np.mean(e15**2))) * 1e3, 2),
        "max_t_mm_after_15": round(float(e15.max()) * 1e3, 2),
        "rms_tilt_deg": round(float(np.sqrt(np.mean(np.square(tilts[15:])))), 2),
        "yaw": "not observable (one-colour cylinder)",
        "stable_share": round(float(np.mean([s is TrackState.STABLE for s in states])), 3),
    }


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="short sequences, fewer variants")
    args = ap.parse_args()
    seqs = {name: make(np.random.default_rng(11)) for name, make in SEQUENCES.items()}
    if args.quick:
        seqs = {k: Sequence(s.name, s.obj, s.frames[:60], s.moving[:60], viewpoint=s.viewpoint) for k, s in seqs.items()}
    bottle = seqs["bottle"]
    d200 = voxel_for_points(bottle, 200)
    fixed = dict(kld=False, change_detection=False)
    emit({"bench": "tracker", "sequences": {k: len(s.frames) for k, s in seqs.items()},
          "d_voxel_for_200_points": d200, "started": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())})

    for method in ("voxel", "kdtree"):
        for threads in (1, 2):
            r = run(bottle, TrackerParams(max_particles=500, d_voxel=d200, nn_method=method, threads=threads, **fixed))
            emit({"row": "nn", "object": "bottle", "nn_method": method, "threads": threads, "particles": 500, **r})

    particle_counts = (100, 250, 500, 1000, 2000) if not args.quick else (100, 500, 2000)
    t_of_n = []
    for n in particle_counts:
        r = run(bottle, TrackerParams(max_particles=n, min_particles=min(n, 200), d_voxel=d200, **fixed))
        t_of_n.append((n, r["cpu_ms_median"] / 1e3))
        emit({"row": "particles", "object": "bottle", "particles": n, "d_voxel": d200, "threads": 1, **r})

    voxels = (0.005, 0.0075, 0.01, 0.015, 0.02, 0.025, 0.03) if not args.quick else (0.005, 0.01, 0.02, 0.03)
    fit_rows = []
    for d in voxels:
        r = run(bottle, TrackerParams(max_particles=500, d_voxel=d, **fixed))
        fit_rows.append((d, r["cpu_ms_median"] / 1e3, r["rms_t_mm"] / 1e3, np.radians(r["rms_rot_deg"])))
        emit({"row": "d_voxel", "object": "bottle", "particles": 500, "d_voxel": d, "threads": 1, **r})

    for threads in (1, 2):
        r = run(bottle, TrackerParams(max_particles=2000, min_particles=200, d_voxel=0.01, threads=threads, **fixed))
        emit({"row": "threads", "object": "bottle", "particles": 2000, "d_voxel": 0.01, "threads": threads, **r})

    for name, seq in seqs.items():
        dv = voxel_for_points(seq, 200)
        for label, params, cull in (
            ("defaults", TrackerParams(), True),
            ("fixed500_ref200", TrackerParams(max_particles=500, d_voxel=dv, **fixed), True),
            ("fixed500_ref200_no_culling", TrackerParams(max_particles=500, d_voxel=dv, **fixed), False),
        ):
            r = run(seq, params, cull=cull)
            emit({"row": "accuracy", "object": name, "variant": label, "d_voxel": params.d_voxel,
                  "back_face_culling": cull, **r})

    for name, seq in seqs.items():
        r_on = run(seq, TrackerParams(max_particles=500, d_voxel=d200, kld=False))
        emit({"row": "stable", "object": name, "particles": 500, "change_detection": True, **r_on})

    try:
        emit({"row": "sim", "object": "plastic_bottle", "source": "sim.world.SimWorld.depth_camera",
              "back_face_culling": True, **sim_row(60 if args.quick else 110)})
    except ImportError as exc:  # the sim layer is optional for this benchmark
        emit({"row": "sim", "skipped": str(exc)})

    # fitted models (thesis Fig. 5.25 forms) and the quality-time table of eq. 7.14-7.15;
    # times are CPU seconds per frame (the algorithm's cost, not the machine's contention)
    d = np.array([r[0] for r in fit_rows])
    t = np.array([r[1] for r in fit_rows])
    et = np.array([r[2] for r in fit_rows])
    er = np.array([r[3] for r in fit_rows])
    try:
        (a, b, c), _ = curve_fit(lambda x, a, b, c: a * np.exp(-b * x) + c, d, t, p0=(t.max(), 100.0, t.min()), maxfev=20000)
    except RuntimeError:
        a, b, c = float("nan"), float("nan"), float("nan")
    pt = np.polyfit(d, et, 2)
    pr = np.polyfit(d, er, 2)
    n = np.array([x[0] for x in t_of_n], float)
    tn = np.array([x[1] for x in t_of_n])
    kn, t0 = np.polyfit(n, tn, 1)
    dd = np.linspace(d.min(), d.max(), 6)
    err = np.polyval(pt, dd) * np.polyval(pr, dd)  # eq. 7.14 [m rad]
    # alpha = 30 (thesis) with err in m*rad gives q ~ 1 everywhere; alpha_norm rescales it so the
    # largest modelled err gets q = 0.5, which keeps the table's shape informative
    alpha_norm = 1.0 / float(np.max(err)) ** 2
    table = [
        {"d_voxel": round(float(x), 4), "t_s": round(float(a * np.exp(-b * x) + c), 5),
         "err_m_rad": float(e), "q_alpha30": round(float(1.0 / (1.0 + ALPHA_Q * e * e)), 6),
         "q_alpha_norm": round(float(1.0 / (1.0 + alpha_norm * e * e)), 4)}
        for x, e in zip(dd, err, strict=True)
    ]
    emit({
        "row": "models",
        "t_of_d_voxel": {"form": "a*exp(-b*d)+c [s CPU], 500 particles", "a": a, "b": b, "c": c},
        "err_t_of_d_voxel": {"form": "p2*d^2+p1*d+p0 [m]", "p": [float(v) for v in pt]},
        "err_r_of_d_voxel": {"form": "p2*d^2+p1*d+p0 [rad]", "p": [float(v) for v in pr]},
        "t_of_particles": {"form": "t0+k*N [s CPU] (d_voxel for 200 points)", "t0": float(t0), "k": float(kn)},
        "q_table_eq_7_15": {"alpha": ALPHA_Q, "alpha_norm": alpha_norm, "rows": table},
    })


if __name__ == "__main__":
    main()
