"""Cloud placement and cropping: raw sensor clouds into the world frame from an estimated pose."""

from __future__ import annotations

from bisect import bisect_left
from collections import deque
from dataclasses import dataclass, field

import numpy as np

from domain.errors import InvalidValue


def pose_matrix(position: np.ndarray, quaternion_xyzw: np.ndarray) -> np.ndarray:
    """4 x 4 transform of a position [m] and unit quaternion (x, y, z, w)."""
    x, y, z, w = (float(v) for v in quaternion_xyzw)
    t = np.eye(4)
    t[:3, :3] = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ]
    t[:3, 3] = position
    return t


def ground_frame(position: np.ndarray, quaternion_xyzw: np.ndarray) -> np.ndarray:
    """World ← ground frame (4 x 4) under a base pose: its x, y and yaw, on the floor (z = 0)."""
    x, y, z, w = (float(v) for v in quaternion_xyzw)
    yaw = float(np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)))
    t = np.eye(4)
    t[:2, :2] = [[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]]
    t[:2, 3] = np.asarray(position, dtype=float)[:2]
    return t


def transform(points: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Points (N, 3) [m] moved by a 4 x 4 transform, as float32."""
    pts = np.asarray(points, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] != 3:
        raise InvalidValue(f"points must be N x 3, got shape {pts.shape}")
    return (pts @ t[:3, :3].T + t[:3, 3]).astype(np.float32)


def crop_above(points: np.ndarray, colors: np.ndarray, max_z: float) -> tuple[np.ndarray, np.ndarray]:
    """Drop points higher than max_z [m] (mapping keeps what the feet can meet, thesis 4.5.1)."""
    keep = points[:, 2] <= max_z
    return points[keep], colors[keep]


@dataclass
class TimedHistory:
    """Recent values by robot time (estimated base poses, joint positions), to place each scan
    with the robot's state at its time: a camera placed with the latest joint state is off by the
    head's and torso's motion since the image was taken."""

    horizon_s: float = 5.0
    _times: deque[float] = field(default_factory=deque)
    _values: deque[np.ndarray] = field(default_factory=deque)

    def add(self, time_s: float, value: np.ndarray) -> None:
        if self._times and time_s < self._times[-1]:
            self._times.clear()
            self._values.clear()  # the clock went back (a restarted robot): start over
        self._times.append(time_s)
        self._values.append(value)
        while self._times and self._times[-1] - self._times[0] > self.horizon_s:
            self._times.popleft()
            self._values.popleft()

    def at(self, time_s: float) -> np.ndarray | None:
        """The value closest in time to `time_s` (None when there is none)."""
        if not self._times:
            return None
        times = list(self._times)
        i = bisect_left(times, time_s)
        if i == 0:
            return self._values[0]
        if i >= len(times):
            return self._values[-1]
        return self._values[i] if times[i] - time_s < time_s - times[i - 1] else self._values[i - 1]


@dataclass
class SweepAccumulator:
    """World-frame laser batches over the last `window_s` seconds of robot time (a half turn)."""

    window_s: float = 3.0
    _batches: deque[tuple[float, np.ndarray, np.ndarray]] = field(default_factory=deque)

    def add(self, time_s: float, points: np.ndarray, colors: np.ndarray) -> None:
        if self._batches and time_s < self._batches[-1][0]:
            self._batches.clear()
        self._batches.append((time_s, points, colors))
        while self._batches and time_s - self._batches[0][0] > self.window_s:
            self._batches.popleft()

    def cloud(self) -> tuple[np.ndarray, np.ndarray]:
        """All points of the window and their colours."""
        if not self._batches:
            return np.zeros((0, 3), np.float32), np.zeros((0, 3), np.uint8)
        return (np.concatenate([b[1] for b in self._batches]), np.concatenate([b[2] for b in self._batches]))
