"""The tracker on the simulator's own depth camera: TALOS looks at the table's bottle, which is slid;
and at both tea items from the tea task's stand location.

Clouds come from `SimWorld.depth_camera()` (mj_multiRay), moved into base_link with the camera pose
from joint kinematics; the initial pose comes from the first view (table plane, cluster on it).
Ground truth is read only to check the result. The sim bottle is one colour, so its yaw is not
observable and is not checked.
"""

from __future__ import annotations

import numpy as np
import pytest

from actors.executor import ExecutorActor
from actors.tracker import OBJECT_MODELS
from domain.tracking import ObjectTracker, TrackerParams, TrackState, reference_from_shapes
from domain.tracking.cluster import reference_from_first_view
from domain.tracking.planes import PlaneQuery, choose_plane, segment_planes
from domain.tracking.shapes import Cylinder, Paint
from tests.scenario.sim_views import (
    bottle_tracker_at_table,
    cloud_in_base,
    track_bottle_frame,
    truth_in_base,
)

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


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0])
def test_tracks_both_tea_items_from_the_tea_stand_within_a_few_mm(seed: int) -> None:
    """The tea task's view (deploy/systems/tea.toml's stand location, the executor's head pitch): the
    first view on the table plane near each item's prior position, then the tracker as the tracker
    actor runs it; the estimated centres stay within 5 mm of the truth (a grasp holds with 15 mm)."""
    w = sim_world.SimWorld("table", seed=seed, robot_start=(-0.05, 0.0, 0.0))
    end = w.command_trajectory(["head_1_joint", "head_2_joint"], [1.0], list([ExecutorActor.DEFAULT_PARAMS["look"]]))
    while w.time < end + 0.2:
        w.step(50)
    xyz, rgb, _ = cloud_in_base(w.depth_camera())
    top = choose_plane(segment_planes(xyz), PlaneQuery(direction=(0, 0, 1), area=0.66))
    base = w.truth().base.matrix()
    rng = np.random.default_rng(seed)
    trackers = {}
    for name, near in ExecutorActor.DEFAULT_PARAMS["track"].items():
        _, pose0 = reference_from_first_view(xyz, rgb, top, near=(np.linalg.inv(base) @ np.append(near, 1.0))[:3], name=name)
        radius, half_height, colour = OBJECT_MODELS[name]
        reference = reference_from_shapes((Cylinder(radius, half_height, Paint(colour)),), 0.004, name)
        trackers[name] = ObjectTracker(reference, pose0, TrackerParams(), np.random.default_rng(rng.integers(2**31)),
                                       frame="base_link", initial_spread=np.array([0.015, 0.015, 0.015, 0.05, 0.05, 0.05]))
    errors: dict[str, list[float]] = {n: [] for n in trackers}
    for _ in range(40):
        w.step(50)
        xyz, rgb, camera = cloud_in_base(w.depth_camera())
        for name, tracker in trackers.items():
            estimate = tracker.update(xyz, rgb, w.time, frame="base_link", viewpoint=camera[:3, 3])
            errors[name].append(float(np.linalg.norm(estimate.pose[:3] - truth_in_base(w, name)[:3, 3])))
    for name, e in errors.items():
        print(f"{name}: error after 15 frames max {max(e[15:]) * 1e3:.1f} mm")
        assert max(e[15:]) < 0.005, (name, e)
