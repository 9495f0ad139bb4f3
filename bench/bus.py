"""Bus benchmark: hyoka's bus against bare zenoh-python + msgpack, between two processes, same run.

Prints one JSON object per line:
  - small-message round trip (200-byte payload) by pub/sub ping-pong and by request/reply: p50/p99 [µs];
  - one-way throughput of 200-byte messages [msg/s] received and decoded;
  - a 100,000-point XYZ+RGB cloud stream: delivered rate [Hz] and latency p50/p99 [ms] with
    latest-only delivery on the hyoka side.
Both variants use the same topology: the echo/sink process listens on a loopback port, the
measuring process connects to it, peer mode, multicast scouting off.

  .venv/bin/python bench/bus.py [--rounds 2000] [--seconds 3]
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path
from typing import Any

import msgpack
import numpy as np
import zenoh

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from bus.config import BusConfig  # noqa: E402
from bus.session import Bus  # noqa: E402
from domain.messages import EchoReply, EchoRequest, PointCloud, Stamp  # noqa: E402

SMALL_TEXT = "x" * 106  # hyoka EchoRequest: with tag, stamp and field names, 200 bytes on the wire
BARE_TEXT = "x" * 165  # bare msgpack map {"_type", "t", "seq", "text"}: 200 bytes on the wire
CLOUD_POINTS = 100_000


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def zconfig(listen: str | None, connect: str | None) -> zenoh.Config:
    return BusConfig(
        mode="peer", connect=(connect,) if connect else (), listen=(listen,) if listen else ()
    ).to_zenoh()


def small_bare() -> bytes:
    return msgpack.packb({"_type": "Ping", "t": time.time(), "seq": 0, "text": BARE_TEXT}, use_bin_type=True)


def percentiles(samples: list[float], scale: float) -> dict[str, float]:
    arr = np.asarray(samples) * scale
    return {"p50": round(float(np.percentile(arr, 50)), 1), "p99": round(float(np.percentile(arr, 99)), 1),
            "n": len(samples)}


# ---------------------------------------------------------------------------------------------
# server roles (run in the second process)
# ---------------------------------------------------------------------------------------------
DIRECT = os.environ.get("BENCH_DIRECT") == "1"


def cb(fn):  # type: ignore[no-untyped-def]
    """The callback as bare zenoh-python users pass it (indirect by default; direct with BENCH_DIRECT=1)."""
    return zenoh.handlers.Callback(fn, indirect=False) if DIRECT else fn


def serve_bare(endpoint: str, stop_after: float) -> None:
    """Echo ping→pong, answer queries, count sink messages; all with msgpack decode/encode."""
    session = zenoh.open(zconfig(endpoint, None))
    pong = session.declare_publisher("bench/pong", congestion_control=zenoh.CongestionControl.BLOCK)
    count = {"sink": 0, "cloud": 0}
    report = session.declare_publisher("bench/report")

    def on_ping(sample: zenoh.Sample) -> None:
        obj = msgpack.unpackb(sample.payload.to_bytes(), raw=False)
        pong.put(msgpack.packb(obj, use_bin_type=True))

    def on_query(query: zenoh.Query) -> None:
        obj = msgpack.unpackb(query.payload.to_bytes(), raw=False)
        query.reply("bench/rpc", msgpack.packb(obj, use_bin_type=True))

    def on_sink(sample: zenoh.Sample) -> None:
        msgpack.unpackb(sample.payload.to_bytes(), raw=False)
        count["sink"] += 1

    def on_report_request(sample: zenoh.Sample) -> None:
        report.put(json.dumps(count).encode())

    subs = [
        session.declare_subscriber("bench/ping", cb(on_ping)),
        session.declare_subscriber("bench/sink", on_sink),
        session.declare_subscriber("bench/report_request", on_report_request),
        session.declare_queryable("bench/rpc", on_query),
    ]
    time.sleep(stop_after)
    del subs
    session.close()


def serve_hyoka(endpoint: str, stop_after: float) -> None:
    """The same roles as an asyncio program on hyoka's Bus (decode → handler → encode)."""

    async def main() -> None:
        async with Bus(BusConfig(mode="peer", connect=(), listen=(endpoint,))) as bus:
            pong = bus.publisher("bench/pong")
            report = bus.publisher("bench/report")
            count = {"sink": 0, "dropped": 0}

            async def on_rpc(req: EchoRequest) -> EchoReply:
                return EchoReply(stamp=req.stamp, text=req.text, served=0)

            bus.serve("bench/rpc", on_rpc)

            async def pings() -> None:
                sub = bus.subscribe("bench/ping")
                async for received in sub:
                    req = received.decode(EchoRequest)
                    pong.put(EchoReply(stamp=req.stamp, text=req.text, served=0))

            async def sink() -> None:
                sub = bus.subscribe("bench/sink", capacity=100_000)
                async for received in sub:
                    received.decode(EchoRequest)
                    count["sink"] += 1
                    count["dropped"] = sub.inbox.dropped

            async def reports() -> None:
                sub = bus.subscribe("bench/report_request")
                async for _ in sub:
                    report.put(EchoReply(stamp=Stamp(0, 0), text=json.dumps(count), served=0))

            tasks = [asyncio.create_task(c()) for c in (pings, sink, reports)]
            await asyncio.sleep(stop_after)
            for t in tasks:
                t.cancel()

    asyncio.run(main())


def cloud_source_bare(endpoint: str, seconds: float, rate_hz: float) -> None:
    session = zenoh.open(zconfig(endpoint, None))
    pub = session.declare_publisher("bench/cloud", congestion_control=zenoh.CongestionControl.DROP)
    rng = np.random.default_rng(0)
    points = rng.random((CLOUD_POINTS, 3), dtype=np.float32)
    colors = rng.integers(0, 255, (CLOUD_POINTS, 3), dtype=np.uint8)
    time.sleep(1.0)
    end = time.time() + seconds
    period = 1.0 / rate_hz
    seq = 0
    while time.time() < end:
        start = time.time()
        pub.put(msgpack.packb({"_type": "Cloud", "t": start, "seq": seq,
                               "points": points.tobytes(), "colors": colors.tobytes()}, use_bin_type=True))
        seq += 1
        time.sleep(max(0.0, period - (time.time() - start)))
    time.sleep(0.5)
    session.close()


def cloud_source_hyoka(endpoint: str, seconds: float, rate_hz: float) -> None:
    async def main() -> None:
        async with Bus(BusConfig(mode="peer", connect=(), listen=(endpoint,))) as bus:
            pub = bus.publisher("bench/cloud", reliable=False, drop_when_congested=True)
            rng = np.random.default_rng(0)
            points = rng.random((CLOUD_POINTS, 3), dtype=np.float32)
            colors = rng.integers(0, 255, (CLOUD_POINTS, 3), dtype=np.uint8)
            await asyncio.sleep(1.0)
            end = time.time() + seconds
            period = 1.0 / rate_hz
            seq = 0
            while time.time() < end:
                start = time.time()
                pub.put(PointCloud(stamp=Stamp(float(seq), start), frame="world", sensor="bench",
                                   points=points, colors=colors))
                seq += 1
                await asyncio.sleep(max(0.0, period - (time.time() - start)))
            await asyncio.sleep(0.5)

    asyncio.run(main())


# ---------------------------------------------------------------------------------------------
# measuring side
# ---------------------------------------------------------------------------------------------
def spawn(role: str, endpoint: str, extra: list[str]) -> subprocess.Popen[bytes]:
    return subprocess.Popen([sys.executable, __file__, "--role", role, "--endpoint", endpoint, *extra],
                            stdout=subprocess.DEVNULL)


def measure_bare(endpoint: str, rounds: int, seconds: float) -> dict[str, Any]:
    session = zenoh.open(zconfig(None, endpoint))
    got = threading.Event()
    latest: dict[str, Any] = {}

    def on_pong(sample: zenoh.Sample) -> None:
        msgpack.unpackb(sample.payload.to_bytes(), raw=False)
        got.set()

    def on_report(sample: zenoh.Sample) -> None:
        latest["report"] = json.loads(sample.payload.to_bytes())
        got.set()

    subs = [session.declare_subscriber("bench/pong", cb(on_pong)), session.declare_subscriber("bench/report", on_report)]
    ping = session.declare_publisher("bench/ping", congestion_control=zenoh.CongestionControl.BLOCK)
    time.sleep(1.0)
    payload_len = len(small_bare())
    # ping-pong
    rtts = []
    for i in range(rounds + 100):
        got.clear()
        start = time.perf_counter()
        ping.put(small_bare())
        if not got.wait(2.0):
            raise RuntimeError("bare pong lost")
        if i >= 100:
            rtts.append(time.perf_counter() - start)
    # request/reply
    rpc = []
    for i in range(rounds // 2 + 50):
        start = time.perf_counter()
        replies = list(session.get("bench/rpc", payload=small_bare(), timeout=2.0))
        msgpack.unpackb(replies[0].ok.payload.to_bytes(), raw=False)
        if i >= 50:
            rpc.append(time.perf_counter() - start)
    # throughput
    sink = session.declare_publisher("bench/sink", congestion_control=zenoh.CongestionControl.BLOCK)
    sent = 0
    start = time.perf_counter()
    while time.perf_counter() - start < seconds:
        for _ in range(100):
            sink.put(small_bare())
        sent += 100
    elapsed = time.perf_counter() - start
    time.sleep(0.5)
    got.clear()
    session.put("bench/report_request", b"")
    got.wait(2.0)
    received = latest.get("report", {}).get("sink", 0)
    del subs
    session.close()
    return {"payload_bytes": payload_len, "pingpong_us": percentiles(rtts, 1e6), "request_us": percentiles(rpc, 1e6),
            "throughput": {"sent": sent, "received": received, "msgs_per_s": round(received / elapsed)}}


async def measure_hyoka_async(endpoint: str, rounds: int, seconds: float) -> dict[str, Any]:
    async with Bus(BusConfig(mode="peer", connect=(endpoint,), listen=())) as bus:
        pongs = bus.subscribe("bench/pong")
        reports = bus.subscribe("bench/report")
        ping = bus.publisher("bench/ping")
        await asyncio.sleep(1.0)
        msg = EchoRequest(stamp=Stamp(0.0, time.time()), text=SMALL_TEXT)
        from bus import codec

        payload_len = len(codec.encode(msg))
        rtts = []
        for i in range(rounds + 100):
            start = time.perf_counter()
            ping.put(EchoRequest(stamp=Stamp(0.0, time.time()), text=SMALL_TEXT))
            (await pongs.get()).decode(EchoReply)
            if i >= 100:
                rtts.append(time.perf_counter() - start)
        rpc = []
        for i in range(rounds // 2 + 50):
            start = time.perf_counter()
            await bus.request("bench/rpc", EchoRequest(stamp=Stamp(0.0, time.time()), text=SMALL_TEXT),
                              expected=EchoReply)
            if i >= 50:
                rpc.append(time.perf_counter() - start)
        sink = bus.publisher("bench/sink")
        sent = 0
        start = time.perf_counter()
        while time.perf_counter() - start < seconds:
            for _ in range(100):
                sink.put(EchoRequest(stamp=Stamp(0.0, 0.0), text=SMALL_TEXT))
            sent += 100
            await asyncio.sleep(0)
        elapsed = time.perf_counter() - start
        await asyncio.sleep(0.5)
        bus.put("bench/report_request", EchoRequest(stamp=Stamp(0, 0), text=""))
        report = json.loads((await asyncio.wait_for(reports.get(), 3.0)).decode(EchoReply).text)
    return {"payload_bytes": payload_len, "pingpong_us": percentiles(rtts, 1e6), "request_us": percentiles(rpc, 1e6),
            "throughput": {"sent": sent, "received": report["sink"], "dropped": report.get("dropped", 0),
                           "msgs_per_s": round(report["sink"] / elapsed)}}


def measure_cloud_bare(endpoint: str, seconds: float) -> dict[str, Any]:
    session = zenoh.open(zconfig(None, endpoint))
    latencies: list[float] = []
    lock = threading.Lock()
    slot: list[bytes] = []
    wake = threading.Event()

    def on_cloud(sample: zenoh.Sample) -> None:  # latest-only by hand, like hyoka's inbox
        with lock:
            slot.clear()
            slot.append(sample.payload.to_bytes())
        wake.set()

    sub = session.declare_subscriber("bench/cloud", on_cloud)
    first = last = None
    end = time.time() + seconds + 3.0
    while time.time() < end:
        if not wake.wait(1.5):
            if first is not None:
                break
            continue
        wake.clear()
        with lock:
            data = slot.pop() if slot else None
        if data is None:
            continue
        obj = msgpack.unpackb(data, raw=False)
        np.frombuffer(obj["points"], np.float32).reshape(-1, 3)
        now = time.time()
        latencies.append(now - obj["t"])
        first = first or now
        last = now
    del sub
    session.close()
    n = len(latencies)
    return {"clouds": n, "rate_hz": round((n - 1) / (last - first), 1) if n > 1 else 0.0,
            "latency_ms": percentiles(latencies, 1e3)}


async def measure_cloud_hyoka(endpoint: str, seconds: float) -> dict[str, Any]:
    async with Bus(BusConfig(mode="peer", connect=(endpoint,), listen=())) as bus:
        sub = bus.subscribe("bench/cloud", latest_only=True)
        latencies: list[float] = []
        first = last = None
        while True:
            try:
                received = await asyncio.wait_for(sub.get(), 1.5 if first else seconds + 3.0)
            except TimeoutError:
                break
            cloud = received.decode(PointCloud)
            now = time.time()
            latencies.append(now - cloud.stamp.wall_time_s)
            first = first or now
            last = now
        n = len(latencies)
        return {"clouds": n, "rate_hz": round((n - 1) / (last - first), 1) if n > 1 else 0.0,
                "latency_ms": percentiles(latencies, 1e3), "dropped_latest_only": sub.inbox.dropped}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--role", default="main")
    parser.add_argument("--endpoint", default="")
    parser.add_argument("--rounds", type=int, default=2000)
    parser.add_argument("--seconds", type=float, default=3.0)
    parser.add_argument("--cloud-rate", type=float, default=60.0, help="cloud source rate to offer [Hz]")
    parser.add_argument("--stop-after", type=float, default=60.0)
    args = parser.parse_args()
    if args.role == "serve-bare":
        return serve_bare(args.endpoint, args.stop_after)
    if args.role == "serve-hyoka":
        return serve_hyoka(args.endpoint, args.stop_after)
    if args.role == "cloud-bare":
        return cloud_source_bare(args.endpoint, args.seconds, args.cloud_rate)
    if args.role == "cloud-hyoka":
        return cloud_source_hyoka(args.endpoint, args.seconds, args.cloud_rate)

    meta = {"bench": "bus", "cpus": os.cpu_count(), "zenoh": "1.x python", "rounds": args.rounds}
    print(json.dumps({**meta, "event": "start"}), flush=True)
    small: dict[str, dict[str, Any]] = {}
    for variant in ("bare", "hyoka"):
        endpoint = f"tcp/127.0.0.1:{free_port()}"
        server = spawn(f"serve-{variant}", endpoint, ["--stop-after", str(args.seconds * 4 + 30)])
        time.sleep(1.0)
        try:
            if variant == "bare":
                result = measure_bare(endpoint, args.rounds, args.seconds)
            else:
                result = asyncio.run(asyncio.wait_for(measure_hyoka_async(endpoint, args.rounds, args.seconds), 120))
        finally:
            server.terminate()
            server.wait()
        small[variant] = result
        print(json.dumps({"bench": "bus", "test": "small", "variant": variant, **result}), flush=True)
    ratio = small["hyoka"]["pingpong_us"]["p50"] / small["bare"]["pingpong_us"]["p50"]
    rpc_ratio = small["hyoka"]["request_us"]["p50"] / small["bare"]["request_us"]["p50"]
    print(json.dumps({"bench": "bus", "test": "small", "variant": "ratio hyoka/bare",
                      "pingpong_p50": round(ratio, 2), "request_p50": round(rpc_ratio, 2),
                      "throughput": round(small["hyoka"]["throughput"]["msgs_per_s"]
                                          / max(1, small["bare"]["throughput"]["msgs_per_s"]), 2),
                      "target_pingpong_p50": "<= 1.5"}), flush=True)
    for variant in ("bare", "hyoka"):
        endpoint = f"tcp/127.0.0.1:{free_port()}"
        source = spawn(f"cloud-{variant}", endpoint, ["--seconds", str(args.seconds), "--cloud-rate", str(args.cloud_rate)])
        time.sleep(0.5)
        try:
            if variant == "bare":
                result = measure_cloud_bare(endpoint, args.seconds)
            else:
                result = asyncio.run(measure_cloud_hyoka(endpoint, args.seconds))
        finally:
            source.wait(timeout=args.seconds + 20)
        print(json.dumps({"bench": "bus", "test": "cloud_100k_xyzrgb", "variant": variant,
                          "offered_hz": args.cloud_rate, "bytes": CLOUD_POINTS * 15, **result,
                          "target_rate_hz": ">= 30"}), flush=True)


if __name__ == "__main__":
    main()
