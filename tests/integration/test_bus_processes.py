"""The bus between real processes on loopback: publish/subscribe, request/reply, timeouts,
latest-only delivery, and actors that survive malformed input."""

from __future__ import annotations

import asyncio
import time

import msgpack
import numpy as np
import pytest

from bus import codec
from bus.errors import RequestTimeout, ServiceError, ServiceUnavailable
from bus.session import Bus, wall_stamp
from domain.messages import (
    ActorHealth,
    EchoReply,
    EchoRequest,
    Goal,
    PointCloud,
    Stamp,
    TaskStatus,
    Tick,
)
from tests.integration.conftest import ActorProcesses, wait_alive, wait_for


async def test_request_reply_and_subscription_across_processes(router: Bus, actors: ActorProcesses) -> None:
    actors.start("actors.echo", "echo")
    actors.start("actors.clock", "clock", '{"period_s": 0.05}')
    ticks = router.subscribe("demo/clock")
    await wait_alive(router, "echo")
    data = np.arange(12, dtype=np.float32).reshape(4, 3)
    reply = await router.request("rpc/echo", EchoRequest(stamp=wall_stamp(), text="ping", data=data), expected=EchoReply)
    assert reply.text == "ping" and reply.served == 1
    assert np.array_equal(reply.data, data)
    first = (await asyncio.wait_for(ticks.get(), 15)).decode(Tick)
    second = (await asyncio.wait_for(ticks.get(), 5)).decode(Tick)
    assert second.seq == first.seq + 1 and first.period_s == pytest.approx(0.05)


async def test_goal_is_acknowledged_on_task_status(router: Bus, actors: ActorProcesses) -> None:
    actors.start("actors.echo", "echo")
    statuses = router.subscribe("task/status")
    await wait_alive(router, "echo")
    await asyncio.sleep(0.2)
    router.put("task/goal", Goal(stamp=wall_stamp(), goal_id="g1", pddl="(poured cup)"))
    status = (await asyncio.wait_for(statuses.get(), 5)).decode(TaskStatus)
    assert status.goal_id == "g1" and status.state == "received" and status.reporter == "echo"


async def test_request_to_a_missing_service_fails_fast_and_clearly(router: Bus) -> None:
    start = time.monotonic()
    with pytest.raises(ServiceUnavailable, match="rpc/nobody"):
        await router.request("rpc/nobody", EchoRequest(stamp=wall_stamp(), text="?"), timeout=1.0)
    assert time.monotonic() - start < 1.5
    assert issubclass(ServiceUnavailable, RequestTimeout)


async def test_request_to_a_hanging_service_times_out(router: Bus, client: Bus) -> None:
    async def never(_request: EchoRequest) -> EchoReply:
        await asyncio.sleep(30)
        raise AssertionError("unreachable")

    client.serve("rpc/slow", never)
    await asyncio.sleep(0.3)
    start = time.monotonic()
    with pytest.raises(RequestTimeout):
        await router.request("rpc/slow", EchoRequest(stamp=wall_stamp(), text="?"), timeout=0.5)
    assert time.monotonic() - start < 1.5


async def test_service_errors_come_back_as_error_replies(router: Bus, actors: ActorProcesses) -> None:
    actors.start("actors.echo", "echo")
    await wait_alive(router, "echo")
    with pytest.raises(ServiceError) as info:
        await router.request("rpc/echo", Tick(stamp=wall_stamp(), seq=1, period_s=1.0))
    assert info.value.code == "bad_request" and "expected EchoRequest, got Tick" in info.value.message
    # raw garbage as a request payload
    replies = await asyncio.to_thread(lambda: list(router.session.get("hyoka/talos/rpc/echo", payload=b"\xc1garbage", timeout=2.0)))
    assert replies and replies[0].err is not None
    error = codec.decode(replies[0].err.payload.to_bytes())
    assert error.code == "malformed" and "malformed msgpack" in error.message


async def test_malformed_messages_are_counted_and_the_actor_keeps_serving(router: Bus, actors: ActorProcesses) -> None:
    actors.start("actors.echo", "echo")
    healths = router.subscribe("health/echo")
    await wait_alive(router, "echo")
    await asyncio.sleep(0.3)
    good = msgpack.unpackb(codec.encode(Goal(stamp=wall_stamp(), goal_id="x", pddl="(on a b)")), raw=False)
    bad_payloads = [
        b"\xc1\xc1\xc1",  # not msgpack
        msgpack.packb({**good, "_type": "Nonsense"}),  # unknown tag
        codec.encode(Tick(stamp=wall_stamp(), seq=1, period_s=1.0)),  # wrong type on the key
        msgpack.packb({k: v for k, v in good.items() if k != "pddl"}),  # missing field
        msgpack.packb({**good, "pddl": ""}),  # a value the message rejects
    ]
    publisher = router.publisher("task/goal")
    for payload in bad_payloads:
        publisher.put_bytes(payload)
    reply = await router.request("rpc/echo", EchoRequest(stamp=wall_stamp(), text="still here"), expected=EchoReply)
    assert reply.text == "still here"

    async def malformed_counted() -> bool:
        health = (await healths.get()).decode(ActorHealth)
        return health.counters.get("malformed", 0) == len(bad_payloads) and health.state == "running"

    await wait_for(malformed_counted, timeout=10)


async def test_latest_only_subscription_never_backs_up(router: Bus, client: Bus) -> None:
    """A slow consumer of a 100,000-point cloud stream sees only recent clouds; drops are counted."""
    sub = router.subscribe("sensor/cloud/head", latest_only=True)
    publisher = client.publisher("sensor/cloud/head", reliable=False, drop_when_congested=True)
    await asyncio.sleep(0.3)
    points = np.random.default_rng(0).random((100_000, 3), dtype=np.float32)
    colors = np.zeros((100_000, 3), np.uint8)
    for seq in range(40):
        publisher.put(PointCloud(stamp=Stamp(float(seq), 0.0), frame="world", sensor="head", points=points, colors=colors))
    await asyncio.sleep(1.0)  # the consumer was "busy" the whole time
    latest = (await asyncio.wait_for(sub.get(), 5)).decode(PointCloud)
    assert latest.stamp.robot_time_s >= 30  # a recent cloud, not the first one queued
    assert len(sub.inbox) == 0
    assert sub.inbox.dropped >= 20
