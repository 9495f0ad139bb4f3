"""6-DoF point-cloud tracking (thesis ch. 5, 6.5.2): particle filter, KLD sampling, change detection."""

from domain.tracking.errors import (
    FrameMismatch,
    InvalidCloud,
    InvalidTrackerParams,
    SegmentationError,
    StampError,
    TinyReference,
    TrackingError,
)
from domain.tracking.estimate import TrackEstimate, TrackState
from domain.tracking.params import TrackerParams
from domain.tracking.reference import ReferenceModel, reference_from_cloud, reference_from_shapes
from domain.tracking.tracker import ObjectTracker

__all__ = [
    "FrameMismatch",
    "InvalidCloud",
    "InvalidTrackerParams",
    "ObjectTracker",
    "ReferenceModel",
    "SegmentationError",
    "StampError",
    "TinyReference",
    "TrackEstimate",
    "TrackState",
    "TrackerParams",
    "TrackingError",
    "reference_from_cloud",
    "reference_from_shapes",
]
