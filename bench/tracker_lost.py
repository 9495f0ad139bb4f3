"""Benchmark of a Lost track's search (`TrackerParams.lost_search_m`), side by side.

A bottle is tracked on a table (synthetic rendered frames, domain/tracking/synthetic.py), taken
away until the track is Lost, then put back `offset` [m] aside of where it was lost (0 to 0.25 m).
For each search spread, on the same frames: whether and after how many frames the track is found
again (not Lost, within 2 cm of the bottle), the error once found, whether it ended up tracking
something else (not Lost, not on the bottle), and the compute time of a Lost frame. `lost` counts
the trials whose track was still Lost when the bottle came back: one that left Lost while the
bottle was gone had taken something else for it. A spread that re-finds a bottle put back 25 cm aside also re-finds whatever else stands
there (in the tea task a bottle track lost out of view tracked a table leg 50 cm off); an object
that moved while its track was Lost is found again by a first view (the executor's redetection).

    .venv/bin/python bench/tracker_lost.py [--seeds 0 1 2] [--spreads 0.01 0.03 0.1]

One JSON object per line on stdout.
"""

from __future__ import annotations

import argparse
import copy
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from domain.tracking import ObjectTracker, TrackerParams, TrackState, reference_from_shapes  # noqa: E402
from domain.tracking.synthetic import BOTTLE, HEAD_CAMERA, ROOM, TABLE, _pose, render  # noqa: E402

OFFSETS_M = (0.0, 0.02, 0.05, 0.10, 0.25)
BACK_FRAMES = 30
FOUND_WITHIN_M = 0.02


def frames(rng: np.random.Generator, bottle: tuple[float, float, float] | None, n: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """`n` rendered (xyz, rgb) frames of the room and table, with the bottle at `bottle` [m] if given."""
    scene = [(ROOM, np.eye(4)), (TABLE, np.eye(4))] + ([] if bottle is None else [(BOTTLE.shapes, _pose(*bottle))])
    return [render(HEAD_CAMERA, scene, rng)[:2] for _ in range(n)]


def trial(spread: float, seed: int, views: dict[str, list]) -> dict:
    """Track, lose, put back: frames until found again (None: not within BACK_FRAMES)."""
    ref = reference_from_shapes(BOTTLE.shapes, 0.004, "bottle")
    tracker = ObjectTracker(ref, np.r_[0.0, 0.0, 0.85, 0, 0, 0], TrackerParams(lost_frames=3, lost_search_m=spread),
                            np.random.default_rng(seed))
    t = 0.0
    for xyz, rgb in views["here"] + views["none"]:
        estimate = tracker.update(xyz, rgb, t)
        t += 1 / 30
    if estimate.state is not TrackState.LOST:
        return {"lost": False}
    out: dict = {"lost": True}
    lost_at = t
    for offset in OFFSETS_M:
        tracker_now, t = copy.deepcopy(tracker), lost_at  # each offset from the same Lost state
        truth = np.r_[0.0, offset, 0.85]
        found_at, error, lost_ms = None, None, []
        for k, (xyz, rgb) in enumerate(views[f"back {offset}"]):
            started = time.perf_counter()
            estimate = tracker_now.update(xyz, rgb, t)
            if estimate.state is TrackState.LOST:
                lost_ms.append((time.perf_counter() - started) * 1e3)
            t += 1 / 30
            if estimate.state is not TrackState.LOST and float(np.linalg.norm(estimate.pose[:3] - truth)) < FOUND_WITHIN_M:
                found_at, error = k + 1, float(np.linalg.norm(estimate.pose[:3] - truth))
                break
        elsewhere = found_at is None and estimate.state is not TrackState.LOST  # tracking something else
        out[offset] = {"found_after_frames": found_at, "error_m": error, "lost_frame_ms": lost_ms, "elsewhere": elsewhere}
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    ap.add_argument("--spreads", type=float, nargs="+", default=[0.01, 0.03, 0.1])
    args = ap.parse_args()
    results: dict[float, list[dict]] = {s: [] for s in args.spreads}
    for seed in args.seeds:
        rng = np.random.default_rng(100 + seed)
        views = {"here": frames(rng, (0.0, 0.0, 0.85), 10), "none": frames(rng, None, 8)}
        for offset in OFFSETS_M:
            views[f"back {offset}"] = frames(rng, (0.0, offset, 0.85), BACK_FRAMES)
        for spread in args.spreads:
            results[spread].append(trial(spread, seed, views))
    for spread, trials in results.items():
        lost = [r for r in trials if r["lost"]]
        for offset in OFFSETS_M:
            found = [r[offset]["found_after_frames"] for r in lost if r[offset]["found_after_frames"] is not None]
            errors = [r[offset]["error_m"] for r in lost if r[offset]["error_m"] is not None]
            lost_ms = [ms for r in lost for ms in r[offset]["lost_frame_ms"]]
            print(json.dumps({
                "bench": "tracker_lost", "lost_search_m": spread, "put_back_offset_m": offset,
                "trials": len(trials), "lost": len(lost), "found": len(found),
                "tracking_elsewhere": sum(r[offset]["elsewhere"] for r in lost),
                "found_after_frames": found, "error_mm_median": round(1e3 * statistics.median(errors), 1) if errors else None,
                "lost_frame_ms_median": round(statistics.median(lost_ms), 2) if lost_ms else None}), flush=True)


if __name__ == "__main__":
    main()
