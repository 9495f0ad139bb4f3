"""Errors of the heightmap package: every one derives from HeightmapError (a DomainError)."""

from __future__ import annotations

from domain.errors import DomainError, InvalidValue


class HeightmapError(DomainError):
    """Root of all errors raised by `domain.heightmap`."""


class InvalidHeightmapValue(HeightmapError, InvalidValue):
    """A grid, kernel, transform or cloud given to the heightmap is malformed; the message names it."""
