"""Local perception for the planner (thesis 4.4.1): candidate points, RANSAC plane, projection, support check."""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import IntEnum

import numpy as np

from domain.footstep.geometry import (
    SOLE_LENGTH_M,
    SOLE_SAMPLES_LOCAL,
    SOLE_WIDTH_M,
    Plane,
    sole_pose,
)
from domain.footstep.grid_index import GridIndex
from domain.footstep.params import PlannerParams

HALF_L = SOLE_LENGTH_M / 2
HALF_W = SOLE_WIDTH_M / 2


class Support(IntEnum):
    """Outcome of the support check of one projected footstep (eq. 4.26-4.28)."""

    NONE = 0
    """No sample point of the sole has a cloud point within dr."""
    PARTIAL = 1
    """Some sample points are supported, or the sole collides with points above it (near an edge)."""
    FULL = 2
    """Every sample point is supported, nothing sticks up through the sole, the slope is acceptable, and
    the points near the sole lie on its plane (mean distance within surface_tolerance)."""


@dataclass(frozen=True)
class Footprint:
    """Cloud points around one 2-D footstep: world xyz [m], sole-frame xy [m] (fine-filtered: the sole
    rectangle grown by dr), the mask of those under the sole itself, and any extra columns."""

    x: float
    y: float
    theta: float
    points: np.ndarray
    local: np.ndarray
    inside: np.ndarray
    extra: np.ndarray | None = None


@dataclass(frozen=True)
class SupportCheck:
    """Result of a support check: verdict, SE(3) sole pose [4x4, m], and a shift hint in the sole frame.

    `hint` is a unit xy direction [-] pointing away from the unsupported corners and colliding
    points (used by local refinement, Alg. 4), or (0, 0) when there is nothing to move away from.
    """

    support: Support
    pose: np.ndarray
    plane: Plane
    hint: tuple[float, float]


class LocalPerceiver:
    """Answers the planner's questions about one point cloud through a 2-D grid index (Fig. 4.9).

    The cloud is (n, 3) [m] in the planning frame (z up); non-finite rows are dropped (`dropped`).
    Extra columns beyond xyz are carried along (used by the separative perceiver for labels).
    """

    def __init__(self, cloud: np.ndarray, params: PlannerParams | None = None, cell: float = 0.05) -> None:
        self.index = GridIndex(cloud, cell)
        self.dropped = self.index.dropped
        """Non-finite cloud rows dropped [-]."""
        self.prepare(params or PlannerParams())

    def prepare(self, params: PlannerParams) -> None:
        """Take the perception parameters of a request and reseed RANSAC (`plan` calls this first), so
        one perceiver serves requests with changing parameters and the same request gives the same plan."""
        self.params = params
        self._reach = math.hypot(HALF_L, HALF_W) + params.support_radius
        self._rng = np.random.default_rng(params.seed)
        self._cos_slope = math.cos(params.max_slope)

    def covers(self, x: float, y: float, margin: float = 0.0) -> bool:
        """Whether (x, y) [m] lies within the cloud's xy extent grown by `margin` [m]."""
        return self.index.contains_xy(x, y, margin)

    def swing_clear(self, start: np.ndarray, end: np.ndarray, clearance: float) -> bool:
        """Whether the swing foot can travel from sole pose `start` to `end` [4x4, m]: no cloud point in
        the capsule of radius half a sole width around the segment between their centres rises more than
        `clearance` [m] above the higher of the two soles (an addition to the thesis: walls cut paths off).
        """
        a, b = start[:2, 3], end[:2, 3]
        r = HALF_W
        lo = np.minimum(a, b) - r
        hi = np.maximum(a, b) + r
        pts = self.index.box(lo[0], lo[1], hi[0], hi[1])
        if len(pts) == 0:
            return True
        limit = max(start[2, 3], end[2, 3]) + clearance
        high = pts[pts[:, 2] > limit]
        if len(high) == 0:
            return True
        ab = b - a
        L2 = float(ab @ ab)
        rel = high[:, :2] - a
        t = np.clip(rel @ ab / L2, 0.0, 1.0) if L2 > 1e-12 else np.zeros(len(high))
        d = rel - t[:, None] * ab
        return not bool(((d * d).sum(axis=1) < r * r).any())

    def footprint(self, x: float, y: float, theta: float) -> Footprint:
        """Candidate points of a footstep: coarse box from the index, then a fine sole-rectangle filter."""
        r = self._reach
        cand = self.index.box(x - r, y - r, x + r, y + r)
        c, s = math.cos(theta), math.sin(theta)
        dx = cand[:, 0] - x
        dy = cand[:, 1] - y
        lx = c * dx + s * dy
        ly = c * dy - s * dx
        dr = self.params.support_radius
        ax, ay = np.abs(lx), np.abs(ly)
        keep = (ax <= HALF_L + dr) & (ay <= HALF_W + dr)
        pts = cand[keep]
        local = np.empty((len(pts), 2))
        local[:, 0] = lx[keep]
        local[:, 1] = ly[keep]
        inside = (ax[keep] <= HALF_L) & (ay[keep] <= HALF_W)
        if pts.shape[1] > 3:
            return Footprint(x, y, theta, np.ascontiguousarray(pts[:, :3]), local, inside, pts[:, 3:])
        return Footprint(x, y, theta, pts, local, inside, None)

    def estimate_plane(self, fp: Footprint) -> Plane | None:
        """RANSAC plane [93] on the points under the sole, refined by least squares on its inliers.

        Planes steeper than max_slope are never chosen; None when too few points or no plane fits.
        """
        p = self.params
        pts = fp.points[fp.inside]
        n = len(pts)
        if n < p.min_plane_points:
            return None
        m = p.ransac_iterations
        idx = self._rng.integers(0, n, size=(m, 3))
        a, b, c = pts[idx[:, 0]], pts[idx[:, 1]], pts[idx[:, 2]]
        u, v = b - a, c - a
        normals = np.empty_like(u)
        normals[:, 0] = u[:, 1] * v[:, 2] - u[:, 2] * v[:, 1]
        normals[:, 1] = u[:, 2] * v[:, 0] - u[:, 0] * v[:, 2]
        normals[:, 2] = u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]
        norm = np.sqrt(np.einsum("ij,ij->i", normals, normals))
        ok = norm > 1e-9
        normals[ok] /= norm[ok, None]
        normals[normals[:, 2] < 0] *= -1
        ok &= normals[:, 2] >= self._cos_slope
        if not ok.any():
            return None
        normals, a = normals[ok], a[ok]
        offs = -np.einsum("ij,ij->i", normals, a)
        dist = np.abs(pts @ normals.T + offs)
        score = (dist < p.ransac_threshold).sum(axis=0)
        best = int(np.argmax(score))
        inl = pts[dist[:, best] < p.ransac_threshold]
        if len(inl) < 3:
            return None
        # least squares z = a x + b y + c on the inliers (planes here are within max_slope of level)
        k = len(inl)
        centre = inl.sum(axis=0) / k
        q = inl - centre
        qx, qy, qz = q[:, 0], q[:, 1], q[:, 2]
        sxx, sxy, syy, sxz, syz = qx @ qx, qx @ qy, qy @ qy, qx @ qz, qy @ qz
        det = sxx * syy - sxy * sxy
        if det <= 1e-12 * max(1.0, sxx * syy):
            normal = normals[best]
        else:
            ga = (sxz * syy - syz * sxy) / det
            gb = (syz * sxx - sxz * sxy) / det
            normal = np.array([-ga, -gb, 1.0])
            if 1.0 / math.sqrt(1.0 + ga * ga + gb * gb) < self._cos_slope:
                normal = normals[best]
        return Plane.from_normal(normal, centre)

    def check(self, fp: Footprint, plane: Plane) -> SupportCheck:
        """Project the footstep onto `plane` and check support (eq. 4.26-4.28), clearance above the sole, and
        that the cloud under the sole lies on the plane (so an inherited plane cannot drift off the ground)."""
        p = self.params
        pose = sole_pose(fp.x, fp.y, fp.theta, plane)
        if plane.normal[2] < self._cos_slope:
            return SupportCheck(Support.NONE, pose, plane, (0.0, 0.0))
        pts = fp.points
        if len(pts) == 0:
            return SupportCheck(Support.NONE, pose, plane, (0.0, 0.0))
        q = SOLE_SAMPLES_LOCAL @ pose[:3, :3].T + pose[:3, 3]
        rel = pts - pose[:3, 3]
        # |p - q|^2 = |p - t|^2 - 2 (p - t).(q - t) + |q - t|^2, without a (k, 5, 3) temporary
        qr = q - pose[:3, 3]
        d2 = np.einsum("ij,ij->i", rel, rel)[:, None] - 2.0 * (rel @ qr.T) + np.einsum("ij,ij->i", qr, qr)
        supported = (d2 < p.support_radius**2).any(axis=0)
        n = np.asarray(plane.normal)
        height = pts @ n + plane.offset
        inside = fp.inside
        collide = inside & (height > p.sole_clearance) & (height < p.obstacle_height)
        n_sup = int(supported.sum())
        if n_sup == 5 and not collide.any():
            near = np.abs(height[inside])
            near = near[near < p.support_radius]
            if len(near) and float(near.mean()) <= p.surface_tolerance:
                return SupportCheck(Support.FULL, pose, plane, (0.0, 0.0))
            return SupportCheck(Support.PARTIAL, pose, plane, (0.0, 0.0))  # the plane does not fit here
        if n_sup == 0:
            return SupportCheck(Support.NONE, pose, plane, (0.0, 0.0))
        away = np.zeros(2)
        if not supported.all():
            away -= SOLE_SAMPLES_LOCAL[~supported, :2].mean(axis=0)
        if collide.any():
            away -= fp.local[collide].mean(axis=0)
        nrm = float(np.hypot(away[0], away[1]))
        hint = (float(away[0] / nrm), float(away[1] / nrm)) if nrm > 1e-9 else (0.0, 0.0)
        return SupportCheck(Support.PARTIAL, pose, plane, hint)

