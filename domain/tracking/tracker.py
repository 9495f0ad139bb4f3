"""ObjectTracker: the 6-DoF point-cloud particle filter of chapter 5 with the Stable/Lost logic of 6.5.2.

One tracker follows one object in one frame. `update(xyz, rgb, stamp)` runs one step of Alg. 8:
KLD-sampled resampling with the mixed motion model, hypothesis clouds, region of interest from
their bounding box, a nearest-neighbour index over the cropped sensor points, weights by the
observation model and relative normalisation, and the weighted-mean estimate with covariance.
While Stable it only checks for changed points near the object and repeats its last estimate.
"""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from numpy.typing import NDArray

from domain.tracking.change import ChangeDetector
from domain.tracking.colour import as_unit_rgb, hsv_cone
from domain.tracking.errors import FrameMismatch, InvalidCloud, StampError, TinyReference
from domain.tracking.estimate import TrackEstimate, TrackState, weighted_mean_pose
from domain.tracking.kld import kld_count
from domain.tracking.likelihood import relative_normalise
from domain.tracking.motion import predict, resample
from domain.tracking.nearest import EmptyNearest, KDTreeNearest, NearestIndex, VoxelNearest
from domain.tracking.params import TrackerParams
from domain.tracking.reference import ReferenceModel
from domain.tracking.rotation import euler_to_matrix, wrap_angle
from domain.tracking.voxel import voxel_downsample

_LOST_COV = np.diag(np.full(6, np.inf))


def particles_around(
    pose: NDArray[np.floating], spread: NDArray[np.floating], n: int, rng: np.random.Generator
) -> NDArray[np.float64]:
    """`n` particles (n, 6) drawn normally around `pose` (x, y, z [m], roll, pitch, yaw [rad]) with
    per-axis standard deviations `spread`, angles wrapped."""
    parts = np.asarray(pose, dtype=np.float64) + rng.standard_normal((n, 6)) * np.asarray(spread, dtype=np.float64)
    parts[:, 3:] = wrap_angle(parts[:, 3:])
    return parts


class ObjectTracker:
    """Particle-filter tracker of one reference model; not thread-safe, call update() from one thread.

    Args:
        reference: the object's coloured cloud in its own frame.
        initial: a pose (6,) = (x, y, z [m], roll, pitch, yaw [rad]) in `frame`, or particles (M, 6)
            (e.g. from `planes.sample_on_plane`).
        params: tracker parameters (changeable later with `set_params`).
        rng: the only source of randomness.
        frame: the frame clouds must be given in.
        initial_spread: standard deviations (6,) around an initial pose [m, rad].
        clock: monotonic clock [s] used for compute_time.
    """

    def __init__(
        self,
        reference: ReferenceModel,
        initial: NDArray[np.floating],
        params: TrackerParams,
        rng: np.random.Generator,
        frame: str = "world",
        initial_spread: NDArray[np.floating] | None = None,
        clock: Callable[[], float] = time.perf_counter,
    ) -> None:
        self._reference = reference
        self._rng = rng
        self.frame = frame
        self._clock = clock
        self._pool: ThreadPoolExecutor | None = None
        self._params = params
        self._set_reference_cloud()
        init = np.asarray(initial, dtype=np.float64)
        if init.shape == (6,):
            spread = (
                np.array([0.01, 0.01, 0.01, 0.05, 0.05, 0.05])
                if initial_spread is None
                else np.asarray(initial_spread, dtype=np.float64)
            )
            parts = particles_around(init, spread, params.max_particles, rng)
        elif init.ndim == 2 and init.shape[1] == 6 and len(init) >= 1:
            parts = init.copy()
        else:
            raise InvalidCloud(f"initial must be a pose (6,) or particles (M, 6), got {init.shape}")
        if not np.all(np.isfinite(parts)):
            raise InvalidCloud("initial pose or particles contain NaN or inf")
        parts[:, 3:] = wrap_angle(parts[:, 3:])
        self._particles = parts
        self._weights = np.full(len(parts), 1.0 / len(parts))
        mean, cov = weighted_mean_pose(parts, self._weights)
        self._mean = mean
        self._cov = cov
        self._velocity = np.zeros(6)  # per second
        self._state = TrackState.TRACKING
        self._last_stamp: float | None = None
        self._history: deque[tuple[float, NDArray[np.float64]]] = deque()
        self._unsupported = 0
        self._viewpoint: NDArray[np.float64] | None = None
        self._wake = 0
        self._support = 0.0
        self._last_good = mean.copy()
        self._detector = ChangeDetector(params.change_voxel)

    # ------------------------------------------------------------------ configuration
    @property
    def params(self) -> TrackerParams:
        """Current parameters."""
        return self._params

    @property
    def state(self) -> TrackState:
        """Current state."""
        return self._state

    @property
    def reference_points(self) -> int:
        """Number of reference points after voxel downsampling."""
        return len(self._ref)

    def set_params(self, params: TrackerParams) -> None:
        """Change parameters at run time (e.g. from the scheduler); takes effect on the next update."""
        old = self._params
        self._params = params
        if params.d_voxel != old.d_voxel or params.min_reference_points != old.min_reference_points:
            self._set_reference_cloud()
        if params.change_voxel != old.change_voxel:
            self._detector = ChangeDetector(params.change_voxel)
            if self._state is TrackState.STABLE:
                self._state = TrackState.TRACKING
        if params.threads != old.threads:
            self.close()

    def close(self) -> None:
        """Release the worker threads (the tracker remains usable; they restart on demand)."""
        if self._pool is not None:
            self._pool.shutdown(wait=True)
            self._pool = None

    def _set_reference_cloud(self) -> None:
        p = self._params
        pts, col = voxel_downsample(self._reference.points, self._reference.colours, p.d_voxel)
        if len(pts) < p.min_reference_points:
            raise TinyReference(
                f"reference {self._reference.name!r} has {len(pts)} points after d_voxel="
                f"{p.d_voxel} m downsampling, needs >= {p.min_reference_points}"
            )
        self._ref = pts.astype(np.float32)
        self._ref_normals: NDArray[np.float32] | None = None
        if self._reference.normals is not None:
            _, nrm = voxel_downsample(self._reference.points, self._reference.normals.astype(np.float32), p.d_voxel)
            length = np.linalg.norm(nrm, axis=1, keepdims=True)
            # cells holding opposite faces average to ~0: such points are always matched
            self._ref_normals = np.where(length > 0.3, nrm / np.maximum(length, 1e-9), 0.0).astype(np.float32)
            self._ref_nr = np.where(length[:, 0] > 0.3, np.einsum("ij,ij->i", self._ref_normals, self._ref), -1.0).astype(np.float32)
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        self._ref_centre, self._ref_half = (lo + hi) / 2.0, (hi - lo) / 2.0
        self._ref_hsv = hsv_cone(col)

    # ------------------------------------------------------------------ the step
    def update(
        self,
        xyz: NDArray[np.floating],
        rgb: NDArray,
        stamp: float,
        frame: str | None = None,
        viewpoint: NDArray[np.floating] | None = None,
    ) -> TrackEstimate:
        """Track the object in one cloud (N, 3) [m] with colours (N, 3) taken at stamp [s].

        viewpoint: the sensor origin (3,) [m] in the tracker's frame; with a reference that has
        normals, reference points facing away from it are left out of the matching.

        Raises InvalidCloud (shape/dtype), FrameMismatch (frame given and not the tracker's) or
        StampError (NaN or not increasing). NaN/inf points are dropped; an empty cloud is an
        unsupported frame (Lost after `lost_frames` of them).
        """
        t0 = self._clock()
        xyz, col = self._validate(xyz, rgb, stamp, frame)
        self._viewpoint = None
        if viewpoint is not None:
            vp = np.asarray(viewpoint, dtype=np.float64)
            if vp.shape != (3,) or not np.all(np.isfinite(vp)):
                raise InvalidCloud(f"viewpoint must be a finite (3,) position, got {vp.shape}")
            self._viewpoint = vp
        p = self._params
        dt = 0.0 if self._last_stamp is None else stamp - self._last_stamp
        self._last_stamp = stamp

        if self._state is TrackState.STABLE:
            if len(xyz) == 0:
                self._count_support(0.0)
                if self._unsupported >= p.lost_frames:
                    self._state = TrackState.LOST
                return self._estimate(stamp, 0, t0)
            if not self._woken(xyz):
                self._unsupported = 0  # points are back and nothing changed near the object
                self._history.clear()
                self._history.append((stamp, self._mean.copy()))
                return self._estimate(stamp, 0, t0)
            self._state = TrackState.TRACKING
            self._velocity[:] = 0.0
            self._history.clear()
            self._wake = p.wake_frames

        n = self._step(xyz, col, dt)
        self._advance_state(xyz, stamp)
        return self._estimate(stamp, n, t0)

    def _validate(
        self, xyz: NDArray, rgb: NDArray, stamp: float, frame: str | None
    ) -> tuple[NDArray[np.float32], NDArray[np.float32]]:
        if frame is not None and frame != self.frame:
            raise FrameMismatch(f"cloud is in frame {frame!r}, tracker tracks in {self.frame!r}")
        if not np.isfinite(stamp):
            raise StampError(f"cloud stamp must be finite, got {stamp}")
        if self._last_stamp is not None and stamp <= self._last_stamp:
            raise StampError(f"cloud stamp {stamp} is not after the previous one {self._last_stamp}")
        pts = np.asarray(xyz)
        if pts.ndim != 2 or pts.shape[1] != 3 or not np.issubdtype(pts.dtype, np.floating):
            raise InvalidCloud(f"cloud points must be a float (N, 3) array, got {pts.dtype} {pts.shape}")
        col = as_unit_rgb(rgb, len(pts), "cloud colours")
        keep = np.all(np.isfinite(pts), axis=1)
        if not keep.all():
            pts, col = pts[keep], col[keep]
        return pts.astype(np.float32, copy=False), col

    def _woken(self, xyz: NDArray[np.float32]) -> bool:
        """Changed points within thr_dist of the object position (eq. 6.2-6.3)."""
        p = self._params
        near = self._near_object(xyz)
        changed = self._detector.changed(near)
        return int(changed.sum()) >= p.change_min_points

    def _near_object(self, xyz: NDArray[np.float32]) -> NDArray[np.float32]:
        c = self._mean[:3].astype(np.float32)
        r = np.float32(self._params.thr_dist)
        box = np.all(np.abs(xyz - c) <= r, axis=1)
        sub = xyz[box]
        d = sub - c
        return sub[np.einsum("ij,ij->i", d, d) <= r * r]

    def _step(self, xyz: NDArray[np.float32], col: NDArray[np.float32], dt: float) -> int:
        p = self._params
        rng = self._rng
        if self._state is TrackState.LOST:  # search where it was lost, afresh each frame
            sigma = np.r_[np.full(3, p.lost_search_m), np.full(3, p.noise_angle * p.lost_noise_scale)]
            cand = particles_around(self._last_good, sigma, p.max_particles, rng)
        else:  # resample (i.i.d. order, so any prefix is a valid sample) and predict, eq. 5.19-5.20
            idx = rng.permutation(resample(self._weights, p.max_particles, rng))
            scale = 1.0
            if self._wake > 0:
                scale = p.wake_noise_scale
                self._wake -= 1
            sigma = np.r_[np.full(3, p.noise_position), np.full(3, p.noise_angle)] * scale
            cand = predict(self._particles[idx], self._velocity * dt, p.static_ratio, sigma, rng)
        if p.kld:
            bins = np.r_[np.full(3, p.kld_bin_position), np.full(3, p.kld_bin_angle)]
            n = kld_count(cand, bins, p.kld_epsilon, p.kld_delta, p.min_particles)
            cand = cand[:n]
        n = len(cand)
        rot = euler_to_matrix(cand[:, 3:])
        lo, hi = self._roi_box(cand, rot)
        inside = np.all((xyz >= lo) & (xyz <= hi), axis=1)
        roi, roi_hsv = xyz[inside], hsv_cone(col[inside])
        index = self._index(roi, lo, hi)
        like, _ = self._likelihoods(cand, rot, index, roi_hsv)
        w = relative_normalise(like, p.gamma)
        mean, cov = weighted_mean_pose(cand, w)
        self._particles, self._weights = cand, w
        # support at the estimate: share of reference points with a sensor point within thr_e
        _, inl = self._likelihoods(mean[None, :], euler_to_matrix(mean[None, 3:]), index, roi_hsv)
        self._count_support(float(inl[0]) / len(self._ref))
        if dt > 0.0:
            diff = mean - self._mean
            diff[3:] = wrap_angle(diff[3:])
            self._velocity = diff / dt
        self._mean, self._cov = mean, cov
        return n

    def _roi_box(self, states: NDArray[np.float64], rot: NDArray[np.float64]) -> tuple[NDArray, NDArray]:
        """Bounding box of all hypothesis clouds (5.6.5), via each hypothesis' rotated reference box.

        The box of a rotated axis-aligned box is exact for the box, so this contains the union of
        the hypothesis clouds (slightly larger than their point bounding box) plus roi_margin.
        """
        centre = rot @ self._ref_centre + states[:, :3]
        half = np.abs(rot) @ self._ref_half
        m = self._params.roi_margin
        return (centre - half).min(axis=0) - m, (centre + half).max(axis=0) + m

    def _index(self, roi: NDArray[np.float32], lo: NDArray, hi: NDArray) -> NearestIndex:
        p = self._params
        if len(roi) == 0:
            return EmptyNearest()
        if p.nn_method == "kdtree":
            return KDTreeNearest(roi, workers=p.threads, upper=p.thr_e)
        return VoxelNearest(roi, lo, hi, p.nn_cell, p.max_nn_cells)

    def _likelihoods(
        self,
        states: NDArray[np.float64],
        rot: NDArray[np.float64],
        index: NearestIndex,
        roi_hsv: NDArray[np.float32],
    ) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
        """L_i of eq. 5.28 and inlier counts for every state, split over reference rows in threads.

        Hypothesis coordinates are computed per axis as (N_chunk, M) matrices by one matrix
        product each, so every later step is a contiguous float32 array operation.
        """
        p = self._params
        m = len(states)
        rr = rot.astype(np.float32)
        tt = states[:, :3].astype(np.float32)
        thr2 = np.float32(p.thr_e * p.thr_e)
        alpha, beta = np.float32(p.alpha), np.float32(p.beta)
        use_colour = beta > 0.0 and len(roi_hsv) > 0
        roi_c = [np.ascontiguousarray(roi_hsv[:, c]) for c in range(3)] if use_colour else []
        cull = self._viewpoint is not None and self._ref_normals is not None
        if cull:
            # viewpoint in each hypothesis' object frame: R^T (v - t), (M, 3)
            vo = np.einsum("mji,mj->mi", rot, self._viewpoint - states[:, :3]).astype(np.float32)

        def chunk(lo: int, hi: int) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
            ref = self._ref[lo:hi]
            coords = []
            for a in range(3):
                c = np.multiply.outer(ref[:, 0], rr[:, a, 0])
                c += np.multiply.outer(ref[:, 1], rr[:, a, 1])
                c += np.multiply.outer(ref[:, 2], rr[:, a, 2])
                c += tt[:, a]
                coords.append(c)
            d2, nn = index.query_soa(*coords)
            inl = d2 <= thr2
            if cull:
                nrm = self._ref_normals[lo:hi]
                facing = np.multiply.outer(nrm[:, 0], vo[:, 0])
                facing += np.multiply.outer(nrm[:, 1], vo[:, 1])
                facing += np.multiply.outer(nrm[:, 2], vo[:, 2])
                inl &= facing > self._ref_nr[lo:hi, None]
            den = d2 * alpha
            den += np.float32(1.0)
            if use_colour:
                nn0 = np.maximum(nn, 0)
                dc = None
                for ch in range(3):
                    diff = roi_c[ch][nn0]
                    diff -= self._ref_hsv[lo:hi, ch, None]
                    diff *= diff
                    dc = diff if dc is None else dc + diff
                dc *= beta
                dc += np.float32(1.0)
                den *= dc
            lj = np.divide(inl, den, dtype=np.float32)
            return lj.sum(axis=0, dtype=np.float64), inl.sum(axis=0)

        k = len(self._ref)
        nthreads = min(p.threads, max(k // 16, 1))
        if nthreads <= 1 or m < 8 or p.nn_method == "kdtree":
            return chunk(0, k)
        if self._pool is None:
            self._pool = ThreadPoolExecutor(max_workers=p.threads, thread_name_prefix="tracker")
        edges = np.linspace(0, k, nthreads + 1).astype(int)
        futs = [self._pool.submit(chunk, int(a), int(b)) for a, b in zip(edges[:-1], edges[1:], strict=True)]
        parts = [f.result() for f in futs]
        return sum(q[0] for q in parts), sum(q[1] for q in parts)

    # ------------------------------------------------------------------ states
    def _count_support(self, support: float) -> None:
        self._support = support
        if support < self._params.min_support:
            self._unsupported += 1
        else:
            self._unsupported = 0

    def _advance_state(self, xyz: NDArray[np.float32], stamp: float) -> None:
        p = self._params
        if self._unsupported >= p.lost_frames:
            self._state = TrackState.LOST
            self._history.clear()
            return
        if self._state is TrackState.LOST:
            if self._unsupported > 0:
                return
            self._state = TrackState.TRACKING
        self._last_good = self._mean.copy()
        self._history.append((stamp, self._mean.copy()))
        while len(self._history) > p.stable_frames + 1:
            self._history.popleft()
        if not p.change_detection or len(self._history) <= p.stable_frames:
            return
        (t_a, x_a), (t_b, x_b) = self._history[0], self._history[-1]
        d = x_b - x_a
        d[3:] = wrap_angle(d[3:])
        span = t_b - t_a
        speed = float(np.linalg.norm(d[:3])) / span
        omega = float(np.linalg.norm(d[3:])) / span
        if speed < p.thr_vel and omega < p.thr_omega and self._unsupported == 0:
            self._state = TrackState.STABLE
            self._velocity[:] = 0.0
            # the object was still over the window: hold the mean of its estimates, not the last
            poses = np.array([x for _, x in self._history])
            diff = poses - self._mean
            diff[:, 3:] = wrap_angle(diff[:, 3:])
            held = self._mean + diff.mean(axis=0)
            held[3:] = wrap_angle(held[3:])
            self._mean = held
            self._last_good = held.copy()
            self._detector.set_reference(self._near_object(xyz))

    def _estimate(self, stamp: float, n: int, t0: float) -> TrackEstimate:
        lost = self._state is TrackState.LOST
        return TrackEstimate(
            stamp=stamp,
            pose=self._last_good.copy() if lost else self._mean.copy(),
            covariance=_LOST_COV.copy() if lost else self._cov.copy(),
            state=self._state,
            particles=n,
            compute_time=self._clock() - t0,
            support=self._support,
            frame=self.frame,
        )
