"""The exception root of the stance package (stand location and grasps)."""

from __future__ import annotations

from domain.errors import DomainError, InvalidValue


class StanceError(DomainError):
    """Root of the errors raised by `domain.stance`."""


class StanceInputError(StanceError, InvalidValue):
    """An object description or search setting is malformed; the message names it."""
