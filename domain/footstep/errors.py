"""Errors of the footstep planner: every one derives from FootstepError (a DomainError)."""

from __future__ import annotations

from domain.errors import DomainError, InvalidValue


class FootstepError(DomainError):
    """Root of all errors raised by `domain.footstep`."""


class InvalidParameter(FootstepError, InvalidValue):
    """A planner parameter is out of range (negative step, zero quantisation, ...); the message names it."""


class InvalidRequest(FootstepError, InvalidValue):
    """A plan request is malformed (NaN pose, wrong side, ...); the message names the field."""


class InvalidCloud(FootstepError, InvalidValue):
    """A point cloud has the wrong shape, or no finite point at all."""
