"""The exception root of the IK package; bad input raises IkInputError naming what was wrong."""

from __future__ import annotations

from domain.errors import DomainError, InvalidValue


class IkError(DomainError):
    """Root of all errors raised by `domain.ik`."""


class IkInputError(IkError, InvalidValue):
    """A parameter, target or configuration given to the IK is malformed (NaN, wrong shape, out of range)."""
