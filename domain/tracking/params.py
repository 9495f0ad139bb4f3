"""TrackerParams: every knob of the particle-filter tracker, validated at construction."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

from domain.tracking.errors import InvalidTrackerParams

NN_METHODS = ("voxel", "kdtree")


@dataclass(frozen=True)
class TrackerParams:
    """Parameters of `ObjectTracker`; bad values raise InvalidTrackerParams naming the field.

    Quality-time knobs the scheduler sets: max_particles, d_voxel, threads.

    Attributes:
        max_particles: KLD-sampling maximum M_max (also the fixed count when kld is False).
        min_particles: lower bound on the particle count drawn by KLD-sampling.
        kld: adapt the particle count by KLD-sampling (eq. 5.35-5.36); else always max_particles.
        kld_epsilon: KLD error bound epsilon (eq. 5.35).
        kld_delta: KLD confidence delta; z_{1-delta} is the upper quantile (eq. 5.36).
        kld_bin_position: histogram bin size along x, y, z [m].
        kld_bin_angle: histogram bin size along roll, pitch, yaw [rad].
        d_voxel: voxel size of the reference downsampling (5.6.3) [m]; 0 keeps every point.
        threads: worker threads for the weight computation (1 = inline).
        nn_method: "voxel" (grid + distance transform, approximate) or "kdtree" (scipy cKDTree).
        nn_cell: cell size of the voxel nearest-neighbour grid [m].
        max_nn_cells: cap on grid cells; the cell grows when the region of interest is larger.
        alpha: weight of the squared distance in l_euc (eq. 5.26) [1/m^2].
        beta: weight of the squared HSV distance in l_color (eq. 5.27).
        thr_e: outlier distance of a point pair (5.5) [m].
        gamma: relative-normalisation sharpness (eq. 5.33).
        static_ratio: share of particles moved by the static model (eq. 5.19); rest constant velocity.
        noise_position: standard deviation of the per-frame position noise [m].
        noise_angle: standard deviation of the per-frame angle noise [rad].
        roi_margin: margin added to the hypotheses' bounding box (5.6.5) [m].
        thr_vel: speed below which the object counts as still (eq. 6.1) [m/s].
        thr_omega: angular speed below which the object counts as still [rad/s].
        stable_frames: consecutive still frames before Tracking -> Stable.
        thr_dist: changed points within this distance of the object position wake it (6.2) [m].
        change_voxel: voxel size of the change detector [m].
        change_min_points: changed points within thr_dist needed to leave Stable.
        change_detection: allow the Stable state at all.
        wake_frames: frames after leaving Stable that use wake_noise_scale on the motion noise.
        wake_noise_scale: factor on the motion noise just after waking (the object moved unseen).
        min_support: fraction of reference points with a sensor point within thr_e at the estimate
            below which a frame counts as unsupported.
        lost_frames: consecutive unsupported frames before the track is Lost.
        lost_noise_scale: factor on the angle noise while Lost (to search wider).
        lost_search_m: while Lost, the particles are drawn anew each frame around the last
            confident pose with this spread [m] (they do not random-walk: a bottle's track, lost
            while the bottle was out of the camera's view, wandered 50 cm to a table leg).
        min_reference_points: fewest reference points (after downsampling) accepted.
    """

    max_particles: int = 500
    min_particles: int = 200
    kld: bool = True
    kld_epsilon: float = 0.15
    kld_delta: float = 0.01
    kld_bin_position: float = 0.02
    kld_bin_angle: float = 0.2
    d_voxel: float = 0.01
    threads: int = 1
    nn_method: str = "voxel"
    nn_cell: float = 0.004
    max_nn_cells: int = 400_000
    alpha: float = 4.0e4
    beta: float = 30.0
    thr_e: float = 0.01
    gamma: float = 15.0
    static_ratio: float = 0.75
    noise_position: float = 0.004
    noise_angle: float = 0.02
    roi_margin: float = 0.02
    thr_vel: float = 0.02
    thr_omega: float = 0.1
    stable_frames: int = 8
    thr_dist: float = 0.15
    change_voxel: float = 0.006
    change_min_points: int = 8
    change_detection: bool = True
    wake_frames: int = 2
    wake_noise_scale: float = 3.0
    min_support: float = 0.15
    lost_frames: int = 5
    lost_noise_scale: float = 3.0
    lost_search_m: float = 0.03
    min_reference_points: int = 10

    def __post_init__(self) -> None:
        for f in fields(self):
            v = getattr(self, f.name)
            if isinstance(v, float) and not math.isfinite(v):
                raise InvalidTrackerParams(f"{f.name} must be finite, got {v}")
        _int_at_least(self, "max_particles", 2)
        _int_at_least(self, "min_particles", 1)
        if self.min_particles > self.max_particles:
            raise InvalidTrackerParams(
                f"min_particles ({self.min_particles}) exceeds max_particles ({self.max_particles})"
            )
        _int_at_least(self, "threads", 1)
        _int_at_least(self, "stable_frames", 1)
        _int_at_least(self, "lost_frames", 1)
        _int_at_least(self, "change_min_points", 1)
        _int_at_least(self, "wake_frames", 0)
        _int_at_least(self, "min_reference_points", 3)
        _int_at_least(self, "max_nn_cells", 1000)
        for name in (
            "kld_epsilon", "kld_bin_position", "kld_bin_angle", "nn_cell", "alpha", "thr_e",
            "gamma", "thr_vel", "thr_omega", "thr_dist", "change_voxel", "lost_noise_scale",
            "wake_noise_scale",
        ):
            if getattr(self, name) <= 0.0:
                raise InvalidTrackerParams(f"{name} must be > 0, got {getattr(self, name)}")
        for name in ("d_voxel", "beta", "noise_position", "noise_angle", "roi_margin", "lost_search_m"):
            if getattr(self, name) < 0.0:
                raise InvalidTrackerParams(f"{name} must be >= 0, got {getattr(self, name)}")
        if not 0.0 < self.kld_delta < 1.0:
            raise InvalidTrackerParams(f"kld_delta must be in (0, 1), got {self.kld_delta}")
        if not 0.0 <= self.static_ratio <= 1.0:
            raise InvalidTrackerParams(f"static_ratio must be in [0, 1], got {self.static_ratio}")
        if not 0.0 <= self.min_support <= 1.0:
            raise InvalidTrackerParams(f"min_support must be in [0, 1], got {self.min_support}")
        if self.d_voxel > 0.2:
            raise InvalidTrackerParams(f"d_voxel must be <= 0.2 m, got {self.d_voxel}")
        if self.nn_method not in NN_METHODS:
            raise InvalidTrackerParams(f"nn_method must be one of {NN_METHODS}, got {self.nn_method!r}")

    def with_changes(self, **changes: object) -> TrackerParams:
        """A validated copy with some fields changed (e.g. by the scheduler at run time)."""
        unknown = set(changes) - {f.name for f in fields(self)}
        if unknown:
            raise InvalidTrackerParams(f"unknown tracker parameter(s): {sorted(unknown)}")
        return replace(self, **changes)  # type: ignore[arg-type]


def _int_at_least(p: TrackerParams, name: str, low: int) -> None:
    v = getattr(p, name)
    if isinstance(v, bool) or not isinstance(v, int) or v < low:
        raise InvalidTrackerParams(f"{name} must be an integer >= {low}, got {v!r}")
