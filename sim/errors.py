"""The exception root of the simulator: every error raised by `sim` derives from SimError."""

from __future__ import annotations


class SimError(Exception):
    """Root of all errors raised by the simulator and the robot's low-level control."""


class UnknownName(SimError, KeyError):
    """A scene, object, joint, sensor or limb name that the simulation does not have."""

    def __str__(self) -> str:  # KeyError quotes its argument; keep the message readable
        return str(self.args[0]) if self.args else "unknown name"


class BadCommand(SimError, ValueError):
    """A command the robot interface rejects (NaN, out of limits, non-increasing times...)."""
