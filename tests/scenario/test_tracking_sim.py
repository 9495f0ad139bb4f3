"""The tracker on the simulator's own depth camera: TALOS looks at the table's bottle, which is slid.

Clouds come from `SimWorld.depth_camera()` (mj_multiRay), moved into base_link with the camera pose
from joint kinematics; the initial pose comes from the first view (table plane, cluster on it).
Ground truth is read only to check the result. The sim bottle is one colour, so its yaw is not
observable and is not checked.
"""

from __future__ import annotations

import numpy as np
import pytest

from domain.tracking import ObjectTracker, TrackerParams, TrackState, reference_from_shapes
from domain.tracking.cluster import reference_from_first_view
from domain.tracking.planes import PlaneQuery, choose_plane, segment_planes
from domain.tracking.rotation import euler_to_matrix
from domain.tracking.shapes import Cylinder, Paint

sim_world = pytest.importorskip("sim.world")
catalog = pytest.importorskip("sim.scenes.catalog")

STEPS_PER_FRAME = 17  # 34 ms of sim time at the 2 ms step: about 30 frames per second


def cloud_in_base(img) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    t = img.camera_in_base
    return (img.points.astype(np.float64) @ t[:3, :3].T + t[:3, 3]).astype(np.float32), img.colors, t[:3, 3]


def truth_in_base(world, name: str) -> np.ndarray:
    tr = world.truth()
    return np.linalg.inv(tr.base.matrix()) @ tr.objects[name].matrix()


@pytest.mark.slow
def test_tracks_the_sim_bottle_while_it_is_slid() -> None:
    w = sim_world.SimWorld("table", seed=0, robot_start=(-0.4, 0.0, 0.0))
    end = w.command_trajectory(["head_1_joint", "head_2_joint"], [1.0], [[0.75, 0.24]])
    while w.time < end + 0.2:
        w.step(50)
    xyz, rgb, _ = cloud_in_base(w.depth_camera())
    top = choose_plane(segment_planes(xyz), PlaneQuery(direction=(0, 0, 1), area=0.66))
    _, pose0 = reference_from_first_view(xyz, rgb, top, name="plastic_bottle")
    cyan = (0.2, 0.8, 0.9)  # the bottle geom's rgba in the scene catalog (object geometry)
    ref = reference_from_shapes(
        (Cylinder(catalog.BOTTLE_RADIUS_M, catalog.BOTTLE_HALF_HEIGHT_M, Paint(cyan)),), 0.004, "bottle"
    )
    tracker = ObjectTracker(ref, pose0, TrackerParams(), np.random.default_rng(0), frame="base_link",
                            initial_spread=np.array([0.015, 0.015, 0.015, 0.05, 0.05, 0.05]))
    pos_err, tilt_err, states = [], [], []
    for k in range(110):
        if 30 <= k < 55:  # slid 4 mm a frame: 10 cm towards the robot's right
            w.disturb("slide", object="plastic_bottle", dx=0.0, dy=-0.004)
        w.step(STEPS_PER_FRAME)
        xyz, rgb, origin = cloud_in_base(w.depth_camera())  # origin: the camera in base_link
        e = tracker.update(xyz, rgb, w.time, frame="base_link", viewpoint=origin)
        truth = truth_in_base(w, "plastic_bottle")
        pos_err.append(np.linalg.norm(e.pose[:3] - truth[:3, 3]))
        axis = euler_to_matrix(e.pose[3:])[:, 2]
        tilt_err.append(np.degrees(np.arccos(np.clip(abs(axis @ truth[:3, 2]), -1, 1))))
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
