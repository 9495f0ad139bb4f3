"""The one hand-off from Zenoh's callback threads to an asyncio loop: a bounded inbox.

Zenoh calls `push` on its own threads; the actor's loop awaits `get`. An inbox is either
latest-only (a new item replaces any unread one: high-rate streams never build a backlog) or a
FIFO of fixed capacity that drops its oldest item when full. Every drop is counted.
"""

from __future__ import annotations

import asyncio
import contextlib
import threading
from collections import deque
from typing import Generic, TypeVar

T = TypeVar("T")


class InboxClosed(Exception):
    """Raised by `get` once the inbox is closed and empty."""


class Inbox(Generic[T]):
    """Thread-safe single-consumer queue bridging producer threads into one asyncio loop."""

    def __init__(self, loop: asyncio.AbstractEventLoop, capacity: int = 64, latest_only: bool = False) -> None:
        if capacity < 1:
            raise ValueError(f"inbox capacity must be >= 1, got {capacity}")
        self._loop = loop
        self._capacity = 1 if latest_only else capacity
        self.latest_only = latest_only
        self._items: deque[T] = deque()
        self._lock = threading.Lock()
        self._event = asyncio.Event()
        self._wake_pending = False
        self._closed = False
        self.received = 0
        self.dropped = 0

    def push(self, item: T) -> None:
        """Add an item from any thread; drops the oldest when full. Never blocks."""
        with self._lock:
            if self._closed:
                return
            self.received += 1
            if len(self._items) >= self._capacity:
                self._items.popleft()
                self.dropped += 1
            self._items.append(item)
            if self._wake_pending:
                return
            self._wake_pending = True
        with contextlib.suppress(RuntimeError):  # a closed loop: the actor is gone, nothing to wake
            self._loop.call_soon_threadsafe(self._wake)

    def _wake(self) -> None:
        with self._lock:
            self._wake_pending = False
        self._event.set()

    def get_nowait(self) -> T | None:
        """The next item, or None when empty (loop thread only)."""
        with self._lock:
            return self._items.popleft() if self._items else None

    async def get(self) -> T:
        """Wait for the next item (loop thread only); raises InboxClosed when closed and drained."""
        while True:
            with self._lock:
                if self._items:
                    return self._items.popleft()
                if self._closed:
                    raise InboxClosed
            self._event.clear()
            await self._event.wait()

    def close(self) -> None:
        """Stop accepting items and wake the consumer (any thread)."""
        with self._lock:
            self._closed = True
        with contextlib.suppress(RuntimeError):
            self._loop.call_soon_threadsafe(self._event.set)

    def __len__(self) -> int:
        return len(self._items)
