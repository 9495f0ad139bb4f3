"""Coloured primitive shapes (box, cylinder) posed in a frame: ray casting and surface sampling.

Used to build reference models from object geometry (4. of issue 6) and by `synthetic` to render
visible-surface clouds. A shape may carry two colours split by the sign of one local coordinate,
which makes e.g. a bottle's yaw observable.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from domain.tracking.errors import TrackingError


def _identity() -> NDArray[np.float64]:
    return np.eye(4)


@dataclass(frozen=True)
class Paint:
    """Colour of a shape: rgb [0-1], or rgb where local[split_axis] < 0 and rgb2 where >= 0."""

    rgb: tuple[float, float, float]
    rgb2: tuple[float, float, float] | None = None
    split_axis: int = 1

    def colour(self, local: NDArray[np.floating]) -> NDArray[np.float32]:
        """Unit RGB (N, 3) of points given in the shape's local frame (N, 3)."""
        out = np.tile(np.asarray(self.rgb, np.float32), (len(local), 1))
        if self.rgb2 is not None:
            out[local[:, self.split_axis] >= 0.0] = np.asarray(self.rgb2, np.float32)
        return out


@dataclass(frozen=True)
class Box:
    """Axis-aligned box in its local frame: half extents [m]; pose maps local to parent frame."""

    half: tuple[float, float, float]
    paint: Paint
    pose: NDArray[np.float64] = field(default_factory=_identity)

    def intersect_local(self, o: NDArray, d: NDArray) -> NDArray[np.float64]:
        """Ray parameter t of the first hit for local rays o + t d (K, 3); inf if missed."""
        h = np.asarray(self.half)
        with np.errstate(divide="ignore", invalid="ignore"):
            inv = 1.0 / d
            t1 = (-h - o) * inv
            t2 = (h - o) * inv
        tmin = np.nanmax(np.minimum(t1, t2), axis=1)
        tmax = np.nanmin(np.maximum(t1, t2), axis=1)
        hit = (tmax >= tmin) & (tmin > 1e-9)
        return np.where(hit, tmin, np.inf)

    def contains(self, p: NDArray[np.floating], margin: float = 0.0) -> NDArray[np.bool_]:
        """Whether parent-frame points (N, 3) are strictly inside the box shrunk by -margin [m]."""
        local = (p - self.pose[:3, 3]) @ self.pose[:3, :3]
        return np.all(np.abs(local) < np.asarray(self.half) + margin, axis=1)

    def sample_local(self, spacing: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Points on the surface on a grid of about `spacing` [m], and their outward normals."""
        h = np.asarray(self.half)
        pts, nrm = [], []
        for axis in range(3):
            u, v = [a for a in range(3) if a != axis]
            nu = max(int(np.ceil(2 * h[u] / spacing)), 1)
            nv = max(int(np.ceil(2 * h[v] / spacing)), 1)
            gu = (np.arange(nu) + 0.5) / nu * 2 * h[u] - h[u]
            gv = (np.arange(nv) + 0.5) / nv * 2 * h[v] - h[v]
            uu, vv = np.meshgrid(gu, gv, indexing="ij")
            for sign in (-1.0, 1.0):
                p = np.zeros((uu.size, 3))
                p[:, u] = uu.ravel()
                p[:, v] = vv.ravel()
                p[:, axis] = sign * h[axis]
                pts.append(p)
                n = np.zeros_like(p)
                n[:, axis] = sign
                nrm.append(n)
        return np.concatenate(pts), np.concatenate(nrm)


@dataclass(frozen=True)
class Cylinder:
    """Cylinder along local z: radius and half height [m]; pose maps local to parent frame."""

    radius: float
    half_height: float
    paint: Paint
    pose: NDArray[np.float64] = field(default_factory=_identity)

    def intersect_local(self, o: NDArray, d: NDArray) -> NDArray[np.float64]:
        """Ray parameter t of the first hit (side or caps) for local rays; inf if missed."""
        r, hh = self.radius, self.half_height
        a = d[:, 0] ** 2 + d[:, 1] ** 2
        b = 2.0 * (o[:, 0] * d[:, 0] + o[:, 1] * d[:, 1])
        c = o[:, 0] ** 2 + o[:, 1] ** 2 - r * r
        disc = b * b - 4 * a * c
        with np.errstate(divide="ignore", invalid="ignore"):
            ts = (-b - np.sqrt(np.where(disc >= 0, disc, 0.0))) / (2 * a)
            zs = o[:, 2] + ts * d[:, 2]
            side = np.where((disc >= 0) & (a > 1e-12) & (ts > 1e-9) & (np.abs(zs) <= hh), ts, np.inf)
            best = side
            for zc in (-hh, hh):
                tc = (zc - o[:, 2]) / d[:, 2]
                xc = o[:, 0] + tc * d[:, 0]
                yc = o[:, 1] + tc * d[:, 1]
                ok = (tc > 1e-9) & (xc * xc + yc * yc <= r * r)
                best = np.minimum(best, np.where(ok, tc, np.inf))
        return best

    def contains(self, p: NDArray[np.floating], margin: float = 0.0) -> NDArray[np.bool_]:
        """Whether parent-frame points (N, 3) are strictly inside the cylinder grown by margin [m]."""
        local = (p - self.pose[:3, 3]) @ self.pose[:3, :3]
        radial = np.hypot(local[:, 0], local[:, 1]) < self.radius + margin
        return radial & (np.abs(local[:, 2]) < self.half_height + margin)

    def sample_local(self, spacing: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Points on side and caps on a grid of about `spacing` [m], and their outward normals."""
        r, hh = self.radius, self.half_height
        na = max(int(np.ceil(2 * np.pi * r / spacing)), 3)
        nz = max(int(np.ceil(2 * hh / spacing)), 1)
        ang = (np.arange(na) + 0.5) / na * 2 * np.pi
        zz = (np.arange(nz) + 0.5) / nz * 2 * hh - hh
        aa, z2 = np.meshgrid(ang, zz, indexing="ij")
        side = np.stack([r * np.cos(aa).ravel(), r * np.sin(aa).ravel(), z2.ravel()], axis=1)
        g = (np.arange(-r, r + 1e-12, spacing))
        gx, gy = np.meshgrid(g, g, indexing="ij")
        inside = gx**2 + gy**2 <= r * r
        disc = np.stack([gx[inside], gy[inside]], axis=1)
        caps = [np.c_[disc, np.full(len(disc), z)] for z in (-hh, hh)]
        side_n = np.c_[side[:, :2] / r, np.zeros(len(side))]
        caps_n = [np.tile([0.0, 0.0, np.sign(z)], (len(disc), 1)) for z in (-hh, hh)]
        return np.concatenate([side, *caps]), np.concatenate([side_n, *caps_n])


Shape = Box | Cylinder


def transform_points(t: NDArray[np.floating], p: NDArray[np.floating]) -> NDArray[np.float64]:
    """Apply a 4x4 transform to points (N, 3)."""
    return p @ t[:3, :3].T + t[:3, 3]


def sample_surface(
    shapes: list[Shape] | tuple[Shape, ...], spacing: float
) -> tuple[NDArray[np.float64], NDArray[np.float32], NDArray[np.float64]]:
    """Surface points (in the shapes' parent frame), unit RGB colours and outward unit normals
    of a union of shapes; points inside another shape of the union are left out."""
    if spacing <= 0.0:
        raise TrackingError(f"surface sampling spacing must be > 0 m, got {spacing}")
    pts, cols, nrms = [], [], []
    for s in shapes:
        local, n = s.sample_local(spacing)
        pts.append(transform_points(s.pose, local))
        cols.append(s.paint.colour(local))
        nrms.append(n @ s.pose[:3, :3].T)
    keep = []
    for i, p in enumerate(pts):
        inside = np.zeros(len(p), dtype=bool)
        for j, other in enumerate(shapes):
            if j != i:
                inside |= other.contains(p, margin=-1e-9)
        keep.append(~inside)
    return (
        np.concatenate([p[k] for p, k in zip(pts, keep, strict=True)]),
        np.concatenate([c[k] for c, k in zip(cols, keep, strict=True)]),
        np.concatenate([n[k] for n, k in zip(nrms, keep, strict=True)]),
    )
