"""The actor lifecycle every hyoka process shares: configure, setup, handle, shutdown.

An actor is configured in `__init__` (no I/O), opens the bus and declares its keys in `setup`
(failing fast), then reacts to messages, requests and timers until asked to stop, and undeclares
everything in `shutdown`. Runtime state and helpers live in `_rt_*` names, so subclasses may use any
other names. Every handler runs on the actor's asyncio loop under a guard: a
malformed message is logged and counted, a handler that raises is logged and counted, and
neither stops the actor. Heavy work goes to a worker thread with `run_blocking`. The actor holds
a liveliness token `alive/<name>` and publishes `ActorHealth` on `health/<name>` every second.
"""

from __future__ import annotations

import asyncio
import inspect
import os
import time
from collections import Counter
from collections.abc import Awaitable, Callable, Mapping
from typing import Any, ClassVar, TypeVar

from actors.logging import get_logger
from bus import keys as K
from bus.config import BusConfig
from bus.errors import CodecError
from bus.session import Bus, Publisher, Received, Subscription, wall_stamp
from domain.messages import ActorHealth, ErrorReply, ParamState, ParamUpdate

T = TypeVar("T")
Handler = Callable[[Any], Awaitable[None] | None]

LIFECYCLE = ("configured", "setting_up", "running", "stopping", "stopped", "failed")


class ActorError(Exception):
    """Root of errors raised by the actor runtime and the actors themselves."""


class Actor:
    """Base class of every actor. Subclasses override `setup` (and maybe `shutdown`,
    `on_params`) and declare their handlers there with `subscribe`, `serve` and `every`."""

    DEFAULT_PARAMS: ClassVar[dict[str, Any]] = {}
    """Parameters and their defaults; values given at start or on `param/<name>` must keep the type."""

    health_period_s: float = 1.0

    def __init__(self, name: str, params: Mapping[str, Any] | None = None, bus_config: BusConfig | None = None) -> None:
        self.name = name
        self.bus_config = bus_config or BusConfig.from_env()
        self.params: dict[str, Any] = dict(self.DEFAULT_PARAMS)
        rejected = self._rt_merge_params(dict(params or {}))
        if rejected:
            raise ActorError(f"actor {name}: bad parameters: {rejected}")
        self.state = "configured"
        self.counters: Counter[str] = Counter()
        self.log = get_logger(actor=name)
        self._rt_bus: Bus | None = None
        self._rt_tasks: set[asyncio.Task[Any]] = set()
        self._rt_subscriptions: list[Subscription] = []
        self._rt_publishers: list[Publisher] = []
        self._rt_started = time.monotonic()
        self._rt_stop: asyncio.Event | None = None

    # -- hooks for subclasses --------------------------------------------------------------------
    async def setup(self) -> None:
        """Declare keys and handlers. Raise to fail fast."""

    async def shutdown(self) -> None:
        """Release what `setup` acquired beyond the bus (the bus is closed by the runtime)."""

    def on_params(self, values: dict[str, Any]) -> dict[str, str]:
        """Apply parameter changes; returns {name: reason} for each rejected one.

        The default accepts known names whose value has the default's type (int accepted for
        float) and stores them in `self.params`.
        """
        return self._rt_merge_params(values)

    # -- runtime API for subclasses --------------------------------------------------------------
    @property
    def bus(self) -> Bus:
        """The open bus; only valid from `setup` on."""
        if self._rt_bus is None:
            raise ActorError(f"actor {self.name}: the bus is not open before setup")
        return self._rt_bus

    def publisher(self, topic: str, high_rate: bool = False) -> Publisher:
        """Declare a publisher. High-rate streams drop under congestion instead of blocking."""
        publisher = self.bus.publisher(topic, reliable=not high_rate, drop_when_congested=high_rate)
        self._rt_publishers.append(publisher)
        return publisher

    def subscribe(
        self,
        topic: str,
        message_type: type[T],
        handler: Callable[[T], Awaitable[None] | None],
        latest_only: bool = False,
        capacity: int = 64,
        with_key: bool = False,
    ) -> Subscription:
        """Call `handler(msg)` (or `handler(key, msg)` with `with_key`) for each message of
        `message_type` on `topic`. latest_only: a slow handler sees only the newest sample."""
        sub = self.bus.subscribe(topic, latest_only=latest_only, capacity=capacity)
        self._rt_subscriptions.append(sub)
        self.spawn(self._rt_consume(sub, message_type, handler, with_key), name=f"sub:{topic}")
        return sub

    def serve(self, topic: str, request_type: type[T], handler: Callable[[T], Awaitable[Any]]) -> None:
        """Answer requests of `request_type` on `topic` with `await handler(request)`."""

        async def guarded(request: Any) -> Any:
            self.counters["requests"] += 1
            if not isinstance(request, request_type):
                self.counters["malformed"] += 1
                return ErrorReply(
                    stamp=wall_stamp(),
                    code="bad_request",
                    message=f"expected {request_type.__name__}, got {type(request).__name__}",
                    service=self.bus.keys.key(topic),
                )
            try:
                return await handler(request)
            except Exception as exc:
                self.counters["handler_errors"] += 1
                self.log.exception("request_handler_failed", topic=topic)
                return ErrorReply(
                    stamp=wall_stamp(), code="internal", message=f"{type(exc).__name__}: {exc}", service=topic
                )

        def bad_request(reason: str) -> None:
            self.counters["malformed"] += 1
            self._rt_log_malformed(topic, reason)

        self.bus.serve(topic, guarded, on_bad_request=bad_request)

    def every(self, period_s: float, handler: Callable[[], Awaitable[None] | None], name: str = "timer") -> None:
        """Call `handler()` every `period_s` seconds (no catch-up bursts after a slow call)."""
        if period_s <= 0:
            raise ActorError(f"timer period must be positive, got {period_s}")
        self.spawn(self._rt_tick(period_s, handler, name), name=name)

    async def request(self, topic: str, msg: Any, timeout: float = 2.0, expected: type[T] | None = None) -> T:
        """Send a request and await its reply (see Bus.request for the errors raised)."""
        return await self.bus.request(topic, msg, timeout=timeout, expected=expected)

    async def run_blocking(self, fn: Callable[..., T], *args: Any) -> T:
        """Run heavy work in a worker thread so the loop keeps serving."""
        return await asyncio.to_thread(fn, *args)

    def spawn(self, coro: Awaitable[Any], name: str = "") -> asyncio.Task[Any]:
        """Start a task that lives until shutdown; its crash is logged and counted."""
        task = asyncio.ensure_future(coro)
        task.set_name(f"{self.name}:{name}")
        self._rt_tasks.add(task)
        task.add_done_callback(self._rt_task_done)
        return task

    def request_stop(self) -> None:
        """Ask the actor to shut down (thread-safe from the loop)."""
        if self._rt_stop is not None:
            self._rt_stop.set()

    # -- the run loop ----------------------------------------------------------------------------
    async def run(self, stop: asyncio.Event | None = None) -> None:
        """Open the bus, set up, run until `stop` is set, then shut down and close the bus."""
        self._rt_stop = stop or asyncio.Event()
        self._rt_started = time.monotonic()
        self.state = "setting_up"
        self.log.info("actor_setting_up", pid=os.getpid(), bus=str(self.bus_config))
        async with Bus(self.bus_config) as bus:
            self._rt_bus = bus
            health = bus.publisher(K.HEALTH.format(actor=self.name))
            param_state = bus.publisher(K.PARAM_STATE.format(actor=self.name))
            try:
                self.subscribe(K.PARAM.format(actor=self.name), ParamUpdate, lambda m: self._rt_apply(m, param_state))
                await self.setup()
            except Exception:
                self.state = "failed"
                self.log.exception("actor_setup_failed")
                health.put(self._rt_health())
                raise
            bus.declare_token(K.ALIVE.format(actor=self.name))
            self.state = "running"
            self.log.info("actor_running")
            self.every(self.health_period_s, lambda: health.put(self._rt_health()), name="health")
            health.put(self._rt_health())
            await self._rt_stop.wait()
            self.state = "stopping"
            self.log.info("actor_stopping")
            await self._rt_cancel_tasks()
            try:
                await self.shutdown()
            except Exception:
                self.log.exception("actor_shutdown_failed")
            self.state = "stopped"
            health.put(self._rt_health())
        self._rt_bus = None
        self.log.info("actor_stopped", counters=dict(self.counters))

    # -- internals -------------------------------------------------------------------------------
    async def _rt_consume(self, sub: Subscription, message_type: type, handler: Handler, with_key: bool) -> None:
        async for received in sub:
            await self._rt_deliver(received, message_type, handler, with_key)

    async def _rt_deliver(self, received: Received, message_type: type, handler: Handler, with_key: bool) -> None:
        self.counters["received"] += 1
        try:
            msg = received.decode(message_type)
        except CodecError as exc:
            self.counters["malformed"] += 1
            self._rt_log_malformed(received.key, str(exc))
            return
        try:
            result = handler(received.key, msg) if with_key else handler(msg)
            if inspect.isawaitable(result):
                await result
        except Exception:
            self.counters["handler_errors"] += 1
            self.log.exception("message_handler_failed", key=received.key)
        else:
            self.counters["handled"] += 1

    async def _rt_tick(self, period_s: float, handler: Callable[[], Awaitable[None] | None], name: str) -> None:
        loop = asyncio.get_running_loop()
        next_time = loop.time()
        while True:
            next_time += period_s
            try:
                result = handler()
                if inspect.isawaitable(result):
                    await result
            except Exception:
                self.counters["timer_errors"] += 1
                self.log.exception("timer_failed", timer=name)
            now = loop.time()
            if next_time < now:  # overran: skip missed ticks rather than bursting
                next_time = now
            await asyncio.sleep(next_time - now)

    def _rt_apply(self, update: ParamUpdate, state_publisher: Publisher) -> None:
        rejected = self.on_params(dict(update.values))
        if rejected:
            self.counters["params_rejected"] += len(rejected)
            self.log.warning("params_rejected", rejected=rejected, source=update.source)
        accepted = sorted(set(update.values) - set(rejected))
        if accepted:
            self.log.info("params_changed", changed={k: self.params.get(k) for k in accepted}, source=update.source)
        state_publisher.put(ParamState(stamp=wall_stamp(), actor=self.name, values=dict(self.params), rejected=rejected))

    def _rt_merge_params(self, values: dict[str, Any]) -> dict[str, str]:
        rejected: dict[str, str] = {}
        for key, value in values.items():
            if key not in self.DEFAULT_PARAMS:
                rejected[key] = f"unknown parameter (known: {sorted(self.DEFAULT_PARAMS)})"
                continue
            default = self.DEFAULT_PARAMS[key]
            if default is not None and not _same_kind(default, value):
                rejected[key] = f"expected {type(default).__name__}, got {type(value).__name__} {value!r}"
                continue
            self.params[key] = float(value) if isinstance(default, float) else value
        return rejected

    def _rt_health(self) -> ActorHealth:
        counters = dict(self.counters)
        counters["dropped"] = sum(sub.inbox.dropped for sub in self._rt_subscriptions)
        counters["published"] = sum(pub.published for pub in self._rt_publishers)
        return ActorHealth(
            stamp=wall_stamp(),
            actor=self.name,
            state=self.state,
            pid=os.getpid(),
            uptime_s=time.monotonic() - self._rt_started,
            counters=counters,
        )

    def _rt_log_malformed(self, key: str, reason: str) -> None:
        count = self.counters["malformed"]
        if count <= 10 or count % 100 == 0:
            self.log.warning("malformed_message", key=key, error=reason, malformed_total=count)

    def _rt_task_done(self, task: asyncio.Task[Any]) -> None:
        self._rt_tasks.discard(task)
        if task.cancelled():
            return
        exc = task.exception()
        if exc is not None:
            self.counters["task_errors"] += 1
            self.log.error("task_crashed", task=task.get_name(), error=f"{type(exc).__name__}: {exc}")

    async def _rt_cancel_tasks(self) -> None:
        for sub in self._rt_subscriptions:
            sub.close()
        tasks = list(self._rt_tasks)
        for task in tasks:
            task.cancel()
        await asyncio.gather(*tasks, return_exceptions=True)


def _same_kind(default: Any, value: Any) -> bool:
    if isinstance(default, bool) or isinstance(value, bool):
        return isinstance(default, bool) and isinstance(value, bool)
    if isinstance(default, float):
        return isinstance(value, int | float)
    return isinstance(value, type(default))
