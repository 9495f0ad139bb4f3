"""The tracker on the simulator's depth camera: TALOS looks at the door's lever handle while the door opens.

The door scene's hinge has no actuator and SimWorld has no disturbance that turns it, so a small
test-only helper (`set_door_angle`) writes the hinge's qpos through `world.model` / `world.data` and
calls `mujoco.mj_forward`, frame by frame, as a person pushing the door slowly would. In the catalog
the hinge axis lies inside the wall's line, so past about 0.245 rad the panel's hinge-side back
corner enters the wall and the contact swings the door shut; `free_door` (test-only) switches the
panel's collisions off (rays still see it). The reference comes from the handle's geoms in the
scene catalog; the initial pose from the first view (the door plane the camera looks at, the
cluster on it, the handle level at rest). Ground truth is read only to check the result.
`TRK_SEED=n` runs the scenario with another seed (world noise and tracker) for measurements.
"""

from __future__ import annotations

import os

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from domain.tracking import ObjectTracker, TrackerParams, TrackState, reference_from_shapes
from domain.tracking.cluster import clusters_on_plane
from domain.tracking.planes import PlaneQuery, choose_plane, segment_planes
from domain.tracking.rotation import euler_to_matrix, matrix_to_euler
from domain.tracking.rotation import wrap_angle as wrap
from domain.tracking.shapes import Box, Cylinder, Paint
from tests.scenario.sim_views import cloud_in_base, truth_in_base

mujoco = pytest.importorskip("mujoco")
sim_world = pytest.importorskip("sim.world")
catalog = pytest.importorskip("sim.scenes.catalog")

SEED = int(os.environ.get("TRK_SEED", "0"))
STEPS_PER_FRAME = 17  # 34 ms of sim time at the 2 ms step: about 30 frames per second
HEAD = (0.65, -0.05)  # head_1 (pitch down) and head_2 (yaw) [rad]: the handle near the image centre
ROBOT_START = (0.6, -0.3, 0.0)  # 0.85 m in front of the handle (x, y [m], yaw [rad])
OPEN_RAD_PER_FRAME = 0.008  # 0.24 rad/s: the handle, 0.8 m from the hinge, moves 6.4 mm a frame
OPEN_FRAMES = 60  # the door opens by 0.48 rad (27 deg), rests, then swings back by 0.2 rad:
CLOSE_FRAMES = 25


def free_door(world) -> None:
    """Test-only: the door panel stops colliding (see the module docstring: the catalog's door
    jams in its wall past 0.245 rad); ray casting does not use contype, so the camera still sees it."""
    door = mujoco.mj_name2id(world.model, mujoco.mjtObj.mjOBJ_BODY, "door")
    panel = world.model.geom_bodyid == door
    world.model.geom_contype[panel] = 0
    world.model.geom_conaffinity[panel] = 0


def set_door_angle(world, angle: float) -> None:
    """Test-only: put the door's hinge at `angle` [rad] at rest (qpos write + mj_forward)."""
    j = mujoco.mj_name2id(world.model, mujoco.mjtObj.mjOBJ_JOINT, "door:hinge")
    world.data.qpos[world.model.jnt_qposadr[j]] = angle
    world.data.qvel[world.model.jnt_dofadr[j]] = 0.0
    mujoco.mj_forward(world.model, world.data)


def handle_shapes() -> tuple[list, np.ndarray]:
    """The handle's geoms from the scene catalog as tracker shapes (handle body frame), and the
    centre of the lever bar's face that looks away from the door [m] (what a first view sees)."""
    handle = next(c for b in catalog.door().bodies for c in b.children if c.name == "door_handle")
    shapes: list = []
    for g in handle.geoms:
        pose = np.eye(4)
        pose[:3, :3] = Rotation.from_euler("XYZ", g.euler).as_matrix()  # MuJoCo's default eulerseq
        pose[:3, 3] = g.pos
        paint = Paint(tuple(g.rgba[:3]))
        if g.kind == "box":
            shapes.append(Box(tuple(g.size), paint, pose))
            face = np.array(g.pos) - np.array([g.size[0], 0.0, 0.0])
        elif g.kind == "cylinder":
            shapes.append(Cylinder(g.size[0], g.size[1], paint, pose))
    return shapes, face


def first_view_pose(xyz: np.ndarray, camera: np.ndarray, face: np.ndarray) -> np.ndarray:
    """Initial handle pose from one cloud: the door plane the camera looks at, the cluster on it;
    handle x axis into the door, z axis up (a lever handle rests level), origin placed so the
    cluster centroid is the bar's front face."""
    planes = segment_planes(xyz, up=-camera[:3, 0])  # normals towards the camera
    door = choose_plane(planes, PlaneQuery(direction=tuple(-camera[:3, 0]), ray_origin=tuple(camera[:3, 3]),
                                           ray_direction=tuple(camera[:3, 0])))
    cluster = clusters_on_plane(xyz, door)[0]
    x = -door.normal
    z = np.array([0.0, 0.0, 1.0]) - x[2] * x
    z /= np.linalg.norm(z)
    r = np.stack([x, np.cross(z, x), z], axis=1)
    centre = xyz[cluster].astype(np.float64).mean(axis=0)
    return np.r_[centre - r @ face, matrix_to_euler(r)]


@pytest.mark.slow
def test_tracks_the_door_handle_while_the_door_opens() -> None:
    w = sim_world.SimWorld("door", seed=SEED, robot_start=ROBOT_START)
    free_door(w)
    end = w.command_trajectory(["head_1_joint", "head_2_joint"], [1.0], [list(HEAD)])
    while w.time < end + 0.2:
        w.step(50)
    xyz, rgb, cam = cloud_in_base(w.depth_camera())
    shapes, face = handle_shapes()
    pose0 = first_view_pose(xyz, cam, face)
    ref = reference_from_shapes(tuple(shapes), 0.004, "door_handle")
    tracker = ObjectTracker(ref, pose0, TrackerParams(), np.random.default_rng(SEED), frame="base_link",
                            initial_spread=np.array([0.015, 0.015, 0.015, 0.05, 0.05, 0.05]))
    start_frame = 30
    close_frame = start_frame + OPEN_FRAMES + 45
    n_frames = close_frame + CLOSE_FRAMES + 50
    opened = OPEN_FRAMES * OPEN_RAD_PER_FRAME
    pos_err, rot_err, states, times, angles, yaws, particles = [], [], [], [], [], [], []
    for k in range(n_frames):
        if start_frame <= k < start_frame + OPEN_FRAMES:
            set_door_angle(w, (k - start_frame + 1) * OPEN_RAD_PER_FRAME)
        if close_frame <= k < close_frame + CLOSE_FRAMES:
            set_door_angle(w, opened - (k - close_frame + 1) * OPEN_RAD_PER_FRAME)
        w.step(STEPS_PER_FRAME)
        xyz, rgb, cam = cloud_in_base(w.depth_camera())
        e = tracker.update(xyz, rgb, w.time, frame="base_link", viewpoint=cam[:3, 3])
        truth = truth_in_base(w, "door_handle")
        pos_err.append(np.linalg.norm(e.pose[:3] - truth[:3, 3]))
        rel = euler_to_matrix(e.pose[3:]).T @ truth[:3, :3]
        rot_err.append(np.degrees(Rotation.from_matrix(rel).as_rotvec()))
        states.append(e.state)
        times.append(e.compute_time)
        angles.append(w.truth().hinges["door"])
        yaws.append(e.pose[5])
        particles.append(e.particles)
    tracker.close()
    pos_err_a, rot_axes = np.array(pos_err), np.array(rot_err)
    rot_err_a = np.linalg.norm(rot_axes, axis=1)  # geodesic angle [deg]
    ok = slice(15, None)
    axes_rms = np.sqrt(np.mean(rot_axes[ok] ** 2, axis=0))  # about the handle's x, y (bar), z
    stable = np.array([s is TrackState.STABLE for s in states])
    held = np.r_[False, stable[1:] & stable[:-1]]  # Stable frames after the one that entered Stable
    times_a = np.array(times)
    resume = [next(k for k in range(m, n_frames) if states[k] is TrackState.TRACKING) - m
              for m in (start_frame, close_frame)]
    turned = float(wrap(yaws[close_frame - 1] - yaws[start_frame - 1]))  # from the still pose before the door moves
    turned_back = float(wrap(yaws[close_frame - 1] - yaws[-1]))
    stops = (start_frame + OPEN_FRAMES, close_frame + CLOSE_FRAMES)  # first still frames
    settle = [next(k for k in range(m, n_frames) if stable[k]) - m for m in stops]
    print(f"\nsim handle: rms {np.sqrt(np.mean(pos_err_a[ok] ** 2)) * 1e3:.2f} mm, max {pos_err_a[ok].max() * 1e3:.2f} mm,"
          f" rot rms {np.sqrt(np.mean(rot_err_a[ok] ** 2)):.2f} deg (x {axes_rms[0]:.2f}, y {axes_rms[1]:.2f},"
          f" z {axes_rms[2]:.2f}), max {rot_err_a[ok].max():.2f} deg, door {angles[close_frame - 1]:.3f} then {angles[-1]:.3f} rad,"
          f" yaw turned {turned:.3f} then back {turned_back:.3f} rad,"
          f" stable share {stable.mean():.2f}, resume {resume[0]} and {resume[1]} frames,"
          f" Stable {settle[0]} and {settle[1]} frames after the door stops,"
          f" particles {np.mean(np.array(particles)[~stable]):.0f},"
          f" compute ms median held stable {np.median(times_a[held]) * 1e3:.2f} tracking {np.median(times_a[~stable]) * 1e3:.2f}")
    assert angles[close_frame - 1] > 0.45 and abs(angles[-1] - 0.28) < 0.01  # the door did open and swing back
    assert np.sqrt(np.mean(pos_err_a[ok] ** 2)) < 0.007
    assert pos_err_a[ok].max() < 0.015
    assert np.sqrt(np.mean(rot_err_a[ok] ** 2)) < 10.0  # dominated by the bar's own axis (y), see docs
    assert axes_rms[0] < 3.0 and axes_rms[2] < 3.0
    assert abs(turned - angles[close_frame - 1]) < 0.1  # the estimate turned with the door
    assert abs(turned_back - (angles[close_frame - 1] - angles[-1])) < 0.1
    assert all(s is not TrackState.LOST for s in states)
    assert stable[15:start_frame].any() and stable[start_frame - 1]
    # Stable within 1.5 s of each stop (the bar-axis jitter delays the 0.1 rad/s test), held until the next move
    assert max(settle) <= 45
    assert stable[stops[0] + settle[0]:close_frame].all() and stable[stops[1] + settle[1]:].all()
    assert (np.array(particles)[held] == 0).all()  # held Stable frames run no filter
    assert max(resume) <= 3
