"""Shared set-up of the tracker's sim scenarios: camera clouds in base_link, object truth in
base_link (checks only), and TALOS looking at the table's bottle with a tracker started on it."""

from __future__ import annotations

import numpy as np

from domain.tracking import ObjectTracker, TrackerParams, reference_from_shapes
from domain.tracking.cluster import reference_from_first_view
from domain.tracking.planes import PlaneQuery, choose_plane, segment_planes
from domain.tracking.rotation import euler_to_matrix
from domain.tracking.shapes import Cylinder, Paint
from sim.scenes import catalog
from sim.world import SimWorld

BOTTLE_CYAN = (0.2, 0.8, 0.9)  # the bottle geom's rgba in the scene catalog (object geometry)


def cloud_in_base(img) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # type: ignore[no-untyped-def]
    """A depth image's points and colours in base_link, and the camera pose in base_link (4 x 4)."""
    t = img.camera_in_base
    return (img.points.astype(np.float64) @ t[:3, :3].T + t[:3, 3]).astype(np.float32), img.colors, t


def truth_in_base(world: SimWorld, name: str) -> np.ndarray:
    """Ground-truth pose (4 x 4) of an object in base_link (for checking results only)."""
    tr = world.truth()
    return np.linalg.inv(tr.base.matrix()) @ tr.objects[name].matrix()


def bottle_tracker_at_table(seed: int) -> tuple[SimWorld, ObjectTracker, np.ndarray]:
    """The table scene with TALOS 0.4 m back looking down at the bottle; the initial pose from the
    first view (table plane, the cluster on it) and a reference from the bottle's geometry."""
    world = SimWorld("table", seed=seed, robot_start=(-0.4, 0.0, 0.0))
    end = world.command_trajectory(["head_1_joint", "head_2_joint"], [1.0], [[0.75, 0.24]])
    while world.time < end + 0.2:
        world.step(50)
    xyz, rgb, _ = cloud_in_base(world.depth_camera())
    top = choose_plane(segment_planes(xyz), PlaneQuery(direction=(0, 0, 1), area=0.66))
    _, pose0 = reference_from_first_view(xyz, rgb, top, name="plastic_bottle")
    ref = reference_from_shapes(
        (Cylinder(catalog.BOTTLE_RADIUS_M, catalog.BOTTLE_HALF_HEIGHT_M, Paint(BOTTLE_CYAN)),), 0.004, "bottle"
    )
    tracker = ObjectTracker(ref, pose0, TrackerParams(), np.random.default_rng(seed), frame="base_link",
                            initial_spread=np.array([0.015, 0.015, 0.015, 0.05, 0.05, 0.05]))
    return world, tracker, pose0


def track_bottle_frame(world: SimWorld, tracker: ObjectTracker):  # type: ignore[no-untyped-def]
    """One camera frame through the tracker: the estimate, its position error [m] and the tilt
    error of the bottle's axis [deg] against ground truth (checks only)."""
    xyz, rgb, camera = cloud_in_base(world.depth_camera())
    estimate = tracker.update(xyz, rgb, world.time, frame="base_link", viewpoint=camera[:3, 3])
    truth = truth_in_base(world, "plastic_bottle")
    axis = euler_to_matrix(estimate.pose[3:])[:, 2]
    tilt = float(np.degrees(np.arccos(np.clip(abs(axis @ truth[:3, 2]), -1, 1))))
    return estimate, float(np.linalg.norm(estimate.pose[:3] - truth[:3, 3])), tilt
