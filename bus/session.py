"""The bus as an actor sees it: one Zenoh session bridged into asyncio.

`Bus` is an async context manager around a zenoh.Session that publishes and receives hyoka
messages on keys of one robot, serves and sends requests (queryables with timeouts and error
replies), and declares/watches liveliness tokens. All Zenoh callbacks go through `bus.inbox.Inbox`.
"""

from __future__ import annotations

import asyncio
import contextlib
import time
from collections.abc import AsyncIterator, Awaitable, Callable
from dataclasses import dataclass
from typing import Any

import zenoh

from bus import codec
from bus.config import BusConfig
from bus.errors import BusError, CodecError, RequestTimeout, ServiceError, ServiceUnavailable
from bus.inbox import Inbox, InboxClosed
from bus.keys import Keys
from bus.waiting import at_most
from domain.messages import ErrorReply, Stamp

RequestHandler = Callable[[Any], Awaitable[Any]]


def wall_stamp(robot_time_s: float | None = None) -> Stamp:
    """A stamp at the current wall time; the robot clock defaults to the wall clock."""
    now = time.time()
    return Stamp(robot_time_s=now if robot_time_s is None else robot_time_s, wall_time_s=now)


@dataclass(frozen=True)
class Received:
    """One sample taken from a subscription: its key and raw payload, decoded on demand."""

    key: str
    payload: bytes

    def decode(self, expected: type | None = None) -> Any:
        """The message in the payload; raises CodecError when malformed or of the wrong type."""
        return codec.decode(self.payload, expected)


class Subscription:
    """Samples on a key expression, delivered to the loop through an inbox (latest-only or FIFO)."""

    def __init__(self, inbox: Inbox[Received], undeclare: Callable[[], None], expr: str) -> None:
        self.inbox = inbox
        self.expr = expr
        self._undeclare = undeclare

    async def get(self) -> Received:
        """The next sample; raises InboxClosed after `close`."""
        return await self.inbox.get()

    def __aiter__(self) -> AsyncIterator[Received]:
        return self._iterate()

    async def _iterate(self) -> AsyncIterator[Received]:
        while True:
            try:
                yield await self.inbox.get()
            except InboxClosed:
                return

    def close(self) -> None:
        """Undeclare the Zenoh subscriber and end iteration."""
        self._undeclare()
        self.inbox.close()


class Publisher:
    """A declared Zenoh publisher for one key that encodes messages."""

    def __init__(self, publisher: zenoh.Publisher, key: str) -> None:
        self._publisher = publisher
        self.key = key
        self.published = 0

    def put(self, msg: Any) -> None:
        """Encode and publish (non-blocking for best-effort keys)."""
        self._publisher.put(codec.encode(msg))
        self.published += 1

    def put_bytes(self, payload: bytes) -> None:
        """Publish already-encoded bytes (tests of malformed input, bridges)."""
        self._publisher.put(payload)
        self.published += 1

    def close(self) -> None:
        """Undeclare the publisher."""
        self._publisher.undeclare()


class Bus:
    """One Zenoh session for one robot's keys, bridged into the running asyncio loop."""

    def __init__(self, config: BusConfig, zenoh_config_file: str | None = None) -> None:
        self.config = config
        self.zenoh_config_file = zenoh_config_file
        self.keys = Keys(config.robot)
        self._session: zenoh.Session | None = None
        self._loop: asyncio.AbstractEventLoop | None = None
        self._closables: list[Callable[[], None]] = []
        self._tasks: set[asyncio.Task[None]] = set()

    # -- lifecycle -------------------------------------------------------------------------------
    async def __aenter__(self) -> Bus:
        await self.open()
        return self

    async def __aexit__(self, *exc: object) -> None:
        await self.close()

    async def open(self) -> None:
        """Open the Zenoh session (in a worker thread: it may take a few ms to connect)."""
        self._loop = asyncio.get_running_loop()
        try:
            if self.zenoh_config_file:
                zconfig = zenoh.Config.from_file(self.zenoh_config_file)
            else:
                zconfig = self.config.to_zenoh()
            self._session = await asyncio.to_thread(zenoh.open, zconfig)
        except (zenoh.ZError, OSError, ValueError) as exc:
            where = self.zenoh_config_file or self.config
            raise BusError(f"cannot open zenoh session ({where}): {exc}") from exc

    async def close(self) -> None:
        """Cancel serving tasks, undeclare everything, close the session."""
        for task in list(self._tasks):
            task.cancel()
        for task in list(self._tasks):
            with contextlib.suppress(asyncio.CancelledError, Exception):
                await task
        for close in reversed(self._closables):
            with contextlib.suppress(Exception):
                close()
        self._closables.clear()
        if self._session is not None:
            session, self._session = self._session, None
            await asyncio.to_thread(session.close)

    @property
    def session(self) -> zenoh.Session:
        """The open zenoh.Session; raises BusError when the bus is not open."""
        if self._session is None:
            raise BusError("the bus is not open")
        return self._session

    @property
    def loop(self) -> asyncio.AbstractEventLoop:
        if self._loop is None:
            raise BusError("the bus is not open")
        return self._loop

    def zid(self) -> str:
        """This session's Zenoh id."""
        return str(self.session.zid())

    # -- publish / subscribe ---------------------------------------------------------------------
    def publisher(self, topic: str, reliable: bool = True, drop_when_congested: bool = False) -> Publisher:
        """Declare a publisher on a relative topic. High-rate streams pass drop_when_congested=True."""
        key = self.keys.key(topic)
        publisher = self.session.declare_publisher(
            key,
            congestion_control=zenoh.CongestionControl.DROP if drop_when_congested else zenoh.CongestionControl.BLOCK,
            reliability=zenoh.Reliability.RELIABLE if reliable else zenoh.Reliability.BEST_EFFORT,
        )
        wrapped = Publisher(publisher, key)
        self._closables.append(wrapped.close)
        return wrapped

    def put(self, topic: str, msg: Any) -> None:
        """Publish one message without declaring a publisher (occasional messages)."""
        self.session.put(self.keys.key(topic), codec.encode(msg))

    def subscribe(self, topic: str, latest_only: bool = False, capacity: int = 64) -> Subscription:
        """Subscribe to a relative (or absolute "hyoka/...") key expression."""
        expr = self.keys.expr(topic)
        inbox: Inbox[Received] = Inbox(self.loop, capacity=capacity, latest_only=latest_only)

        def on_sample(sample: zenoh.Sample) -> None:
            inbox.push(Received(str(sample.key_expr), sample.payload.to_bytes()))

        subscriber = self.session.declare_subscriber(expr, _direct(on_sample))
        sub = Subscription(inbox, subscriber.undeclare, expr)
        self._closables.append(lambda: _quiet(subscriber.undeclare))
        return sub

    # -- request / reply -------------------------------------------------------------------------
    def serve(self, topic: str, handler: RequestHandler, on_bad_request: Callable[[str], None] | None = None) -> None:
        """Serve requests on a relative key: decode, await `handler(request)`, reply its message.

        A request that cannot be decoded gets an ErrorReply("malformed"); a handler that raises
        gets ErrorReply("internal"); a handler may also return an ErrorReply itself. The
        handler runs on the loop; queries are answered one at a time in arrival order.
        """
        key = self.keys.key(topic)
        inbox: Inbox[zenoh.Query] = Inbox(self.loop, capacity=256)
        queryable = self.session.declare_queryable(key, _direct(inbox.push))
        self._closables.append(lambda: _quiet(queryable.undeclare))
        self._closables.append(inbox.close)

        async def answer_all() -> None:
            while True:
                try:
                    query = await inbox.get()
                except InboxClosed:
                    return
                await self._answer(query, key, handler, on_bad_request)

        self._spawn(answer_all())

    async def _answer(
        self,
        query: zenoh.Query,
        key: str,
        handler: RequestHandler,
        on_bad_request: Callable[[str], None] | None,
    ) -> None:
        try:
            payload = query.payload
            request = codec.decode(payload.to_bytes() if payload is not None else b"")
        except CodecError as exc:
            if on_bad_request:
                on_bad_request(str(exc))
            _reply_error(query, "malformed", str(exc), key)
            return
        try:
            result = await handler(request)
        except asyncio.CancelledError:
            _reply_error(query, "unavailable", "service is shutting down", key)
            raise
        except Exception as exc:  # the handler's bug must not stop the service
            _reply_error(query, "internal", f"{type(exc).__name__}: {exc}", key)
            return
        try:
            if isinstance(result, ErrorReply):
                query.reply_err(codec.encode(result))
            else:
                query.reply(key, codec.encode(result))
        except Exception as exc:
            _reply_error(query, "internal", f"cannot encode reply: {exc}", key)
        finally:
            query.drop()

    async def request(self, topic: str, msg: Any, timeout: float = 2.0, expected: type | None = None) -> Any:
        """Send a request to the service on a relative key and await its reply.

        Raises ServiceUnavailable when no service answers (at once when none is declared, at
        worst after `timeout`), RequestTimeout when the reply does not come in time, and
        ServiceError when the service replies with an ErrorReply.
        """
        key = self.keys.key(topic)
        loop = self.loop
        done: asyncio.Future[list[Any]] = loop.create_future()
        replies: list[Any] = []

        def on_reply(reply: zenoh.Reply) -> None:
            replies.append(reply)

        def on_done() -> None:
            loop.call_soon_threadsafe(lambda: done.done() or done.set_result(replies))

        self.session.get(
            key,
            zenoh.handlers.Callback(on_reply, on_done, indirect=False),
            payload=codec.encode(msg),
            timeout=timeout,
            target=zenoh.QueryTarget.BEST_MATCHING,
        )
        try:
            received = await at_most(done, timeout + 0.5)
        except TimeoutError:
            raise RequestTimeout(f"no reply from {key} within {timeout:.3g} s") from None
        if not received:
            raise ServiceUnavailable(f"no service answered on {key} within {timeout:.3g} s (is it running?)")
        reply = received[0]
        if reply.ok is not None:
            return codec.decode(reply.ok.payload.to_bytes(), expected)
        error_bytes = reply.err.payload.to_bytes()
        try:
            error = codec.decode(error_bytes, ErrorReply)
        except CodecError:
            text = error_bytes.decode("utf-8", "replace")
            if "timeout" in text.lower():
                raise RequestTimeout(f"no reply from {key} within {timeout:.3g} s ({text})") from None
            raise ServiceError("error", text, key) from None
        raise ServiceError(error.code, error.message, error.service or key)

    # -- liveliness --------------------------------------------------------------------------------
    def declare_token(self, topic: str) -> Callable[[], None]:
        """Declare a liveliness token on a relative key; returns its undeclare function."""
        token = self.session.liveliness().declare_token(self.keys.key(topic))
        self._closables.append(lambda: _quiet(token.undeclare))
        return lambda: _quiet(token.undeclare)

    def watch_liveliness(self, topic: str) -> Inbox[tuple[str, bool]]:
        """Tokens appearing (True) and vanishing (False) on a key expression, present ones first."""
        inbox: Inbox[tuple[str, bool]] = Inbox(self.loop, capacity=1024)

        def on_sample(sample: zenoh.Sample) -> None:
            inbox.push((str(sample.key_expr), sample.kind == zenoh.SampleKind.PUT))

        subscriber = self.session.liveliness().declare_subscriber(self.keys.expr(topic), on_sample, history=True)
        self._closables.append(lambda: _quiet(subscriber.undeclare))
        self._closables.append(inbox.close)
        return inbox

    # -- tasks -----------------------------------------------------------------------------------
    def _spawn(self, coro: Awaitable[None]) -> None:
        task = asyncio.ensure_future(coro)
        self._tasks.add(task)
        task.add_done_callback(self._tasks.discard)


def _direct(callback: Callable[[Any], None]) -> zenoh.handlers.Callback:
    """Run a callback on Zenoh's own thread (no extra Python hand-off thread): every hyoka callback
    only pushes into an Inbox, so it never blocks Zenoh."""
    return zenoh.handlers.Callback(callback, indirect=False)


def _reply_error(query: zenoh.Query, code: str, message: str, service: str) -> None:
    try:
        query.reply_err(codec.encode(ErrorReply(stamp=wall_stamp(), code=code, message=message, service=service)))
    except Exception:
        pass
    finally:
        _quiet(query.drop)


def _quiet(fn: Callable[[], object]) -> None:
    with contextlib.suppress(Exception):
        fn()
