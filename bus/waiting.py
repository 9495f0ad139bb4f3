"""Awaiting with a deadline without losing a cancellation (the executor's stop cancels the running
action wherever it waits)."""

from __future__ import annotations

import asyncio
from collections.abc import Awaitable
from typing import TypeVar

T = TypeVar("T")


async def at_most(awaitable: Awaitable[T], timeout_s: float) -> T:
    """Await `awaitable` for at most `timeout_s` [s]; TimeoutError after that.

    A cancellation of the caller always propagates. Python 3.11's `asyncio.wait_for` returns the
    result and drops the cancellation when the awaited future completes in the same loop turn
    (CPython gh-86296, fixed in 3.12): end to end, a stop that came with an IK reply was lost, and
    the arm went on reaching for the lifted bottle and grasped it in the air."""
    async with asyncio.timeout(timeout_s):
        return await awaitable
