"""The exception root of the pure core: every error raised by `domain` derives from DomainError."""

from __future__ import annotations


class DomainError(Exception):
    """Root of all errors raised by the pure core."""


class InvalidValue(DomainError, ValueError):
    """A value given to the core is out of range, NaN, or of the wrong shape; the message names it."""
