"""The exception root of deploy/: every error raised by the supervisor and the CLI derives from DeployError."""

from __future__ import annotations


class DeployError(Exception):
    """Root of errors raised by the supervisor, the system description and the CLI."""


class SystemFileError(DeployError):
    """A system description that cannot be used; the message names the file and the field."""
