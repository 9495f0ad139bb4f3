"""Turning messages into text for people: JSON-ready dicts with arrays summarised, and status tables."""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from domain.messages import SupervisorStatus


def to_plain(value: Any, full_arrays: bool = False, head: int = 6) -> Any:
    """A JSON-serialisable view of a message: arrays become lists (full) or a short summary."""
    if isinstance(value, np.ndarray):
        if full_arrays:
            return value.tolist()
        flat = value.reshape(-1)
        return {"dtype": value.dtype.str, "shape": list(value.shape), "head": flat[:head].tolist()}
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        out: dict[str, Any] = {"_type": getattr(type(value), "TYPE", type(value).__name__)}
        for f in dataclasses.fields(value):
            out[f.name] = to_plain(getattr(value, f.name), full_arrays, head)
        return out
    if isinstance(value, dict):
        return {str(k): to_plain(v, full_arrays, head) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [to_plain(v, full_arrays, head) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    return value


STATUS_COLUMNS = ("actor", "pid", "running", "alive", "restarts", "state", "uptime_s", "received", "handled",
                  "published", "malformed", "dropped", "errors")


def status_table(status: SupervisorStatus) -> str:
    """A fixed-width table of every actor: process, liveliness, restarts and message counters."""
    rows = [STATUS_COLUMNS]
    for actor in status.actors:
        h = actor.health
        c = h.counters if h else {}
        errors = sum(c.get(k, 0) for k in ("handler_errors", "timer_errors", "task_errors"))
        rows.append((
            actor.name,
            str(actor.pid or "-"),
            "yes" if actor.running else "no",
            "yes" if actor.alive else "no",
            str(actor.restarts),
            h.state if h else "-",
            f"{h.uptime_s:.1f}" if h else "-",
            str(c.get("received", 0)),
            str(c.get("handled", 0)),
            str(c.get("published", 0)),
            str(c.get("malformed", 0)),
            str(c.get("dropped", 0)),
            str(errors),
        ))
    widths = [max(len(r[i]) for r in rows) for i in range(len(STATUS_COLUMNS))]
    lines = [f"system {status.system}"]
    lines += ["  ".join(cell.ljust(w) for cell, w in zip(row, widths, strict=True)).rstrip() for row in rows]
    return "\n".join(lines)
