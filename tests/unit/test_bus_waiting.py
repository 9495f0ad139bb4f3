"""Awaiting with a deadline keeps every cancellation (bus/waiting.py)."""

import asyncio
import sys

import pytest

from bus.waiting import at_most


async def _cancelled_as_the_reply_lands(wait) -> str:  # type: ignore[no-untyped-def]
    """A task awaiting a reply future; the reply lands and the task is cancelled in the same loop
    turn (a stop arriving with an IK reply). What the task did: 'cancelled' or 'went on'."""
    reply: asyncio.Future[int] = asyncio.get_running_loop().create_future()

    async def action() -> str:
        await wait(reply, 5.0)
        return "went on"

    task = asyncio.ensure_future(action())
    await asyncio.sleep(0)  # the task now waits for the reply
    reply.set_result(1)
    task.cancel()
    try:
        return await task
    except asyncio.CancelledError:
        return "cancelled"


async def test_a_cancellation_as_the_awaited_future_completes_is_not_lost() -> None:
    assert await _cancelled_as_the_reply_lands(at_most) == "cancelled"
    if sys.version_info < (3, 12):  # why: asyncio.wait_for drops it (CPython gh-86296)
        assert await _cancelled_as_the_reply_lands(asyncio.wait_for) == "went on"


async def test_the_result_or_a_timeout() -> None:
    loop = asyncio.get_running_loop()
    done: asyncio.Future[int] = loop.create_future()
    loop.call_later(0.01, done.set_result, 7)
    assert await at_most(done, 1.0) == 7
    with pytest.raises(TimeoutError):
        await at_most(loop.create_future(), 0.02)
