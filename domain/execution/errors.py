"""The exception root of the executor's pure decisions."""

from __future__ import annotations

from domain.errors import DomainError, InvalidValue


class ExecutionError(DomainError):
    """Root of the errors raised by `domain.execution`."""


class UnknownAction(ExecutionError, InvalidValue):
    """A symbolic action the executor cannot carry out (unknown name, wrong arity, unknown arm or
    object); the message names what was wrong."""
