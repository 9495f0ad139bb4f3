"""Synthetic rendered sequences with ground truth for tests and benchmarks (never used by the tracker).

Analytic ray casting (numpy, no simulator) of coloured boxes and cylinders, seen from a head
camera about 1 m away: visible-surface points with depth noise growing as range^2 (about 1.5 mm
at 1 m, like a structured-light sensor). Three scenes: a two-coloured bottle on a table slid and
lifted, a two-coloured box slid and turned, and a door handle on a door that opens.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from domain.tracking.rotation import matrix_to_pose, pose_to_matrix
from domain.tracking.shapes import Box, Cylinder, Paint, Shape


def _pose(x: float, y: float, z: float, roll: float = 0.0, pitch: float = 0.0, yaw: float = 0.0):
    return pose_to_matrix(np.array([x, y, z, roll, pitch, yaw]))


@dataclass(frozen=True)
class Camera:
    """Pinhole depth camera: position and look-at target [m], image size, horizontal FOV [rad]."""

    position: tuple[float, float, float]
    target: tuple[float, float, float]
    width: int = 128
    height: int = 96
    hfov: float = np.deg2rad(58.0)
    noise_at_1m: float = 0.0015

    def rays(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Origin (3,) and unit ray directions (W*H, 3) in the world frame."""
        o = np.asarray(self.position, float)
        f = np.asarray(self.target, float) - o
        f /= np.linalg.norm(f)
        right = np.cross(f, [0.0, 0.0, 1.0])
        right /= np.linalg.norm(right)
        up = np.cross(right, f)
        tx = np.tan(self.hfov / 2)
        ty = tx * self.height / self.width
        u = ((np.arange(self.width) + 0.5) / self.width * 2 - 1) * tx
        v = ((np.arange(self.height) + 0.5) / self.height * 2 - 1) * ty
        uu, vv = np.meshgrid(u, v)
        d = f + uu.reshape(-1, 1) * right - vv.reshape(-1, 1) * up
        return o, d / np.linalg.norm(d, axis=1, keepdims=True)


@dataclass(frozen=True)
class SceneObject:
    """A named rigid object: shapes in its own frame."""

    name: str
    shapes: tuple[Shape, ...]


def render(
    camera: Camera,
    placed: list[tuple[tuple[Shape, ...], NDArray[np.float64]]],
    rng: np.random.Generator,
) -> tuple[NDArray[np.float32], NDArray[np.uint8], NDArray[np.int64]]:
    """Visible-surface cloud (world frame), colours (uint8) and the index of the group hit.

    placed: groups of shapes with the group's pose (4x4) in the world. Rays that hit nothing
    are dropped.
    """
    o, d = camera.rays()
    best = np.full(len(d), np.inf)
    colour = np.zeros((len(d), 3), np.float32)
    label = np.full(len(d), -1, np.int64)
    for gi, (shapes, group_pose) in enumerate(placed):
        for s in shapes:
            t_world = group_pose @ s.pose
            r, p = t_world[:3, :3], t_world[:3, 3]
            ol = (o - p) @ r
            dl = d @ r
            t = s.intersect_local(np.broadcast_to(ol, dl.shape), dl)
            closer = t < best
            if closer.any():
                best[closer] = t[closer]
                hit_local = ol + t[closer, None] * dl[closer]
                colour[closer] = s.paint.colour(hit_local)
                label[closer] = gi
    hit = np.isfinite(best)
    rng_t = best[hit]
    rng_t = rng_t + rng.standard_normal(len(rng_t)) * camera.noise_at_1m * rng_t**2
    xyz = (o + rng_t[:, None] * d[hit]).astype(np.float32)
    rgb = np.clip(colour[hit] * 255.0 + rng.normal(0.0, 3.0, (len(rng_t), 3)), 0, 255).astype(np.uint8)
    return xyz, rgb, label[hit]


@dataclass(frozen=True)
class Frame:
    """One rendered frame: stamp [s], cloud, colours, object pose truth (4x4) and its state (6,)."""

    stamp: float
    xyz: NDArray[np.float32]
    rgb: NDArray[np.uint8]
    truth: NDArray[np.float64]
    label: NDArray[np.int64] = field(repr=False)

    @property
    def truth_pose(self) -> NDArray[np.float64]:
        """(x, y, z, roll, pitch, yaw) of the object."""
        return matrix_to_pose(self.truth)


@dataclass(frozen=True)
class Sequence:
    """A rendered sequence of one tracked object with its reference shapes and moving flags."""

    name: str
    obj: SceneObject
    frames: tuple[Frame, ...]
    moving: NDArray[np.bool_]
    yaw_observable: bool = True
    viewpoint: tuple[float, float, float] | None = None


def smoothstep(u: NDArray[np.floating] | float) -> NDArray[np.float64]:
    """3u^2 - 2u^3 clipped to [0, 1]."""
    u = np.clip(np.asarray(u, float), 0.0, 1.0)
    return u * u * (3 - 2 * u)


ROOM: tuple[Shape, ...] = (
    Box((3.0, 3.0, 0.05), Paint((0.45, 0.45, 0.45)), _pose(0, 0, -0.05)),
    Box((0.05, 3.0, 1.5), Paint((0.8, 0.78, 0.7)), _pose(2.5, 0, 1.5)),
)
TABLE: tuple[Shape, ...] = (
    Box((0.4, 0.6, 0.025), Paint((0.55, 0.35, 0.2)), _pose(0.1, 0, 0.725)),
    Box((0.35, 0.55, 0.35), Paint((0.35, 0.25, 0.15)), _pose(0.1, 0, 0.35)),
)
HEAD_CAMERA = Camera(position=(-0.85, 0.0, 1.45), target=(0.05, 0.0, 0.8))

BOTTLE = SceneObject(
    "bottle", (Cylinder(0.035, 0.1, Paint((0.85, 0.1, 0.1), (0.95, 0.95, 0.95), split_axis=1)),)
)
BOX = SceneObject(
    "box", (Box((0.05, 0.08, 0.06), Paint((0.1, 0.2, 0.8), (0.95, 0.8, 0.1), split_axis=0)),)
)
HANDLE = SceneObject(
    "handle",
    (
        Box((0.012, 0.065, 0.012), Paint((0.2, 0.2, 0.25))),
        Box((0.024, 0.009, 0.009), Paint((0.2, 0.2, 0.25)), _pose(0.036, 0.045, 0)),
        Box((0.024, 0.009, 0.009), Paint((0.2, 0.2, 0.25)), _pose(0.036, -0.045, 0)),
    ),
)


def _sequence(
    name: str,
    obj: SceneObject,
    scene: Callable[[float], tuple[list[tuple[tuple[Shape, ...], NDArray]], NDArray, bool]],
    duration: float,
    fps: float,
    camera: Camera,
    rng: np.random.Generator,
    yaw_observable: bool = True,
) -> Sequence:
    frames, moving = [], []
    for i in range(int(round(duration * fps))):
        t = i / fps
        placed, truth, mv = scene(t)
        xyz, rgb, label = render(camera, placed, rng)
        frames.append(Frame(t, xyz, rgb, truth, label))
        moving.append(mv)
    return Sequence(name, obj, tuple(frames), np.array(moving), yaw_observable, camera.position)


def bottle_slide_lift(rng: np.random.Generator, fps: float = 30.0, camera: Camera = HEAD_CAMERA) -> Sequence:
    """Bottle still 1 s, slid 0.3 m across the table turning 0.5 rad (2 s), still 1 s, lifted 0.15 m
    (1 s), held still 1.5 s."""

    def scene(t: float):
        s = float(smoothstep((t - 1.0) / 2.0))
        lift = float(smoothstep((t - 4.0) / 1.0))
        pose = _pose(0.0, -0.15 + 0.3 * s, 0.85 + 0.15 * lift, yaw=0.5 * s)
        moving = (1.0 < t < 3.0) or (4.0 < t < 5.0)
        return [(ROOM, np.eye(4)), (TABLE, np.eye(4)), (BOTTLE.shapes, pose)], pose, moving

    return _sequence("bottle", BOTTLE, scene, 6.5, fps, camera, rng)


def box_slide_turn(rng: np.random.Generator, fps: float = 30.0, camera: Camera = HEAD_CAMERA) -> Sequence:
    """Box still 1 s, slid 0.25 m and turned 0.8 rad (2.5 s), still 1.5 s."""

    def scene(t: float):
        s = float(smoothstep((t - 1.0) / 2.5))
        pose = _pose(0.05 - 0.1 * s, 0.12 - 0.25 * s, 0.81, yaw=0.3 + 0.8 * s)
        return [(ROOM, np.eye(4)), (TABLE, np.eye(4)), (BOX.shapes, pose)], pose, 1.0 < t < 3.5

    return _sequence("box", BOX, scene, 5.0, fps, camera, rng)


DOOR_CAMERA = Camera(position=(-0.45, 0.05, 1.5), target=(0.5, 0.25, 1.0))
_HINGE = _pose(0.6, -0.45, 0.0)
_DOOR_PANEL = Box((0.02, 0.45, 1.0), Paint((0.92, 0.9, 0.82)), _pose(0.0, 0.45, 1.0))
_HANDLE_IN_DOOR = _pose(-0.02 - 0.06, 0.78, 1.0)


def door_handle_open(rng: np.random.Generator, fps: float = 30.0, camera: Camera = DOOR_CAMERA) -> Sequence:
    """Door (hinge at y = -0.45 m) closed 1 s, opened 0.6 rad away from the camera (3 s), still 1 s.

    The tracked object is the handle (a bar on two standoffs), which orbits the hinge and turns.
    """
    walls = (
        Box((0.05, 1.0, 1.2), Paint((0.75, 0.75, 0.7)), _pose(0.62, -1.5, 1.2)),
        Box((0.05, 1.0, 1.2), Paint((0.75, 0.75, 0.7)), _pose(0.62, 1.5, 1.2)),
    )

    def scene(t: float):
        theta = -0.6 * float(smoothstep((t - 1.0) / 3.0))
        door = _HINGE @ _pose(0, 0, 0, yaw=theta)
        handle = door @ _HANDLE_IN_DOOR
        placed = [(ROOM, np.eye(4)), (walls, np.eye(4)), ((_DOOR_PANEL,), door), (HANDLE.shapes, handle)]
        return placed, handle, 1.0 < t < 4.0

    return _sequence("handle", HANDLE, scene, 5.0, fps, camera, rng)


SEQUENCES: dict[str, Callable[..., Sequence]] = {
    "bottle": bottle_slide_lift,
    "box": box_slide_turn,
    "handle": door_handle_open,
}
