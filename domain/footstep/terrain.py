"""Synthetic terrain clouds for tests and benchmarks: flat, stairs, hills, and cut-off gap and wall scenes.

Each terrain gives a sensed-like cloud (jittered grid samples with noise, risers included) and, for tests
only, its true surface: height of the top surface and a dense truth cloud of every face.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from domain.footstep.errors import InvalidParameter

HeightFn = Callable[[np.ndarray, np.ndarray], np.ndarray]


@dataclass(frozen=True)
class Terrain:
    """A synthetic scene: name, cloud [n x 3, m], top-surface height function z(x, y) [m], and the
    start/goal stance centres (x, y, theta) [m, m, rad] it was built for. `truth` samples every face."""

    name: str
    points: np.ndarray
    height: HeightFn
    start: tuple[float, float, float]
    goal: tuple[float, float, float]
    truth: np.ndarray


def _grid(x0: float, x1: float, y0: float, y1: float, spacing: float, rng: np.random.Generator,
          jitter: float) -> tuple[np.ndarray, np.ndarray]:
    xs = np.arange(x0, x1 + 1e-9, spacing)
    ys = np.arange(y0, y1 + 1e-9, spacing)
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    gx, gy = gx.ravel(), gy.ravel()
    if jitter > 0:
        gx = gx + rng.uniform(-jitter, jitter, gx.shape)
        gy = gy + rng.uniform(-jitter, jitter, gy.shape)
    return gx, gy


def _check(spacing: float, noise: float) -> None:
    if not spacing > 0:
        raise InvalidParameter(f"terrain spacing must be > 0, got {spacing}")
    if noise < 0:
        raise InvalidParameter(f"terrain noise must be >= 0, got {noise}")


def _finish(name: str, x: np.ndarray, y: np.ndarray, z: np.ndarray, extra: list[np.ndarray], height: HeightFn,
            start: tuple[float, float, float], goal: tuple[float, float, float], noise: float,
            rng: np.random.Generator) -> Terrain:
    top = np.column_stack((x, y, z))
    truth = np.concatenate([top, *extra]) if extra else top
    pts = truth + rng.normal(0.0, noise, truth.shape) if noise > 0 else truth.copy()
    return Terrain(name, pts, height, start, goal, truth)


def flat(length: float = 4.0, width: float = 2.0, spacing: float = 0.02, noise: float = 0.003,
         seed: int = 0) -> Terrain:
    """Level ground z = 0 from x = -0.5 to length - 0.5, |y| <= width / 2; goal 3 m ahead."""
    _check(spacing, noise)
    rng = np.random.default_rng(seed)
    x, y = _grid(-0.5, length - 0.5, -width / 2, width / 2, spacing, rng, spacing / 4)

    def height(px: np.ndarray, py: np.ndarray) -> np.ndarray:
        return np.zeros(np.broadcast(px, py).shape)

    return _finish("flat", x, y, height(x, y), [], height, (0.0, 0.0, 0.0),
                   (min(3.0, length - 1.0), 0.0, 0.0), noise, rng)


def stairs(n_steps: int = 4, riser: float = 0.12, tread: float = 0.30, run_up: float = 1.0,
           landing: float = 1.3, width: float = 2.0, spacing: float = 0.02, noise: float = 0.003,
           seed: int = 0) -> Terrain:
    """Flat run-up, `n_steps` steps up (riser [m], tread [m]) from x = run_up, then a landing; goal on it."""
    _check(spacing, noise)
    if n_steps < 1 or not (riser > 0 and tread > 0):
        raise InvalidParameter(f"stairs need n_steps >= 1 and positive riser/tread, got {n_steps}, {riser}, {tread}")
    rng = np.random.default_rng(seed)
    x_end = run_up + n_steps * tread + landing
    x, y = _grid(-0.5, x_end, -width / 2, width / 2, spacing, rng, spacing / 4)

    def height(px: np.ndarray, py: np.ndarray) -> np.ndarray:
        k = np.clip(np.floor((np.asarray(px) - run_up) / tread) + 1, 0, n_steps)
        return (k * riser) * np.ones(np.broadcast(px, py).shape)

    faces = []
    for k in range(1, n_steps + 1):
        xf = run_up + (k - 1) * tread
        zs = np.arange((k - 1) * riser + spacing, k * riser - 1e-9, spacing)
        ys = np.arange(-width / 2, width / 2 + 1e-9, spacing)
        gz, gy = np.meshgrid(zs, ys, indexing="ij")
        faces.append(np.column_stack((np.full(gz.size, xf), gy.ravel(), gz.ravel())))
    goal_x = min(run_up + n_steps * tread + landing / 2, 3.0 if x_end > 3.3 else x_end - 0.3)
    return _finish("stairs", x, y, height(x, y), faces, height, (0.0, 0.0, 0.0), (goal_x, 0.0, 0.0), noise, rng)


def hills(length: float = 4.0, width: float = 2.5, amplitude: float = 0.08, wavelength: float = 2.0,
          spacing: float = 0.02, noise: float = 0.003, seed: int = 0) -> Terrain:
    """A smooth height field (sum of three random-phase sinusoids): curved everywhere, no planes."""
    _check(spacing, noise)
    if amplitude < 0 or not wavelength > 0:
        raise InvalidParameter(f"hills need amplitude >= 0 and wavelength > 0, got {amplitude}, {wavelength}")
    rng = np.random.default_rng(seed)
    ph = rng.uniform(0, 2 * np.pi, 3)
    ang = rng.uniform(0, np.pi, 3)
    k = 2 * np.pi / wavelength

    def height(px: np.ndarray, py: np.ndarray) -> np.ndarray:
        px, py = np.asarray(px, float), np.asarray(py, float)
        z = np.zeros(np.broadcast(px, py).shape)
        for a, p in zip(ang, ph, strict=True):
            z = z + amplitude / 2 * np.sin(k * (np.cos(a) * px + np.sin(a) * py) + p)
        return z

    x, y = _grid(-0.5, length - 0.5, -width / 2, width / 2, spacing, rng, spacing / 4)
    return _finish("hills", x, y, height(x, y), [], height, (0.0, 0.0, 0.0),
                   (min(3.0, length - 1.0), 0.0, 0.0), noise, rng)


def gap(gap_start: float = 1.2, gap_width: float = 0.7, length: float = 3.5, width: float = 2.0,
        spacing: float = 0.03, noise: float = 0.002, seed: int = 0) -> Terrain:
    """Flat ground cut across its whole width by a gap wider than any stride: the goal beyond is cut off."""
    _check(spacing, noise)
    rng = np.random.default_rng(seed)
    x, y = _grid(-0.5, length - 0.5, -width / 2, width / 2, spacing, rng, spacing / 4)
    keep = (x < gap_start) | (x > gap_start + gap_width)
    x, y = x[keep], y[keep]

    def height(px: np.ndarray, py: np.ndarray) -> np.ndarray:
        px = np.asarray(px, float)
        return np.where((px >= gap_start) & (px <= gap_start + gap_width), np.nan, 0.0) * np.ones(
            np.broadcast(px, py).shape)

    return _finish("gap", x, y, np.zeros_like(x), [], height, (0.0, 0.0, 0.0), (length - 1.0, 0.0, 0.0), noise, rng)


def wall(wall_x: float = 1.2, wall_height: float = 0.6, thickness: float = 0.08, length: float = 3.5,
         width: float = 2.0, spacing: float = 0.03, noise: float = 0.002, seed: int = 0) -> Terrain:
    """Flat ground with a wall across its whole width, too high to step on and too thin to stand on."""
    _check(spacing, noise)
    rng = np.random.default_rng(seed)
    x, y = _grid(-0.5, length - 0.5, -width / 2, width / 2, spacing, rng, spacing / 4)
    on_wall = (x >= wall_x) & (x <= wall_x + thickness)
    z = np.where(on_wall, wall_height, 0.0)
    faces = []
    zs = np.arange(spacing, wall_height - 1e-9, spacing)
    ys = np.arange(-width / 2, width / 2 + 1e-9, spacing)
    gz, gy = np.meshgrid(zs, ys, indexing="ij")
    for xf in (wall_x, wall_x + thickness):
        faces.append(np.column_stack((np.full(gz.size, xf), gy.ravel(), gz.ravel())))

    def height(px: np.ndarray, py: np.ndarray) -> np.ndarray:
        px = np.asarray(px, float)
        return np.where((px >= wall_x) & (px <= wall_x + thickness), wall_height, 0.0) * np.ones(
            np.broadcast(px, py).shape)

    return _finish("wall", x, y, z, faces, height, (0.0, 0.0, 0.0), (length - 1.0, 0.0, 0.0), noise, rng)


def cluttered(length: float = 4.5, width: float = 2.5, holes: int = 10, boxes: int = 8, spacing: float = 0.02,
              noise: float = 0.003, seed: int = 0) -> Terrain:
    """Flat ground with random round holes (radius 0.15-0.35 m) and boxes (0.25-0.6 m wide, 0.05-0.4 m
    tall, walls sampled); 0.6 m around the start and goal stay clear. The search has to pick its way."""
    _check(spacing, noise)
    if holes < 0 or boxes < 0:
        raise InvalidParameter(f"cluttered needs holes, boxes >= 0, got {holes}, {boxes}")
    rng = np.random.default_rng(seed)
    start, goal = (0.0, 0.0, 0.0), (min(3.0, length - 1.0), 0.0, 0.0)
    x0, x1, y0, y1 = -0.5, length - 0.5, -width / 2, width / 2

    def clear(cx: float, cy: float, r: float) -> bool:
        return all(np.hypot(cx - p[0], cy - p[1]) > r + 0.6 for p in (start, goal))

    hole_list: list[tuple[float, float, float]] = []
    while len(hole_list) < holes:
        c = (rng.uniform(x0, x1), rng.uniform(y0, y1), rng.uniform(0.15, 0.35))
        if clear(*c):
            hole_list.append(c)
    box_list: list[tuple[float, float, float, float, float]] = []
    while len(box_list) < boxes:
        cx, cy = rng.uniform(x0, x1), rng.uniform(y0, y1)
        sx, sy, h = rng.uniform(0.25, 0.6), rng.uniform(0.25, 0.6), rng.uniform(0.05, 0.4)
        if clear(cx, cy, max(sx, sy) / 2 * 1.5):
            box_list.append((cx - sx / 2, cx + sx / 2, cy - sy / 2, cy + sy / 2, h))

    def height(px: np.ndarray, py: np.ndarray) -> np.ndarray:
        px, py = np.asarray(px, float), np.asarray(py, float)
        z = np.zeros(np.broadcast(px, py).shape)
        for hx, hy, r in hole_list:
            z = np.where(np.hypot(px - hx, py - hy) < r, np.nan, z)
        for bx0, bx1, by0, by1, h in box_list:  # a box may stand over a hole: its top is whole
            inside = (px >= bx0) & (px <= bx1) & (py >= by0) & (py <= by1)
            z = np.where(inside, np.fmax(z, h), z)
        return z

    x, y = _grid(x0, x1, y0, y1, spacing, rng, spacing / 4)
    z = height(x, y)
    keep = ~np.isnan(z)
    faces = []
    for bx0, bx1, by0, by1, h in box_list:
        zs = np.arange(spacing, h - 1e-9, spacing)
        for (ax, ay), (bx, by) in (((bx0, by0), (bx1, by0)), ((bx1, by0), (bx1, by1)), ((bx1, by1), (bx0, by1)),
                                   ((bx0, by1), (bx0, by0))):
            n = max(2, int(np.hypot(bx - ax, by - ay) / spacing))
            s = np.linspace(0, 1, n)
            gs, gz = np.meshgrid(s, zs, indexing="ij")
            faces.append(np.column_stack((ax + (bx - ax) * gs.ravel(), ay + (by - ay) * gs.ravel(), gz.ravel())))
    return _finish("cluttered", x[keep], y[keep], z[keep], faces, height, start, goal, noise, rng)
