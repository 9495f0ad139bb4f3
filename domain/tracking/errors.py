"""Errors of the point-cloud tracker: one root (TrackingError) under domain.errors.DomainError."""

from __future__ import annotations

from domain.errors import DomainError, InvalidValue


class TrackingError(DomainError):
    """Root of every error raised by `domain.tracking`."""


class InvalidTrackerParams(TrackingError, InvalidValue):
    """A tracker parameter is out of range; the message names the parameter and the bound."""


class InvalidCloud(TrackingError, InvalidValue):
    """A point cloud has the wrong shape, dtype or length, or colours do not match its points."""


class TinyReference(TrackingError, InvalidValue):
    """The reference model has fewer points than the tracker needs (after downsampling)."""


class FrameMismatch(TrackingError, InvalidValue):
    """A cloud was given in another frame than the one the tracker tracks in."""


class StampError(TrackingError, InvalidValue):
    """A cloud's stamp is NaN or not later than the previous cloud's stamp."""


class SegmentationError(TrackingError):
    """Plane segmentation or clustering found nothing usable (no plane, no cluster)."""
