"""The exception root of the bus: every error raised by `bus` derives from BusError."""

from __future__ import annotations


class BusError(Exception):
    """Root of all errors raised by the bus."""


class CodecError(BusError, ValueError):
    """Bytes that are not a valid hyoka message: malformed msgpack, unknown type tag, missing or
    unexpected field, or a field value the message rejects. The message says which."""


class KeyExprError(BusError, ValueError):
    """A key or key expression that does not follow hyoka/<robot>/<area>/<topic>."""


class RequestError(BusError):
    """A request/reply exchange that did not produce a result."""


class RequestTimeout(RequestError, TimeoutError):
    """No reply arrived within the timeout."""


class ServiceUnavailable(RequestTimeout):
    """No service answered at all: none is running on that key (reported within the timeout)."""


class ServiceError(RequestError):
    """The service answered with an ErrorReply (code and message from the service)."""

    def __init__(self, code: str, message: str, service: str = "") -> None:
        super().__init__(f"{service or 'service'} replied {code}: {message}")
        self.code = code
        self.message = message
        self.service = service
