"""The reply a service sends instead of a result when it cannot serve a request."""

from __future__ import annotations

from dataclasses import dataclass

from domain.messages.base import message
from domain.messages.stamp import Stamp

ERROR_CODES = ("bad_request", "malformed", "unavailable", "timeout", "internal", "infeasible")


@message("ErrorReply")
@dataclass(frozen=True)
class ErrorReply:
    """Why a request failed: a code from ERROR_CODES and a message naming what was wrong."""

    stamp: Stamp
    code: str
    message: str
    service: str = ""
