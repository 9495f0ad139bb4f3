"""The thread→loop inbox: latest-only and bounded FIFO delivery, drop counting, wake-ups, close."""

from __future__ import annotations

import asyncio
import threading

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from bus.inbox import Inbox, InboxClosed


def push_from_thread(inbox: Inbox[int], items: list[int]) -> None:
    thread = threading.Thread(target=lambda: [inbox.push(i) for i in items])
    thread.start()
    thread.join()


async def drain(inbox: Inbox[int]) -> list[int]:
    await asyncio.sleep(0)  # let the scheduled wake-up run
    out = []
    while (item := inbox.get_nowait()) is not None:
        out.append(item)
    return out


@settings(max_examples=30, deadline=None)
@given(n=st.integers(1, 300), capacity=st.integers(1, 20))
def test_fifo_keeps_the_newest_capacity_items_in_order(n: int, capacity: int) -> None:
    async def scenario() -> None:
        inbox: Inbox[int] = Inbox(asyncio.get_running_loop(), capacity=capacity)
        push_from_thread(inbox, list(range(n)))
        got = await drain(inbox)
        assert got == list(range(max(0, n - capacity), n))
        assert inbox.dropped == max(0, n - capacity) and inbox.received == n

    asyncio.run(scenario())


@settings(max_examples=30, deadline=None)
@given(n=st.integers(1, 300))
def test_latest_only_keeps_just_the_newest(n: int) -> None:
    async def scenario() -> None:
        inbox: Inbox[int] = Inbox(asyncio.get_running_loop(), latest_only=True)
        push_from_thread(inbox, list(range(n)))
        assert await drain(inbox) == [n - 1]
        assert inbox.dropped == n - 1

    asyncio.run(scenario())


async def test_a_waiting_consumer_is_woken_by_another_thread() -> None:
    inbox: Inbox[str] = Inbox(asyncio.get_running_loop())
    waiter = asyncio.create_task(inbox.get())
    await asyncio.sleep(0.01)
    assert not waiter.done()
    threading.Timer(0.02, inbox.push, args=("hello",)).start()
    assert await asyncio.wait_for(waiter, 2.0) == "hello"


async def test_many_threads_lose_nothing_within_capacity() -> None:
    inbox: Inbox[int] = Inbox(asyncio.get_running_loop(), capacity=10_000)
    threads = [threading.Thread(target=lambda k=k: [inbox.push(k * 1000 + i) for i in range(1000)]) for k in range(4)]
    for t in threads:
        t.start()
    got: list[int] = []
    while len(got) < 4000:
        got.append(await asyncio.wait_for(inbox.get(), 2.0))
    for t in threads:
        t.join()
    assert sorted(got) == sorted(k * 1000 + i for k in range(4) for i in range(1000))
    assert inbox.dropped == 0


async def test_close_ends_waiting_and_ignores_later_pushes() -> None:
    inbox: Inbox[int] = Inbox(asyncio.get_running_loop())
    inbox.push(1)
    inbox.close()
    inbox.push(2)
    assert await inbox.get() == 1
    with pytest.raises(InboxClosed):
        await asyncio.wait_for(inbox.get(), 1.0)


def test_capacity_must_be_positive() -> None:
    loop = asyncio.new_event_loop()
    try:
        with pytest.raises(ValueError, match="capacity"):
            Inbox(loop, capacity=0)
    finally:
        loop.close()
