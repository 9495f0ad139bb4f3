"""Track states and estimates: the weighted-mean pose with covariance (eq. 5.18) and TrackEstimate."""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from domain.tracking.rotation import pose_to_matrix, wrap_angle


class TrackState(enum.Enum):
    """Tracking runs the filter; Stable repeats the last estimate (6.5.2); Lost has no support."""

    TRACKING = "tracking"
    STABLE = "stable"
    LOST = "lost"


@dataclass(frozen=True)
class TrackEstimate:
    """One tracker output per cloud.

    Attributes:
        stamp: time of the cloud [s].
        pose: (x, y, z [m], roll, pitch, yaw [rad]) of the object frame in the cloud frame;
            when Lost, the last confident pose (flagged by state and covariance).
        covariance: 6x6 covariance of pose [m^2, m rad, rad^2]; +inf on the diagonal when Lost.
        state: tracking, stable or lost.
        particles: particles weighed for this cloud (0 when Stable).
        compute_time: wall time spent in this update [s] (measured by the caller's clock).
        support: fraction of reference points with a sensor point within thr_e at the pose.
        frame: frame of the cloud and of the pose.
    """

    stamp: float
    pose: NDArray[np.float64]
    covariance: NDArray[np.float64]
    state: TrackState
    particles: int
    compute_time: float
    support: float
    frame: str

    @property
    def confident(self) -> bool:
        """True unless the track is lost."""
        return self.state is not TrackState.LOST

    @property
    def matrix(self) -> NDArray[np.float64]:
        """The pose as a homogeneous 4x4 transform."""
        return pose_to_matrix(self.pose)


def weighted_mean_pose(
    particles: NDArray[np.floating], weights: NDArray[np.floating]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Weighted mean (eq. 5.18) and covariance of particles (M, 6), angles averaged around the best.

    Angle differences are wrapped relative to the highest-weight particle before averaging, so
    particles on both sides of +-pi average correctly.
    """
    w = np.asarray(weights, dtype=np.float64)
    w = w / w.sum()
    ref = particles[int(np.argmax(w))]
    diff = np.asarray(particles, dtype=np.float64) - ref
    diff[:, 3:] = wrap_angle(diff[:, 3:])
    mean_diff = w @ diff
    mean = ref + mean_diff
    mean[3:] = wrap_angle(mean[3:])
    centred = diff - mean_diff
    cov = (centred * w[:, None]).T @ centred
    return mean, cov
