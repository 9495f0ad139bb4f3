"""The exception root of the motion-quality package."""

from __future__ import annotations

from domain.errors import DomainError, InvalidValue


class MotionQualityError(DomainError):
    """Root of all errors raised by `domain.motion_quality`."""


class MotionQualityInputError(MotionQualityError, InvalidValue):
    """A trajectory, speed or table given to motion quality is malformed; the message names it."""
