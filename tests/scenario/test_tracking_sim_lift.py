"""The tracker on the simulator's depth camera: the table's bottle is lifted, held up, and put back.

`SimWorld.disturb("lift", height, duration)` moves a bottle up by `height` at once and holds it
there for `duration` (then puts it back at once). A single 8 cm jump in one frame is far outside
the filter's motion model, so the lift is done in 4 mm steps, one `lift` per frame (each holds the
bottle where the previous one left it). To put it back, each frame lets the bottle fall freely from
rest for one frame (`slide` by (0, 0) releases the hold and zeroes its velocity; it falls about
5.7 mm in 34 ms) and a tiny `lift` catches it again, until it is less than a step above the table,
where it is released. The scenario uses only the sim's disturbance API; ground truth is read to
script the person's hand (when to release) and to check the result, never by the tracker.
`TRK_SEED=n` runs the scenario with another seed (world noise and tracker) for measurements.
"""

from __future__ import annotations

import os

import numpy as np
import pytest

from domain.tracking import TrackState
from tests.scenario.sim_views import bottle_tracker_at_table, track_bottle_frame

sim_world = pytest.importorskip("sim.world")
catalog = pytest.importorskip("sim.scenes.catalog")

SEED = int(os.environ.get("TRK_SEED", "0"))
STEPS_PER_FRAME = 17  # 34 ms of sim time at the 2 ms step: about 30 frames per second
LIFT_STEP_M = 0.004  # 4 mm a frame (0.12 m/s), as the slide scenario
LIFT_FRAMES = 20  # 8 cm up
HOLD_S = 60.0  # a lift holds longer than the scenario lasts; the next disturbance replaces it
CATCH_M = 1e-6  # the tiny lift that catches the falling bottle where it is


def frames_to_resume(states: list[TrackState], moved: int) -> int:
    """Frames from the first moved frame until the tracker reports Tracking (0: at once)."""
    return next(k for k in range(moved, len(states)) if states[k] is TrackState.TRACKING) - moved


@pytest.mark.slow
def test_tracks_the_sim_bottle_lifted_and_put_back() -> None:
    w, tracker, pose0 = bottle_tracker_at_table(SEED)
    rest_z = w.truth().objects["plastic_bottle"].position[2]
    up_at, down_at, n_frames = 40, 90, 145
    lowering = False
    landed_at = n_frames
    pos_err, tilt_err, states, times, particles, heights = [], [], [], [], [], []
    for k in range(n_frames):
        if up_at <= k < up_at + LIFT_FRAMES:
            w.disturb("lift", object="plastic_bottle", height=LIFT_STEP_M, duration=HOLD_S)
        if k == down_at:
            lowering = True
        if lowering:
            w.disturb("slide", object="plastic_bottle", dx=0.0, dy=0.0)  # let go: it falls from rest
        w.step(STEPS_PER_FRAME)
        if lowering:
            if w.truth().objects["plastic_bottle"].position[2] - rest_z > 0.006:
                w.disturb("lift", object="plastic_bottle", height=CATCH_M, duration=HOLD_S)  # caught
            else:
                lowering = False  # it is on the table again
                landed_at = k + 1
        e, error, tilt = track_bottle_frame(w, tracker)
        pos_err.append(error)
        tilt_err.append(tilt)
        states.append(e.state)
        times.append(e.compute_time)
        particles.append(e.particles)
        heights.append(w.truth().objects["plastic_bottle"].position[2] - rest_z)
    tracker.close()
    pos_err_a, tilt_a, h = np.array(pos_err), np.array(tilt_err), np.array(heights)
    stable = np.array([s is TrackState.STABLE for s in states])
    times_a = np.array(times)
    held = np.r_[False, stable[1:] & stable[:-1]]  # Stable frames after the one that entered Stable
    ok = slice(15, None)
    stops = (up_at + LIFT_FRAMES, landed_at)  # first still frames: held in the air, back on the table
    settle = [next(k for k in range(m, n_frames) if stable[k]) - m for m in stops]
    print(f"\nsim bottle lift: rms {np.sqrt(np.mean(pos_err_a[ok] ** 2)) * 1e3:.2f} mm, max {pos_err_a[ok].max() * 1e3:.2f} mm,"
          f" tilt rms {np.sqrt(np.mean(tilt_a[ok] ** 2)):.2f} deg, max {tilt_a[ok].max():.2f} deg,"
          f" lifted {h.max() * 1e3:.0f} mm, stable share {stable.mean():.2f},"
          f" resume up {frames_to_resume(states, up_at)} down {frames_to_resume(states, down_at)} frames,"
          f" Stable {settle[0]} and {settle[1]} frames after it stops (landed at {landed_at}),"
          f" particles {np.mean(np.array(particles)[~stable]):.0f},"
          f" compute ms median held stable {np.median(times_a[held]) * 1e3:.2f} tracking {np.median(times_a[~stable]) * 1e3:.2f}")
    assert h[up_at + LIFT_FRAMES - 1] > 0.075 and abs(h[-1]) < 0.002  # the scenario did lift and put back
    assert np.sqrt(np.mean(pos_err_a[ok] ** 2)) < 0.005
    assert pos_err_a[ok].max() < 0.015
    assert np.sqrt(np.mean(tilt_a[ok] ** 2)) < 3.0
    assert all(s is not TrackState.LOST for s in states)
    assert stable[15:up_at].any() and stable[up_at - 1]  # Stable on the table before the lift
    assert landed_at < n_frames - 30  # the scenario put it back in time to see it still
    assert max(settle) <= 25  # Stable soon after each stop, and held until the next move
    assert stable[stops[0] + settle[0]:down_at].all() and stable[stops[1] + settle[1]:].all()
    assert (np.array(particles)[held] == 0).all()  # held Stable frames run no filter
    assert frames_to_resume(states, up_at) <= 3 and frames_to_resume(states, down_at) <= 3
