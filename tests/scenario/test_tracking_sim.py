"""The tracker on the simulator's own depth camera: TALOS looks at the table's bottle, which is slid.

Clouds come from `SimWorld.depth_camera()` (mj_multiRay), moved into base_link with the camera pose
from joint kinematics; the initial pose comes from the first view (table plane, cluster on it).
Ground truth is read only to check the result. The sim bottle is one colour, so its yaw is not
observable and is not checked.
"""

from __future__ import annotations

import numpy as np
import pytest

from domain.tracking import TrackState
from tests.scenario.sim_views import bottle_tracker_at_table, track_bottle_frame, truth_in_base

sim_world = pytest.importorskip("sim.world")
catalog = pytest.importorskip("sim.scenes.catalog")

STEPS_PER_FRAME = 17  # 34 ms of sim time at the 2 ms step: about 30 frames per second


@pytest.mark.slow
def test_tracks_the_sim_bottle_while_it_is_slid() -> None:
    w, tracker, pose0 = bottle_tracker_at_table(0)
    pos_err, tilt_err, states = [], [], []
    for k in range(110):
        if 30 <= k < 55:  # slid 4 mm a frame: 10 cm towards the robot's right
            w.disturb("slide", object="plastic_bottle", dx=0.0, dy=-0.004)
        w.step(STEPS_PER_FRAME)
        e, error, tilt = track_bottle_frame(w, tracker)
        pos_err.append(error)
        tilt_err.append(tilt)
        states.append(e.state)
    pos_err_a = np.array(pos_err)
    print(f"sim bottle: rms {np.sqrt(np.mean(pos_err_a[15:] ** 2)) * 1e3:.2f} mm, max {pos_err_a[15:].max() * 1e3:.2f} mm,"
          f" tilt rms {np.sqrt(np.mean(np.square(tilt_err[15:]))):.2f} deg, stable {np.mean([s is TrackState.STABLE for s in states]):.2f}")
    after_converge = pos_err_a[15:]
    assert np.sqrt(np.mean(after_converge**2)) < 0.007
    assert after_converge.max() < 0.02
    assert np.sqrt(np.mean(np.square(tilt_err[15:]))) < 5.0
    assert TrackState.STABLE in states[:30] and TrackState.STABLE in states[70:]
    assert all(s is not TrackState.LOST for s in states)
    moved = truth_in_base(w, "plastic_bottle")[:3, 3]
    assert np.linalg.norm(moved - pose0[:3]) > 0.08
